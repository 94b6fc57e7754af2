#pragma once
// Forward kinematics and the geometric Jacobian of the loaded chain. Real-time safe after
// construction: no allocation, no I/O, no throw.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/core/robot_state.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace surgauto::robot {

using Joints = Eigen::Matrix<double, kJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, kJoints>;  ///< rows: linear (3), angular (3), base frame
/// Moving frames: [0] the base, [i] the frame after joint i (i = 1..7).
using Frames = std::array<Eigen::Isometry3d, kJoints + 1>;

class Kinematics {
 public:
  explicit Kinematics(const RobotModel& model);

  /// All moving frames at q. Real-time safe.
  void frames(const Joints& q, Frames& out) const noexcept;
  /// Tool centre point pose (base from tool) at q. Real-time safe.
  Eigen::Isometry3d tcp(const Joints& q) const noexcept;
  /// Tool pose and the geometric Jacobian of the tool centre point at q. Real-time safe.
  void tcp_and_jacobian(const Joints& q, Eigen::Isometry3d& tcp, Jacobian& jacobian) const noexcept;
  /// Tool pose from already computed frames.
  Eigen::Isometry3d tcp_from(const Frames& f) const noexcept { return f[kJoints] * flange_from_tcp_; }

  const Joints& soft_lower() const noexcept { return soft_lower_; }
  const Joints& soft_upper() const noexcept { return soft_upper_; }
  const Joints& hard_lower() const noexcept { return hard_lower_; }
  const Joints& hard_upper() const noexcept { return hard_upper_; }
  const Joints& max_velocity() const noexcept { return max_velocity_; }
  /// True when lower <= q <= upper (soft limits) for every joint.
  bool within_soft_limits(const Joints& q) const noexcept;

 private:
  std::array<Eigen::Isometry3d, kJoints> origin_;
  std::array<Eigen::Vector3d, kJoints> axis_;
  std::array<bool, kJoints> axis_is_z_{};
  Eigen::Isometry3d flange_from_tcp_;
  Joints soft_lower_, soft_upper_, hard_lower_, hard_upper_, max_velocity_;
};

/// Conversions between the core's plain joint array and the adapter's Eigen vector.
inline Joints to_joints(const core::JointVector& q) noexcept { return Eigen::Map<const Joints>(q.data()); }
inline core::JointVector to_joint_vector(const Joints& q) noexcept {
  core::JointVector out;
  Eigen::Map<Joints>(out.data()) = q;
  return out;
}

/// Pose of one collision shape given the moving frames and the finger position (width / 2).
Eigen::Isometry3d shape_pose(const CollisionShape& shape, const Frames& frames, double finger) noexcept;

}  // namespace surgauto::robot
