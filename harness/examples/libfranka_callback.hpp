#pragma once
// The libfranka shape (docs/examples.md): stand-ins for the libfranka types, and CoreCallback, the
// part to paste into a real controller -- the surgauto core inside the 1 kHz control callback.
#include <array>
#include <cmath>
#include <cstdint>

#include "rt_stats.hpp"
#include "surgauto/core/controller.hpp"
#include "triple_buffer.hpp"

namespace franka_shaped {

// ---- 1. Stand-ins for franka::Duration, franka::RobotState, franka::CartesianPose -------------

/// Elapsed time in whole milliseconds (franka::Duration).
class Duration {
 public:
  constexpr explicit Duration(uint64_t ms = 0) noexcept : ms_(ms) {}
  constexpr uint64_t toMSec() const noexcept { return ms_; }
  constexpr double toSec() const noexcept { return static_cast<double>(ms_) * 1e-3; }

 private:
  uint64_t ms_;
};

/// The measured state (the fields of franka::RobotState this controller reads). O_T_EE is the
/// end-effector pose in the base frame, a 4x4 matrix in column-major order, as in libfranka. The
/// gripper is a separate device in libfranka (franka::Gripper); its width is included here.
struct RobotState {
  std::array<double, 7> q{};
  std::array<double, 7> dq{};
  std::array<double, 16> O_T_EE{};
  double gripper_width = 0.0;
  bool gripper_grasped = false;
};

enum class GripperCommand : int8_t { kNone = 0, kOpen = 1, kGrasp = 2 };

/// The command (franka::CartesianPose plus the gripper request, which a real controller forwards
/// to the non-real-time franka::Gripper thread).
struct Command {
  std::array<double, 16> O_T_EE{};
  GripperCommand gripper = GripperCommand::kNone;
  double gripper_width = 0.08;
  bool motion_finished = false;  ///< franka::MotionFinished(command)
};

inline bool is_finite(const Command& c) noexcept {
  for (double v : c.O_T_EE)
    if (!std::isfinite(v)) return false;
  return std::isfinite(c.gripper_width);
}

}  // namespace franka_shaped

namespace surgauto::examples {

// ---- 2. The part to paste: the core inside the callback ---------------------------------------

/// The user's controller. Construct (and so configure the core) before Robot::control(); the
/// call operator is the callback. Everything it touches is allocated here.
class CoreCallback {
 public:
  /// Set-up (allocates): configures the core; percepts come from another thread through `percepts`.
  CoreCallback(const core::ControllerConfig& config, TripleBuffer<core::Percept>& percepts, int64_t tick_limit,
               std::size_t samples)
      : percepts_(percepts), tick_limit_(tick_limit), step_ns_(samples) {
    configured_ = controller_.configure(config);
  }
  core::Status configured() const noexcept { return configured_; }

  /// The 1 kHz callback. Real-time safe: no allocation, no lock, no I/O, no throw. The core reads
  /// no clock: it advances by the period libfranka passes in (whole milliseconds).
  franka_shaped::Command operator()(const franka_shaped::RobotState& state, franka_shaped::Duration period) noexcept {
    tick_ += static_cast<int64_t>(period.toMSec());
    in_.period_ns = static_cast<int64_t>(period.toMSec()) * core::kNsPerMs;  // the real elapsed time: 2 ms after a missed cycle
    in_.robot.q = state.q;
    in_.robot.dq = state.dq;
    const core::Pose measured = core::from_franka_o_t_ee(state.O_T_EE);
    in_.robot.tcp_position = measured.position;
    in_.robot.tcp_orientation = measured.orientation;
    in_.robot.gripper_width = state.gripper_width;
    in_.robot.gripper_grasped = state.gripper_grasped;
    in_.percept = percepts_.read();  // the latest percept, wait-free (a copy: the core keeps none)

    const int64_t t0 = examples::monotonic_ns();  // instrumentation of this example, not the core
    const core::Status s = controller_.step(in_, out_);
    step_ns_.record(examples::monotonic_ns() - t0);

    franka_shaped::Command cmd;
    cmd.O_T_EE = core::to_franka_o_t_ee(out_.setpoint);  // the full pose, finger heading included
    // The gripper is told once, on the tick its command starts (the output's event).
    cmd.gripper = out_.gripper_event == core::GripperAction::kClose  ? franka_shaped::GripperCommand::kGrasp
                  : out_.gripper_event == core::GripperAction::kOpen ? franka_shaped::GripperCommand::kOpen
                                                                     : franka_shaped::GripperCommand::kNone;
    cmd.gripper_width = out_.gripper_width;
    const bool stopped = !core::is_ok(s) && s != core::Status::kStalePercept;  // a latched safe stop
    cmd.motion_finished = s == core::Status::kTaskDone || stopped || (tick_limit_ > 0 && tick_ >= tick_limit_);
    if (tick_ == inject_nan_at_) cmd.O_T_EE[12] = std::nan("");  // --inject-nan-at: the loop must abort
    return cmd;
  }

  const core::ControllerOutput& output() const noexcept { return out_; }
  const LatencySamples& step_samples() const noexcept { return step_ns_; }
  void inject_nan_at(int64_t tick) noexcept { inject_nan_at_ = tick; }

 private:
  core::Controller controller_;
  core::Status configured_ = core::Status::kNotConfigured;
  TripleBuffer<core::Percept>& percepts_;
  core::ControllerInput in_;
  core::ControllerOutput out_;
  int64_t tick_ = 0;
  int64_t tick_limit_ = 0;
  int64_t inject_nan_at_ = -1;
  LatencySamples step_ns_;
};

}  // namespace surgauto::examples
