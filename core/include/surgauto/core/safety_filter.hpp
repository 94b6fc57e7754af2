#pragma once
// The last stage of every tick: the set-point a robot is sent follows the desired pose of the
// action within speed, acceleration and jerk limits, for position and orientation alike, and a
// safe stop brakes within the same limits instead of freezing the set-point in one tick.
//
// Each tick of elapsed time dt (the real period, whatever the rate or missed cycles):
//   position   v_cmd = v_d + Kp (p_d - p), |v_cmd| <= 0.95 v_max     (v_d: desired's velocity)
//              a_cmd = Kv (v_cmd - v),     |a_cmd| <= a_max
//              a += clamp(a_cmd - a, j_max dt);  v += a dt;  p += v dt
//   rotation   the same on the rotation vector of q_d q^-1 (no feed-forward: orientation targets
//              change in steps), q = exp(w dt) q
//   brake      v_cmd = 0 (and w_cmd = 0): the set-point comes to rest within the limits.
// So the finite differences of consecutive outputs, (p_k - p_k-1) / dt_k and so on, are the
// filter's v, a and their change: speed <= v_max, |a| <= a_max and jerk <= j_max hold by
// construction up to the small overshoot a cascaded loop has, which the 5 % speed margin and
// Kv = j_max / a_max keep inside the limits (a test checks every recorded and protocol run).
// Kp = Kv / 4 makes the loop critically damped; both are reduced for long ticks (Kv dt <= 0.5).
// All real-time safe: no allocation, no I/O, no throw.
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/pose.hpp"

namespace surgauto::core {

class SafetyFilter {
 public:
  /// Set-up: the limits it enforces (kept by reference: they must outlive the filter).
  void configure(const LimitSettings& limits) noexcept;
  /// Starts at rest at the measured pose (the first output equals it).
  void reset(const Pose& measured) noexcept;
  /// One tick of dt seconds toward the desired pose (dt 0: nothing moves).
  void track(const Pose& desired, double dt) noexcept;
  /// One tick of dt seconds of braking to rest.
  void brake(double dt) noexcept;

  const Pose& pose() const noexcept { return pose_; }
  const Vec3& velocity() const noexcept { return v_; }
  const Vec3& acceleration() const noexcept { return a_; }
  const Vec3& angular_velocity() const noexcept { return w_; }
  const Vec3& angular_acceleration() const noexcept { return alpha_; }
  /// Velocity and acceleration below 1e-6 (m/s, m/s^2, rad/s, rad/s^2): stopped.
  bool at_rest() const noexcept;

 private:
  void step(const Vec3* v_cmd_in, const Vec3* w_cmd_in, double dt) noexcept;

  const LimitSettings* limits_ = nullptr;
  Pose pose_{};
  Vec3 v_ = Vec3::Zero(), a_ = Vec3::Zero(), w_ = Vec3::Zero(), alpha_ = Vec3::Zero();
  Vec3 last_desired_ = Vec3::Zero();
  bool have_desired_ = false;
};

}  // namespace surgauto::core
