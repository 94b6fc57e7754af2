#pragma once
// The ros2_control shape (docs/examples.md): stand-ins for the ROS types, and SurgautoController,
// the part to paste -- the surgauto core behind on_configure / on_activate / update.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "example_task.hpp"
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

namespace surgauto::examples {

using namespace ros2_shaped;

// The interfaces, by name: the controller claims them in this order.
// The tool pose as a Cartesian pose interface (position, orientation x y z w: geometry_msgs/Pose
// order), the gripper as its own.
inline const std::vector<std::string> kStateNames = {"panda/tcp.x",  "panda/tcp.y",  "panda/tcp.z",   "panda/tcp.qx",
                                                     "panda/tcp.qy", "panda/tcp.qz", "panda/tcp.qw",  "gripper/width",
                                                     "gripper/grasped"};
inline const std::vector<std::string> kCommandNames = {"panda/tcp.x",  "panda/tcp.y",  "panda/tcp.z",     "panda/tcp.qx",
                                                       "panda/tcp.qy", "panda/tcp.qz", "panda/tcp.qw",    "gripper/command",
                                                       "gripper/width"};
enum StateIndex { kSx = 0, kSy, kSz, kSqx, kSqy, kSqz, kSqw, kSWidth, kSGrasped };
enum CommandIndex { kCx = 0, kCy, kCz, kCqx, kCqy, kCqz, kCqw, kCGripper, kCWidth };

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
    if (controller_.configure(task_->config) != core::Status::kOk) {
      std::fprintf(stderr, "on_configure: %s: %s\n", controller_.config_error().field, controller_.config_error().reason);
      return CallbackReturn::ERROR;
    }
    return CallbackReturn::SUCCESS;
  }

  /// The same from a ready configuration (tests: a recorded session's).
  CallbackReturn on_configure(const core::ControllerConfig& config) {
    return controller_.configure(config) == core::Status::kOk ? CallbackReturn::SUCCESS : CallbackReturn::ERROR;
  }

  /// Not real-time: the controller manager hands over the loaned interfaces (in the order of the
  /// configurations above); the core starts afresh: its clock is 0 at the first update(), whose ROS
  /// time becomes the origin that percept stamps are taken from.
  CallbackReturn on_activate(std::vector<StateInterface> state, std::vector<CommandInterface> command, const Time& /*time*/) {
    if (state.size() != kStateNames.size() || command.size() != kCommandNames.size()) return CallbackReturn::ERROR;
    state_interfaces_ = std::move(state);
    command_interfaces_ = std::move(command);
    controller_.reset();
    origin_ns_ = -1;
    return CallbackReturn::SUCCESS;
  }

  /// The percept topic's subscriber callback (non-real-time thread): hands the percept over, stamped
  /// in ROS time (ns); update() puts it on the controller's clock.
  void percept_callback(const core::Percept& percept_ros_time) noexcept { percept_buffer_.writeFromNonRT(percept_ros_time); }

  /// One control period. Must be real-time safe: no allocation, no lock, no I/O, no throw; time is
  /// passed in: the core advances by `period`, the real time since the previous update.
  return_type update(const Time& time, const Duration& period) noexcept {
    if (origin_ns_ < 0) origin_ns_ = time.nanoseconds();  // the first update is the controller's time 0
    in_.period_ns = period.nanoseconds();
    core::PoseMsg m;
    m.position = {state_interfaces_[kSx].get_value(), state_interfaces_[kSy].get_value(), state_interfaces_[kSz].get_value()};
    m.orientation = {state_interfaces_[kSqx].get_value(), state_interfaces_[kSqy].get_value(), state_interfaces_[kSqz].get_value(),
                     state_interfaces_[kSqw].get_value()};
    const core::Pose measured = core::from_pose_msg(m);
    in_.robot.tcp_position = measured.position;
    in_.robot.tcp_orientation = measured.orientation;
    in_.robot.gripper_width = state_interfaces_[kSWidth].get_value();
    in_.robot.gripper_grasped = state_interfaces_[kSGrasped].get_value() > 0.5;
    in_.percept = *percept_buffer_.readFromRT();
    in_.percept.time_ns -= origin_ns_;  // ROS time to the controller's clock
    in_.percept.scene_time_ns -= origin_ns_;

    const core::Status s = controller_.step(in_, out_);

    const core::PoseMsg c = core::to_pose_msg(out_.setpoint);  // the full pose, finger heading included
    command_interfaces_[kCx].set_value(c.position.x);
    command_interfaces_[kCy].set_value(c.position.y);
    command_interfaces_[kCz].set_value(c.position.z);
    command_interfaces_[kCqx].set_value(c.orientation.x);
    command_interfaces_[kCqy].set_value(c.orientation.y);
    command_interfaces_[kCqz].set_value(c.orientation.z);
    command_interfaces_[kCqw].set_value(c.orientation.w);
    // The gripper command starts on its event (0 none, 1 open, 2 close): no change detection here.
    command_interfaces_[kCGripper].set_value(static_cast<double>(static_cast<int>(out_.gripper_event)));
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
  int64_t origin_ns_ = -1;  ///< ROS time of the first update, ns (-1: none yet; read and written by update() only)
  core::ControllerInput in_;
  core::ControllerOutput out_;
};

}  // namespace surgauto::examples
