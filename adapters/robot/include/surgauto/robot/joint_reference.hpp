#pragma once
// The arm's joint reference: what a robot's own joint interpolator makes of a joint target
// (libfranka's motion generators, a ros2_control joint trajectory controller). Joints move toward
// the commanded target within the velocity and acceleration limits, braking in time and landing
// exactly; a far target is approached on the straight joint segment to it. Stepped by the real
// elapsed time of each tick (integer nanoseconds; integrated in equal sub-steps of at most 1 ms).
// The physics world's arm (sim::PhysicsArm) tracks this reference with its actuators; nothing
// here knows of rings, fingers or contacts.
// command() and step() are real-time safe: no allocation, no I/O, no throw.
#include <cstdint>

#include "surgauto/core/robot_state.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_interface.hpp"

namespace surgauto::robot {

struct ArmOptions {
  /// rad/s^2 (panda-and-camera.md), used with a margin: acceleration_scale x these.
  Joints max_acceleration = (Joints() << 16.5, 8.25, 13.75, 13.75, 16.5, 22.0, 22.0).finished();
  double acceleration_scale = 0.8;
  double velocity_scale = 0.9;  ///< fraction of the URDF velocity limits used
  /// rad: a target further than this from the arm is approached on the straight joint segment to
  /// it (every joint's speed in proportion to its error, the slowest setting the pace), as the
  /// robot-side IK certified that segment; nearer targets, each joint on its own.
  double synchronize_above = 0.1;
};

class JointReference {
 public:
  /// Starts at rest at q_start (clamped into the soft limits).
  JointReference(const Kinematics& kinematics, const Joints& q_start, ArmOptions options = {});

  /// Takes the command's joint target; refuses a non-finite command (any field) or a target
  /// outside the soft limits, keeping the last target. The gripper fields are not read here.
  RobotStatus command(const core::RobotCommand& command) noexcept;
  /// Advances the reference by period_ns (nothing for period_ns <= 0).
  void step(int64_t period_ns) noexcept;

  const Joints& q() const noexcept { return q_; }
  const Joints& dq() const noexcept { return dq_; }
  const Joints& target() const noexcept { return target_; }
  const ArmOptions& options() const noexcept { return options_; }

 private:
  void tick(double dt) noexcept;  // one sub-step of dt seconds (<= 1 ms)

  const Kinematics& kin_;
  ArmOptions options_;
  Joints q_, dq_, target_;
  bool synchronized_ = false;  // the target was far when given: every joint in proportion (tick())
};

}  // namespace surgauto::robot
