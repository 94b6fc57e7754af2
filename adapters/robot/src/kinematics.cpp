#include "surgauto/robot/kinematics.hpp"

#include <cmath>

namespace surgauto::robot {

Kinematics::Kinematics(const RobotModel& model) : flange_from_tcp_(model.flange_from_tcp) {
  for (int i = 0; i < kJoints; ++i) {
    const JointSpec& j = model.joints[i];
    origin_[i] = j.origin;
    axis_[i] = j.axis;
    axis_is_z_[i] = j.axis == Eigen::Vector3d::UnitZ();
    soft_lower_[i] = j.soft_lower;
    soft_upper_[i] = j.soft_upper;
    hard_lower_[i] = j.hard_lower;
    hard_upper_[i] = j.hard_upper;
    max_velocity_[i] = j.max_velocity;
  }
}

void Kinematics::frames(const Joints& q, Frames& out) const noexcept {
  out[0].setIdentity();
  for (int i = 0; i < kJoints; ++i) {
    Eigen::Isometry3d joint = origin_[i];
    if (axis_is_z_[i]) {
      const double c = std::cos(q[i]), s = std::sin(q[i]);
      Eigen::Matrix3d rz;
      rz << c, -s, 0, s, c, 0, 0, 0, 1;
      joint.linear() = origin_[i].linear() * rz;
    } else {
      joint.linear() = origin_[i].linear() * Eigen::AngleAxisd(q[i], axis_[i]).toRotationMatrix();
    }
    out[i + 1] = out[i] * joint;
  }
}

Eigen::Isometry3d Kinematics::tcp(const Joints& q) const noexcept {
  Frames f;
  frames(q, f);
  return tcp_from(f);
}

void Kinematics::tcp_and_jacobian(const Joints& q, Eigen::Isometry3d& tcp, Jacobian& jacobian) const noexcept {
  Frames f;
  frames(q, f);
  tcp = tcp_from(f);
  const Eigen::Vector3d p = tcp.translation();
  for (int i = 0; i < kJoints; ++i) {
    const Eigen::Vector3d z = f[i + 1].linear() * axis_[i];
    jacobian.block<3, 1>(0, i) = z.cross(p - f[i + 1].translation());
    jacobian.block<3, 1>(3, i) = z;
  }
}

bool Kinematics::within_soft_limits(const Joints& q) const noexcept {
  for (int i = 0; i < kJoints; ++i)
    if (!(q[i] >= soft_lower_[i] && q[i] <= soft_upper_[i])) return false;
  return true;
}

Eigen::Isometry3d shape_pose(const CollisionShape& shape, const Frames& frames, double finger) noexcept {
  Eigen::Isometry3d pose = frames[shape.moving_frame] * shape.frame_from_slide;
  if (!shape.slide_axis.isZero()) {
    Eigen::Isometry3d slide = Eigen::Isometry3d::Identity();
    slide.translation() = shape.slide_axis * finger;
    pose = pose * slide * shape.slide_from_shape;
  }
  return pose;
}

}  // namespace surgauto::robot
