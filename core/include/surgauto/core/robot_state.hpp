#pragma once
// What the core receives from a robot adapter every tick, and the joint/gripper command it hands
// back. Plain values: fixed-size, no allocation, trivially copyable, so they can cross a 1 kHz
// callback (libfranka-style) or be written to a session file field by field.
// Frame: the robot base frame (x forward, y left, z up), metres, radians, milliseconds.
#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/types.hpp"

namespace surgauto::core {

using JointVector = std::array<double, kJoints>;

/// The robot as measured at one tick.
struct RobotState {
  int64_t time_ns = 0;                          ///< time of the measurement, ns (informative: the controller keeps its own clock)
  JointVector q{};                              ///< joint positions, rad
  JointVector dq{};                             ///< joint velocities, rad/s
  Eigen::Vector3d tcp_position = Eigen::Vector3d::Zero();  ///< tool centre point, m
  /// Tool orientation (unit quaternion, base from tool). Tool z points out of the hand.
  Eigen::Quaterniond tcp_orientation = Eigen::Quaterniond::Identity();
  double gripper_width = 0.0;                   ///< distance between the finger pads, m
  /// The gripper reports it is closed on an object (a real gripper's "is grasped": it stopped
  /// closing before reaching its commanded width). Not a ground-truth "ring held".
  bool gripper_grasped = false;
};

/// What the gripper should do. kNone keeps the current motion going.
enum class GripperAction : int32_t {
  kNone = 0,   ///< no new gripper command
  kOpen = 1,   ///< open to `gripper_width`
  kClose = 2,  ///< close (grasp); stops on an object
};

/// A command to the arm: joint position targets (the adapter moves toward them within its
/// velocity and acceleration limits) and a gripper action.
struct RobotCommand {
  JointVector q_target{};
  GripperAction gripper = GripperAction::kNone;
  double gripper_width = 0.08;  ///< target opening for kOpen, m
};

/// True when every number in the command is finite (checked before it is sent to a robot).
/// Real-time safe: no allocation, no I/O, no throw.
inline bool is_finite(const RobotCommand& c) noexcept {
  for (double v : c.q_target)
    if (!is_finite(v)) return false;
  return is_finite(c.gripper_width);
}

/// True when every number in the state is finite. Real-time safe.
inline bool is_finite(const RobotState& s) noexcept {
  for (int i = 0; i < kJoints; ++i)
    if (!is_finite(s.q[i]) || !is_finite(s.dq[i])) return false;
  return all_finite(s.tcp_position) && all_finite(s.tcp_orientation.coeffs()) &&
         is_finite(s.gripper_width);
}

}  // namespace surgauto::core
