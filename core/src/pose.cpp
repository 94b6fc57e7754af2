// Pose conversions (pose.hpp).
#include "surgauto/core/pose.hpp"

#include <cmath>

namespace surgauto::core {

Quat tool_down(double heading) noexcept {
  const double c = std::cos(heading), s = std::sin(heading);
  Mat3 r;
  r << -c, -s, 0.0,  //
      -s, c, 0.0,    //
      0.0, 0.0, -1.0;
  return Quat(r).normalized();
}

double finger_heading(const Quat& orientation) noexcept {
  const Vec3 y = orientation.toRotationMatrix().col(1);
  return std::atan2(-y.x(), y.y());
}

std::array<double, 16> to_franka_o_t_ee(const Pose& pose) noexcept {
  const Mat3 r = pose.orientation.normalized().toRotationMatrix();
  std::array<double, 16> m{};
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) m[static_cast<std::size_t>(4 * c + row)] = r(row, c);
  for (int row = 0; row < 3; ++row) m[static_cast<std::size_t>(12 + row)] = pose.position[row];
  m[15] = 1.0;
  return m;
}

Pose from_franka_o_t_ee(const std::array<double, 16>& m) noexcept {
  Mat3 r;
  for (int c = 0; c < 3; ++c)
    for (int row = 0; row < 3; ++row) r(row, c) = m[static_cast<std::size_t>(4 * c + row)];
  Pose p;
  p.orientation = Quat(r).normalized();
  p.position = Vec3(m[12], m[13], m[14]);
  return p;
}

PoseMsg to_pose_msg(const Pose& pose) noexcept {
  PoseMsg m;
  m.position = {pose.position.x(), pose.position.y(), pose.position.z()};
  const Quat q = pose.orientation.normalized();
  m.orientation = {q.x(), q.y(), q.z(), q.w()};
  return m;
}

Pose from_pose_msg(const PoseMsg& m) noexcept {
  Pose p;
  p.position = Vec3(m.position.x, m.position.y, m.position.z);
  p.orientation = Quat(m.orientation.w, m.orientation.x, m.orientation.y, m.orientation.z).normalized();
  return p;
}

Vec3 rotation_vector(const Quat& q_in) noexcept {
  Quat q = q_in;
  if (q.w() < 0) q.coeffs() = -q.coeffs();  // the shorter way round
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // small angle: sin(a/2) ~ a/2
  const double angle = 2.0 * std::atan2(s, q.w());
  return v * (angle / s);
}

Quat quaternion_exp(const Vec3& w) noexcept {
  const double angle = w.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * w.x(), 0.5 * w.y(), 0.5 * w.z()).normalized();
  const Vec3 axis = w / angle;
  const double h = 0.5 * angle;
  const double s = std::sin(h);
  return Quat(std::cos(h), axis.x() * s, axis.y() * s, axis.z() * s);
}

double angle_between(const Quat& a, const Quat& b) noexcept {
  return rotation_vector(b * a.conjugate()).norm();
}

double wrap_angle(double a) noexcept {
  constexpr double kPi = 3.141592653589793;
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

double planar_angle(const Vec3& v) noexcept { return std::atan2(v.y(), v.x()); }

}  // namespace surgauto::core
