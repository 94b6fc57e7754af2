#pragma once
// The gripper (Panda hand) as a few oriented boxes, for rendering and for removing the robot's
// own points from a cloud (self-filtering). Vertical approach: the hand points straight down.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace surgauto::camera {

/// An oriented box with a flat colour.
struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  ///< columns: the box's unit axes
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.01);  ///< half extents along those axes
  std::array<unsigned char, 3> rgb{128, 128, 128};
};

struct GripperPose {
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();  ///< tool centre point (between the fingertips)
  double yaw = 0.0;      ///< angle of the fingers' closing axis from base +y about +z, rad
  double opening = 0.08; ///< distance between the fingers, m (0 .. 0.08)
};

inline constexpr int kGripperBoxes = 4;  ///< two fingers, the hand, the wrist/arm above it

/// Unit closing axis of the fingers (horizontal).
Eigen::Vector3d gripper_closing_axis(const GripperPose& g);

/// The boxes of the gripper at pose g: finger -, finger +, hand, wrist.
std::array<Box, kGripperBoxes> gripper_boxes(const GripperPose& g);

/// True when p lies inside one of the gripper's boxes inflated by margin on every side.
bool inside_gripper(const GripperPose& g, const Eigen::Vector3d& p, double margin);

/// Centre of a flat ring held by the gripper: the fingers hold the tube at the TCP, so the ring's
/// centre lies one major radius away along the closing axis (side +1 or -1).
Eigen::Vector3d held_ring_centre(const GripperPose& g, double major_radius, int side);

}  // namespace surgauto::camera
