// The jerk-limited set-point follower (safety_filter.hpp).
#include "surgauto/core/safety_filter.hpp"

#include <cmath>

namespace surgauto::core {
namespace {

constexpr double kSpeedMargin = 0.95;  // commanded speeds stay this fraction of the limit

Vec3 clamp_norm(const Vec3& x, double limit) noexcept {
  const double n = x.norm();
  return n > limit && n > 0 ? Vec3(x * (limit / n)) : x;
}

}  // namespace

void SafetyFilter::configure(const LimitSettings& limits) noexcept { limits_ = &limits; }

void SafetyFilter::reset(const Pose& measured) noexcept {
  pose_.position = measured.position;
  pose_.orientation = measured.orientation.normalized();
  v_ = a_ = w_ = alpha_ = Vec3::Zero();
  last_desired_ = measured.position;
  have_desired_ = false;
}

bool SafetyFilter::at_rest() const noexcept {
  return v_.norm() < 1e-6 && a_.norm() < 1e-6 && w_.norm() < 1e-6 && alpha_.norm() < 1e-6;
}

void SafetyFilter::track(const Pose& desired, double dt) noexcept {
  if (!(dt > 0)) return;
  const LimitSettings& l = *limits_;
  const double kv = std::fmin(l.max_jerk / l.max_acceleration, 0.5 / dt), kp = 0.25 * kv;
  const double kvr = std::fmin(l.max_angular_jerk / l.max_angular_acceleration, 0.5 / dt), kpr = 0.25 * kvr;
  const double v_lim = kSpeedMargin * l.max_speed, w_lim = kSpeedMargin * l.max_angular_speed;
  const Vec3 v_d = have_desired_ ? clamp_norm((desired.position - last_desired_) / dt, v_lim) : Vec3::Zero();
  last_desired_ = desired.position;
  have_desired_ = true;
  const Vec3 v_cmd = clamp_norm(v_d + kp * (desired.position - pose_.position), v_lim);
  const Vec3 w_cmd = clamp_norm(kpr * rotation_vector(desired.orientation * pose_.orientation.conjugate()), w_lim);
  step(&v_cmd, &w_cmd, dt);
}

void SafetyFilter::brake(double dt) noexcept {
  have_desired_ = false;  // a resumed motion starts without a stale feed-forward
  if (!(dt > 0)) return;
  step(nullptr, nullptr, dt);
}

void SafetyFilter::step(const Vec3* v_cmd_in, const Vec3* w_cmd_in, double dt) noexcept {
  const LimitSettings& l = *limits_;
  const double kv = std::fmin(l.max_jerk / l.max_acceleration, 0.5 / dt);
  const double kvr = std::fmin(l.max_angular_jerk / l.max_angular_acceleration, 0.5 / dt);
  const Vec3 v_cmd = v_cmd_in ? *v_cmd_in : Vec3::Zero();
  const Vec3 w_cmd = w_cmd_in ? *w_cmd_in : Vec3::Zero();
  // Position.
  const Vec3 a_cmd = clamp_norm(kv * (v_cmd - v_), l.max_acceleration);
  a_ += clamp_norm(a_cmd - a_, l.max_jerk * dt);
  v_ += a_ * dt;
  pose_.position += v_ * dt;
  // Orientation.
  const Vec3 alpha_cmd = clamp_norm(kvr * (w_cmd - w_), l.max_angular_acceleration);
  alpha_ += clamp_norm(alpha_cmd - alpha_, l.max_angular_jerk * dt);
  w_ += alpha_ * dt;
  pose_.orientation = (quaternion_exp(w_ * dt) * pose_.orientation).normalized();
  // Exactly at rest once the remainders are below what a double at this scale resolves.
  if (!v_cmd_in && v_.norm() < 1e-9 && a_.norm() < 1e-7) v_ = a_ = Vec3::Zero();
  if (!w_cmd_in && w_.norm() < 1e-9 && alpha_.norm() < 1e-7) w_ = alpha_ = Vec3::Zero();
}

}  // namespace surgauto::core
