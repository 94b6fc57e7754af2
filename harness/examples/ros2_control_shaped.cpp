// The surgauto core behind a ros2_control-shaped controller (docs/examples.md).
//
// ros2_control's shape: a controller_interface::ControllerInterface whose on_configure() reserves
// memory and reads parameters, whose on_activate() claims the loaned state and command interfaces,
// and whose update(time, period) -- documented "must be real-time safe" -- reads state
// interfaces and writes command interfaces; the controller manager calls read() on the hardware,
// update() on the controllers, write() on the hardware, every period. Time is passed in, never
// read. Topics reach the real-time side through realtime_tools::RealtimeBuffer.
//
// Three parts (1 and 2 in ros2_controller.hpp, 3 here):
//   1. stand-ins for the ROS types (Time, Duration, return types, loaned interfaces, RealtimeBuffer)
//      as plain structs, so that no ROS is needed;
//   2. SurgautoController: THE PART TO PASTE -- the core behind on_configure / on_activate / update;
//   3. SimHardware (a hardware_interface::SystemInterface in shape: the simulated arm and IK) and a
//      minimal controller manager loop in simulated time, with the camera as a "subscriber".
//
// Usage: surgauto_example_ros2_control [--seconds S] [--scenario FILE] [--fixtures DIR]
// Exit: 0 the task done with every ring on its peg (or, with --seconds, the time ran out with no
// safe stop); 1 otherwise; 3 bad arguments or set-up.
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "ros2_controller.hpp"
#include "rt_stats.hpp"
#include "sim_plant.hpp"
#include "surgauto/core/controller.hpp"
#include "triple_buffer.hpp"

namespace {

using namespace surgauto;
using namespace ros2_shaped;
using examples::SurgautoController;
using namespace examples;  // the interface names and indices

// ---- 3. The hardware and the controller manager (simulation) ----------------------------------

/// hardware_interface::SystemInterface in shape: owns the interface doubles; read() fills the
/// state from the simulated arm, write() hands the command to its Cartesian IK and steps it.
class SimHardware {
 public:
  void on_configure(const harness::Scenario& sc, const core::Vec3& start) {
    plant_ = std::make_unique<examples::SimPlant>(sc, start);
    command_[kCx] = start.x();
    command_[kCy] = start.y();
    command_[kCz] = start.z();
    command_[kCWidth] = 0.08;
  }
  std::vector<StateInterface> export_state_interfaces() {
    std::vector<StateInterface> v;
    for (std::size_t i = 0; i < kStateNames.size(); ++i) v.push_back({kStateNames[i], &state_[i]});
    return v;
  }
  std::vector<CommandInterface> export_command_interfaces() {
    std::vector<CommandInterface> v;
    for (std::size_t i = 0; i < kCommandNames.size(); ++i) v.push_back({kCommandNames[i], &command_[i]});
    return v;
  }
  return_type read(const Time&, const Duration&) {
    const core::RobotState& s = plant_->state();
    state_[kSx] = s.tcp_position.x();
    state_[kSy] = s.tcp_position.y();
    state_[kSz] = s.tcp_position.z();
    state_[kSWidth] = s.gripper_width;
    state_[kSGrasped] = s.gripper_grasped ? 1.0 : 0.0;
    return return_type::OK;
  }
  return_type write(const Time&, const Duration& period) {
    for (double v : command_)
      if (!std::isfinite(v)) return return_type::ERROR;
    plant_->command(core::Vec3(command_[kCx], command_[kCy], command_[kCz]), command_[kCYaw],
                    static_cast<core::GripperAction>(static_cast<int>(command_[kCGripper])), command_[kCWidth]);
    plant_->step(period.nanoseconds() / 1000000);
    return return_type::OK;
  }
  examples::SimPlant& plant() { return *plant_; }

 private:
  std::unique_ptr<examples::SimPlant> plant_;
  std::array<double, 5> state_{};
  std::array<double, 6> command_{};
};

int usage(const char* msg) {
  std::fprintf(stderr, "surgauto_example_ros2_control: %s\n", msg);
  std::fprintf(stderr, "usage: surgauto_example_ros2_control [--seconds S] [--scenario FILE] [--fixtures DIR]\n");
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0;
  std::string scenario_path = std::string(SURGAUTO_FIXTURES_DIR) + "/scenarios/paper.yaml";
  std::string fixtures = SURGAUTO_FIXTURES_DIR;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage(("missing value after " + a).c_str());
    if (a == "--seconds") {
      char* end = nullptr;
      seconds = std::strtod(argv[++i], &end);
      if (*end != '\0' || !(seconds >= 0)) return usage("--seconds expects a number >= 0");
    } else if (a == "--scenario") {
      scenario_path = argv[++i];
    } else if (a == "--fixtures") {
      fixtures = argv[++i];
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }
  try {
    SurgautoController controller;
    if (controller.on_configure(fixtures, scenario_path) != CallbackReturn::SUCCESS) return 3;
    const harness::Scenario& sc = controller.task().scenario;
    SimHardware hardware;
    hardware.on_configure(sc, controller.task().config.start_position);
    const Time t0{1700000000LL * 1000000000LL};  // any epoch: the controller counts from activation
    if (controller.on_activate(hardware.export_state_interfaces(), hardware.export_command_interfaces(), t0) !=
        CallbackReturn::SUCCESS)
      return 3;
    examples::SimCamera camera(sc);
    examples::SceneSnapshot snap;

    const int64_t limit_ms = static_cast<int64_t>(std::llround((seconds > 0 ? seconds : sc.time_limit) * 1000.0));
    examples::LatencySamples update_ns(static_cast<std::size_t>(limit_ms) + 16);
    const Duration period{1000000};  // 1 kHz
    int64_t frame_k = 0;
    int64_t tick = 0;
    bool error = false;
    std::printf("ros2_control-shaped loop: %s, 1 kHz in simulated time, up to %.1f s\n", sc.name.c_str(), limit_ms / 1000.0);
    for (; tick <= limit_ms; ++tick) {
      const Time now{t0.ns + tick * period.ns};
      // The camera node publishes at camera_hz; the subscriber hands the percept over.
      if (tick == frame_k * 1000 / sc.camera_hz) {
        hardware.plant().snapshot(snap, tick, controller.output().track_colour);
        core::Percept p;
        if (camera.frame(snap, frame_k, p)) controller.percept_callback(p);
        ++frame_k;
      }
      hardware.read(now, period);
      const int64_t a = examples::monotonic_ns();
      const return_type r = controller.update(now, period);
      update_ns.record(examples::monotonic_ns() - a);
      if (hardware.write(now, period) != return_type::OK) {
        std::printf("write rejected a non-finite command at tick %lld\n", static_cast<long long>(tick));
        error = true;
        break;
      }
      if (r != return_type::OK) {
        error = true;
        break;
      }
      if (controller.output().status == core::Status::kTaskDone) break;
    }
    const core::ControllerOutput& out = controller.output();
    examples::SimPlant& plant = hardware.plant();
    std::printf("ran %lld ms; final status %s, action %s; rings on their pegs %d of %d\n", static_cast<long long>(out.tick),
                core::status_name(out.status), core::action_name(out.action), plant.rings_on_pegs(), plant.ring_count());
    std::printf("latency (microseconds):\n");
    update_ns.print("update(time, period)");
    if (out.status == core::Status::kTaskDone) {
      const bool ok = plant.rings_on_pegs() == plant.ring_count();
      std::printf(ok ? "task done: every ring on its peg\n" : "task declared done, but not every ring is on its peg\n");
      return ok ? 0 : 1;
    }
    if (error) {
      std::printf("update returned ERROR: %s\n", core::status_name(out.status));
      return 1;
    }
    if (seconds > 0) {
      std::printf("time up after %.1f s, no safe stop\n", seconds);
      return 0;
    }
    std::printf("time limit reached before the task was done\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "surgauto_example_ros2_control: %s\n", e.what());
    return 3;
  }
}
