#include "surgauto/camera/gripper.hpp"

#include <algorithm>
#include <cmath>

namespace surgauto::camera {

Eigen::Vector3d gripper_closing_axis(const GripperPose& g) {
  return {-std::sin(g.yaw), std::cos(g.yaw), 0.0};
}

std::array<Box, kGripperBoxes> gripper_boxes(const GripperPose& g) {
  // Sizes after the Panda hand (panda-and-camera.md): fingers about 5.4 cm long hanging below the
  // hand, the hand 20 cm across the closing axis, the wrist/arm a 9 cm column above it.
  const Eigen::Vector3d f = gripper_closing_axis(g);
  const Eigen::Vector3d h(std::cos(g.yaw), std::sin(g.yaw), 0.0);
  Eigen::Matrix3d axes;
  axes.col(0) = f;
  axes.col(1) = h;
  axes.col(2) = Eigen::Vector3d::UnitZ();
  const double open = std::clamp(g.opening, 0.0, 0.08);
  std::array<Box, kGripperBoxes> b;
  for (auto& x : b) x.axes = axes;
  const double finger_half_f = 0.009;
  for (int s = 0; s < 2; ++s) {
    const double side = s == 0 ? -1.0 : 1.0;
    b[s].centre = g.tcp + side * (open / 2 + finger_half_f) * f + Eigen::Vector3d(0, 0, 0.019);
    b[s].half = {finger_half_f, 0.010, 0.027};
    b[s].rgb = {70, 70, 72};
  }
  b[2].centre = g.tcp + Eigen::Vector3d(0, 0, 0.078);
  b[2].half = {0.10, 0.03, 0.032};
  b[2].rgb = {205, 205, 208};
  b[3].centre = g.tcp + Eigen::Vector3d(0, 0, 0.255);
  b[3].half = {0.045, 0.045, 0.145};
  b[3].rgb = {225, 225, 225};
  return b;
}

bool inside_gripper(const GripperPose& g, const Eigen::Vector3d& p, double margin) {
  for (const auto& b : gripper_boxes(g)) {
    const Eigen::Vector3d local = b.axes.transpose() * (p - b.centre);
    if ((local.array().abs() <= b.half.array() + margin).all()) return true;
  }
  return false;
}

Eigen::Vector3d held_ring_centre(const GripperPose& g, double major_radius, int side) {
  return g.tcp + (side >= 0 ? 1.0 : -1.0) * major_radius * gripper_closing_axis(g);
}

}  // namespace surgauto::camera
