#pragma once
// A tool pose (position + unit quaternion) and the conversions a controller author needs, so that
// no consumer re-derives the finger heading or the homogeneous matrix on its own:
//  - tool_down(heading): the task's grasp orientation, tool z straight down, the fingers' closing
//    axis (tool y) at the heading: (-sin heading, cos heading, 0) in the base frame;
//  - finger_heading(q): the heading of a tool orientation's closing axis;
//  - to_franka_o_t_ee / from_franka_o_t_ee: libfranka's O_T_EE (4x4, column-major);
//  - to_pose_msg: the field layout of a ROS geometry_msgs/Pose (position x y z, orientation
//    x y z w), as ros2_control Cartesian interfaces take it;
//  - rotation_vector / quaternion_exp: the log and exp maps used by the set-point filter.
// All real-time safe: no allocation, no I/O, no throw.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/core/types.hpp"

namespace surgauto::core {

using Quat = Eigen::Quaterniond;

struct Pose {
  Vec3 position = Vec3::Zero();            ///< base frame, m
  Quat orientation = Quat::Identity();     ///< base from tool, unit
};

/// Tool z straight down (-z of the base), tool y (the fingers' closing axis) at `heading`.
Quat tool_down(double heading) noexcept;
/// Heading of the closing axis (tool y) of an orientation, in (-pi, pi]: atan2(-y.x, y.y).
double finger_heading(const Quat& orientation) noexcept;

/// libfranka's O_T_EE: the homogeneous base-from-tool matrix, column-major (16 doubles).
std::array<double, 16> to_franka_o_t_ee(const Pose& pose) noexcept;
/// The inverse of to_franka_o_t_ee (the rotation part re-orthonormalised through a quaternion).
Pose from_franka_o_t_ee(const std::array<double, 16>& o_t_ee) noexcept;

/// geometry_msgs/Pose field layout.
struct PoseMsg {
  struct Point {
    double x = 0, y = 0, z = 0;
  } position;
  struct Quaternion {
    double x = 0, y = 0, z = 0, w = 1;
  } orientation;
};
PoseMsg to_pose_msg(const Pose& pose) noexcept;
Pose from_pose_msg(const PoseMsg& msg) noexcept;

/// The rotation vector (axis times angle, angle in [0, pi]) of a unit quaternion: the log map.
Vec3 rotation_vector(const Quat& q) noexcept;
/// The unit quaternion of a rotation vector: the exp map.
Quat quaternion_exp(const Vec3& w) noexcept;
/// Angle between two orientations, rad, in [0, pi].
double angle_between(const Quat& a, const Quat& b) noexcept;
/// An angle wrapped to (-pi, pi].
double wrap_angle(double a) noexcept;
/// The angle of a vector's projection on the base's xy plane, atan2(y, x).
double planar_angle(const Vec3& v) noexcept;

}  // namespace surgauto::core
