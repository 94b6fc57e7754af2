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
#include "example_task.hpp"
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
  void on_configure(const examples::TaskSetup& task) {
    plant_ = examples::make_plant(task, core::period_of_rate(task.scenario.robot_hz));  // the controller manager's rate
    read(Time{}, Duration{});
    for (int i = 0; i < 7; ++i) command_[static_cast<std::size_t>(i)] = state_[static_cast<std::size_t>(i)];  // hold where it is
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
    state_[kSqx] = s.tcp_orientation.x();
    state_[kSqy] = s.tcp_orientation.y();
    state_[kSqz] = s.tcp_orientation.z();
    state_[kSqw] = s.tcp_orientation.w();
    state_[kSWidth] = s.gripper_width;
    state_[kSGrasped] = s.gripper_grasped ? 1.0 : 0.0;
    return return_type::OK;
  }
  return_type write(const Time&, const Duration& period) {
    for (double v : command_)
      if (!std::isfinite(v)) return return_type::ERROR;
    core::PoseMsg m;
    m.position = {command_[kCx], command_[kCy], command_[kCz]};
    m.orientation = {command_[kCqx], command_[kCqy], command_[kCqz], command_[kCqw]};
    plant_->command(core::from_pose_msg(m), static_cast<core::GripperAction>(static_cast<int>(command_[kCGripper])), command_[kCWidth]);
    plant_->step(period.nanoseconds());
    return return_type::OK;
  }
  robot::SimPlant& plant() { return *plant_; }

 private:
  std::unique_ptr<robot::SimPlant> plant_;
  std::array<double, 9> state_{};
  std::array<double, 9> command_{};
};

int usage(const char* msg) {
  std::fprintf(stderr, "surgauto_example_ros2_control: %s\n", msg);
  std::fprintf(stderr, "usage: surgauto_example_ros2_control [--seconds S] [--scenario FILE] [--fixtures DIR]\n");
  return 3;
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0;
  std::string scenario_path = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml";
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
    hardware.on_configure(controller.task());
    const Time t0{1700000000LL * 1000000000LL};  // any epoch: the controller counts from activation
    if (controller.on_activate(hardware.export_state_interfaces(), hardware.export_command_interfaces(), t0) !=
        CallbackReturn::SUCCESS)
      return 3;
    camera::SimulatedCamera camera(sc.board, sc.camera_seed, sc.full_perception_every);
    camera::SceneSnapshot snap;

    const int64_t limit_ns = static_cast<int64_t>(std::llround((seconds > 0 ? seconds : sc.time_limit) * 1e9));
    const Duration period{core::period_of_rate(sc.robot_hz)};  // the controller manager's rate (the scenario's)
    examples::LatencySamples update_ns(static_cast<std::size_t>(limit_ns / period.ns) + 16);
    int64_t frame_k = 0;
    int64_t tick = 0;
    bool error = false;
    std::printf("ros2_control-shaped loop: %s, %d Hz in simulated time, up to %.1f s\n", sc.name.c_str(), sc.robot_hz, limit_ns / 1e9);
    for (; tick * period.ns <= limit_ns; ++tick) {
      const Time now{t0.ns + tick * period.ns};
      // The camera node publishes at camera_hz, its frames stamped in ROS time; the subscriber
      // hands each percept over.
      while (frame_k * core::kNsPerS / sc.camera_hz <= tick * period.ns) {
        harness::snapshot_of(hardware.plant(), now.ns, controller.output().track_colour, snap);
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
    robot::SimPlant& plant = hardware.plant();
    const int ring_count = static_cast<int>(plant.rings().size());
    std::printf("ran %.3f s; final status %s, action %s; rings on their pegs %d of %d\n", core::seconds(out.time_ns),
                core::status_name(out.status), controller.task().loop.action_name(out.action).c_str(), plant.rings_on_pegs(), ring_count);
    std::printf("latency (microseconds):\n");
    update_ns.print("update(time, period)");
    if (out.status == core::Status::kTaskDone) {
      const bool ok = plant.rings_on_pegs() == ring_count;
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
