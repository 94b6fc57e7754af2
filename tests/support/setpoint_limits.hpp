#pragma once
// Measures how a stream of set-points moves: speed, acceleration and jerk of position and
// orientation as the finite differences of consecutive outputs over the real elapsed time of each
// tick (v_k = (p_k - p_k-1) / dt_k, a_k = (v_k - v_k-1) / dt_k, j_k = (a_k - a_k-1) / dt_k; the
// angular ones on the rotation vector of q_k q_k-1^-1), and the largest of each. A tick of zero
// elapsed time moves nothing and is skipped. Independent of the filter that produced them.
#include <algorithm>
#include <cstdint>
#include <string>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/pose.hpp"

namespace surgauto::testing {

struct SetpointLimits {
  double speed = 0, acceleration = 0, jerk = 0;
  double angular_speed = 0, angular_acceleration = 0, angular_jerk = 0;
  int64_t at_speed = -1, at_acceleration = -1, at_jerk = -1;  ///< time of the largest, ns

  /// One output at time_ns (the controller's clock).
  void add(int64_t time_ns, const core::Pose& p) {
    if (n_ > 0) {
      const int64_t dt_ns = time_ns - t_;
      if (dt_ns <= 0) return;
      const double dt = static_cast<double>(dt_ns) / 1e9;
      const core::Vec3 v = (p.position - p_.position) / dt;
      const core::Vec3 w = core::rotation_vector(p.orientation * p_.orientation.conjugate()) / dt;
      keep(speed, v.norm(), at_speed, time_ns);
      angular_speed = std::max(angular_speed, w.norm());
      if (n_ > 1) {
        const core::Vec3 a = (v - v_) / dt, al = (w - w_) / dt;
        keep(acceleration, a.norm(), at_acceleration, time_ns);
        angular_acceleration = std::max(angular_acceleration, al.norm());
        if (n_ > 2) {
          keep(jerk, ((a - a_) / dt).norm(), at_jerk, time_ns);
          angular_jerk = std::max(angular_jerk, ((al - al_) / dt).norm());
        }
        a_ = a;
        al_ = al;
      }
      v_ = v;
      w_ = w;
    }
    p_ = p;
    t_ = time_ns;
    ++n_;
  }
  /// "" when every figure is within the limits (a relative slack for rounding), else what is not.
  std::string check(const core::LimitSettings& l, double slack = 1e-6) const {
    std::string bad;
    auto over = [&](const char* what, double got, double limit, int64_t at) {
      if (got > limit * (1 + slack) + 1e-9)
        bad += std::string(what) + " " + std::to_string(got) + " > " + std::to_string(limit) +
               (at >= 0 ? " at t = " + std::to_string(static_cast<double>(at) / 1e9) + " s" : "") + "; ";
    };
    over("speed", speed, l.max_speed, at_speed);
    over("acceleration", acceleration, l.max_acceleration, at_acceleration);
    over("jerk", jerk, l.max_jerk, at_jerk);
    over("angular speed", angular_speed, l.max_angular_speed, -1);
    over("angular acceleration", angular_acceleration, l.max_angular_acceleration, -1);
    over("angular jerk", angular_jerk, l.max_angular_jerk, -1);
    return bad;
  }

 private:
  static void keep(double& best, double v, int64_t& at, int64_t t) {
    if (v > best) {
      best = v;
      at = t;
    }
  }
  core::Pose p_{};
  core::Vec3 v_ = core::Vec3::Zero(), a_ = core::Vec3::Zero(), w_ = core::Vec3::Zero(), al_ = core::Vec3::Zero();
  int64_t t_ = 0, n_ = 0;
};

}  // namespace surgauto::testing
