// The surgauto core behind a ros2_control-shaped controller (docs/examples.md).
//
// ros2_control's shape: a controller_interface::ControllerInterface whose on_configure() reserves
// memory and reads parameters, whose on_activate() claims the loaned state and command interfaces,
// and whose update(time, period) -- documented "must be real-time safe" -- reads state
// interfaces and writes command interfaces; the controller manager calls read() on the hardware,
// update() on the controllers, write() on the hardware, every period. Time is passed in, never
// read. Topics reach the real-time side through realtime_tools::RealtimeBuffer.
//
// This file has three parts:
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

#include "rt_stats.hpp"
#include "sim_plant.hpp"
#include "surgauto/core/controller.hpp"
#include "triple_buffer.hpp"

namespace ros2_shaped {

// ---- 1. Stand-ins for rclcpp / hardware_interface / controller_interface / realtime_tools ------

/// rclcpp::Time and rclcpp::Duration: integer nanoseconds.
struct Time {
  int64_t ns = 0;
  int64_t nanoseconds() const noexcept { return ns; }
  double seconds() const noexcept { return static_cast<double>(ns) * 1e-9; }
};
struct Duration {
  int64_t ns = 0;
  int64_t nanoseconds() const noexcept { return ns; }
  double seconds() const noexcept { return static_cast<double>(ns) * 1e-9; }
};

enum class return_type { OK, ERROR };                      // controller_interface::return_type
enum class CallbackReturn { SUCCESS, FAILURE, ERROR };     // lifecycle callbacks

/// A named double owned by the hardware (hardware_interface::StateInterface / CommandInterface).
struct StateInterface {
  std::string name;
  const double* value = nullptr;
  double get_value() const noexcept { return *value; }
};
struct CommandInterface {
  std::string name;
  double* value = nullptr;
  bool set_value(double v) noexcept {
    *value = v;
    return true;
  }
};

struct InterfaceConfiguration {
  std::vector<std::string> names;  ///< claimed in this order (controller_interface::interface_configuration_type::INDIVIDUAL)
};

/// realtime_tools::RealtimeBuffer: a non-real-time writer, a real-time reader, no lock on the
/// reader's side (here: a wait-free triple buffer).
template <class T>
class RealtimeBuffer {
 public:
  void writeFromNonRT(const T& v) noexcept { buffer_.write(v); }
  const T* readFromRT() noexcept { return &buffer_.read(); }

 private:
  surgauto::examples::TripleBuffer<T> buffer_;
};

}  // namespace ros2_shaped

namespace {

using namespace surgauto;
using namespace ros2_shaped;

// The interfaces, by name: the controller claims them in this order.
const std::vector<std::string> kStateNames = {"panda/tcp.x", "panda/tcp.y", "panda/tcp.z", "gripper/width", "gripper/grasped"};
const std::vector<std::string> kCommandNames = {"panda/tcp.x",     "panda/tcp.y",   "panda/tcp.z",
                                                "panda/tcp.yaw",   "gripper/action", "gripper/width"};
enum StateIndex { kSx = 0, kSy, kSz, kSWidth, kSGrasped };
enum CommandIndex { kCx = 0, kCy, kCz, kCYaw, kCGripper, kCWidth };

// ---- 2. The part to paste: the core behind a ros2_control controller --------------------------

class SurgautoController {
 public:
  InterfaceConfiguration state_interface_configuration() const { return {kStateNames}; }
  InterfaceConfiguration command_interface_configuration() const { return {kCommandNames}; }

  /// Not real-time: reads the parameters, loads the fixtures (DMPs, ontology, scenario) and
  /// configures the core, which allocates everything it will ever use here.
  CallbackReturn on_configure(const std::string& fixtures_dir, const std::string& scenario_path) {
    try {
      task_ = std::make_unique<examples::TaskSetup>(examples::load_task(fixtures_dir, scenario_path));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "on_configure: %s\n", e.what());
      return CallbackReturn::ERROR;
    }
    if (controller_.configure(task_->config) != core::Status::kOk) return CallbackReturn::ERROR;
    return CallbackReturn::SUCCESS;
  }

  /// Not real-time: the controller manager hands over the loaned interfaces (in the order of the
  /// configurations above); the core starts afresh; time starts at `time`.
  CallbackReturn on_activate(std::vector<StateInterface> state, std::vector<CommandInterface> command, const Time& time) {
    if (state.size() != kStateNames.size() || command.size() != kCommandNames.size()) return CallbackReturn::ERROR;
    state_interfaces_ = std::move(state);
    command_interfaces_ = std::move(command);
    controller_.reset();
    activated_ns_ = time.nanoseconds();
    return CallbackReturn::SUCCESS;
  }

  /// The percept topic's subscriber callback (non-real-time thread): hands the percept over.
  void percept_callback(const core::Percept& percept) noexcept { percept_buffer_.writeFromNonRT(percept); }

  /// One control period. Must be real-time safe: no allocation, no lock, no I/O, no throw; time is
  /// passed in (the core's integer tick is the whole milliseconds since activation).
  return_type update(const Time& time, const Duration& /*period*/) noexcept {
    in_.tick = (time.nanoseconds() - activated_ns_) / 1000000;
    in_.robot.time_ms = in_.tick;
    in_.robot.tcp_position = core::Vec3(state_interfaces_[kSx].get_value(), state_interfaces_[kSy].get_value(),
                                        state_interfaces_[kSz].get_value());
    in_.robot.gripper_width = state_interfaces_[kSWidth].get_value();
    in_.robot.gripper_grasped = state_interfaces_[kSGrasped].get_value() > 0.5;
    in_.percept = *percept_buffer_.readFromRT();

    const core::Status s = controller_.step(in_, out_);

    command_interfaces_[kCx].set_value(out_.setpoint.x());
    command_interfaces_[kCy].set_value(out_.setpoint.y());
    command_interfaces_[kCz].set_value(out_.setpoint.z());
    command_interfaces_[kCYaw].set_value(out_.yaw);
    command_interfaces_[kCGripper].set_value(static_cast<double>(static_cast<int>(out_.gripper)));
    command_interfaces_[kCWidth].set_value(out_.gripper_width);
    // A latched safe stop keeps commanding the hold set-point; ERROR tells the manager.
    return core::is_ok(s) || s == core::Status::kStalePercept || s == core::Status::kTaskDone ? return_type::OK
                                                                                               : return_type::ERROR;
  }

  const core::ControllerOutput& output() const noexcept { return out_; }
  const examples::TaskSetup& task() const noexcept { return *task_; }

 private:
  std::unique_ptr<examples::TaskSetup> task_;
  core::Controller controller_;
  RealtimeBuffer<core::Percept> percept_buffer_;
  std::vector<StateInterface> state_interfaces_;
  std::vector<CommandInterface> command_interfaces_;
  int64_t activated_ns_ = 0;
  core::ControllerInput in_;
  core::ControllerOutput out_;
};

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
