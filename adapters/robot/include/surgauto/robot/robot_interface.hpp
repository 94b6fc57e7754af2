#pragma once
// What any robot adapter offers the controller: the measured state, a command sink and a clock
// step. The simulated arm implements it; a libfranka-backed adapter would too (state() from
// franka::RobotState, command() into the 1 kHz callback's JointPositions, step() waiting for
// the next control period), so nothing in core/ changes when the real robot is plugged in.
#include <cstdint>

#include "surgauto/core/robot_state.hpp"

namespace surgauto::robot {

/// Outcome of command() and step(). Fixed codes: >= 0 accepted, < 0 rejected.
enum class RobotStatus : int32_t {
  kOk = 0,
  kRejectedNonFinite = -1,   ///< a non-finite number in the command: ignored, motion held
  kRejectedLimits = -2,      ///< target outside the joint limits: ignored, motion held
  kFault = -3,               ///< the robot is in a fault state
};

class RobotInterface {
 public:
  virtual ~RobotInterface() = default;
  /// The latest measured state. Real-time safe.
  virtual const core::RobotState& state() const noexcept = 0;
  /// Sets the joint target and the gripper action for the following steps. Real-time safe.
  virtual RobotStatus command(const core::RobotCommand& command) noexcept = 0;
  /// Advances by period_ns nanoseconds (simulation: integrates; real robot: waits for the next
  /// period(s) and reads the state). Real-time safe.
  virtual RobotStatus step(int64_t period_ns) noexcept = 0;
};

}  // namespace surgauto::robot
