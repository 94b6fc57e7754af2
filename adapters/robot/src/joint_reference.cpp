#include "surgauto/robot/joint_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surgauto::robot {
namespace {
constexpr int64_t kMaxSubstepNs = 1000000;  // integration sub-step: at most 1 ms
}  // namespace

JointReference::JointReference(const Kinematics& kinematics, const Joints& q_start, ArmOptions options)
    : kin_(kinematics),
      options_(options),
      q_(q_start.cwiseMax(kinematics.soft_lower()).cwiseMin(kinematics.soft_upper())),
      dq_(Joints::Zero()),
      target_(q_) {}

RobotStatus JointReference::command(const core::RobotCommand& c) noexcept {
  if (!core::is_finite(c)) return RobotStatus::kRejectedNonFinite;
  Joints t;
  for (int i = 0; i < kJoints; ++i) t[i] = c.q_target[i];
  if (!kin_.within_soft_limits(t)) return RobotStatus::kRejectedLimits;
  // A new far target is approached on the straight segment to it, all the way (tick()); the same
  // target again keeps the mode it had.
  if (t != target_) synchronized_ = (t - q_).cwiseAbs().maxCoeff() > options_.synchronize_above;
  target_ = t;
  return RobotStatus::kOk;
}

void JointReference::step(int64_t period_ns) noexcept {
  if (period_ns <= 0) return;
  const int64_t n = (period_ns + kMaxSubstepNs - 1) / kMaxSubstepNs;
  const double dt = static_cast<double>(period_ns) / static_cast<double>(n) / 1e9;
  for (int64_t k = 0; k < n; ++k) tick(dt);
}

void JointReference::tick(double dt) noexcept {
  // Joints: move toward the target, never faster than v_max, never accelerating faster than
  // a_max, braking in time (v <= sqrt(2 a |e|)) and landing exactly (v <= |e| / dt).
  // A far target (a wrist turning through its range): every joint at the same fraction of its
  // error per second, the slowest joint's pace, so the arm stays on the straight joint segment the
  // IK certified free (each joint on its own, one such move took the hand 13 cm off it, into a peg).
  const Joints err = target_ - q_;
  double pace = std::numeric_limits<double>::infinity();  // 1/s: speed / error, common to every joint
  if (synchronized_) {
    for (int i = 0; i < kJoints; ++i) {
      const double ei = std::abs(err[i]);
      if (ei < 1e-12) continue;
      const double vmax = options_.velocity_scale * kin_.max_velocity()[i];
      const double amax = options_.acceleration_scale * options_.max_acceleration[i];
      pace = std::min(pace, std::min({vmax, std::sqrt(2.0 * amax * ei), ei / dt}) / ei);
      pace = std::min(pace, (std::abs(dq_[i]) + amax * dt) / ei);  // what it can reach this tick: speeds stay in proportion
    }
  }
  for (int i = 0; i < kJoints; ++i) {
    const double vmax = options_.velocity_scale * kin_.max_velocity()[i];
    const double amax = options_.acceleration_scale * options_.max_acceleration[i];
    const double e = target_[i] - q_[i];
    double speed = std::min({vmax, std::sqrt(2.0 * amax * std::abs(e)), std::abs(e) / dt});
    if (std::isfinite(pace)) speed = std::min(speed, pace * std::abs(e));
    const double v_des = e >= 0 ? speed : -speed;
    const double v = std::clamp(v_des, dq_[i] - amax * dt, dq_[i] + amax * dt);
    q_[i] = std::clamp(q_[i] + v * dt, kin_.hard_lower()[i], kin_.hard_upper()[i]);
    dq_[i] = v;
  }
}

}  // namespace surgauto::robot
