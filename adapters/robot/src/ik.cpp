#include "surgauto/robot/ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace surgauto::robot {

uint64_t next_u64(RngState& r) noexcept {
  uint64_t z = (r.s += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double next_unit(RngState& r) noexcept { return static_cast<double>(next_u64(r) >> 11) * 0x1.0p-53; }

const char* ik_status_name(IkStatus s) noexcept {
  switch (s) {
    case IkStatus::kSolved: return "solved";
    case IkStatus::kSegmentBlocked: return "segment_blocked";
    case IkStatus::kUnreachable: return "unreachable";
    case IkStatus::kObstructed: return "obstructed";
    case IkStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

namespace {

// Orientation error vector (base frame) and its size for the mode.
Eigen::Vector3d rotation_error(const Eigen::Matrix3d& r, const Eigen::Matrix3d& target, IkTarget mode,
                               double& angle) noexcept {
  if (mode == IkTarget::kVerticalGrasp) {
    const Eigen::Vector3d z = r.col(2);
    const Eigen::Vector3d down(0, 0, -1);
    const Eigen::Vector3d c = z.cross(down);
    const double s = c.norm();
    angle = std::atan2(s, z.dot(down));
    // Axis-angle of the tilt (not the bare cross product, which vanishes at 180 degrees).
    if (s > 1e-12) return c * (angle / s);
    return angle > 1.0 ? Eigen::Vector3d(angle, 0, 0) : Eigen::Vector3d::Zero();
  }
  const Eigen::AngleAxisd aa(target * r.transpose());
  angle = std::abs(aa.angle());
  return aa.axis() * aa.angle();
}

}  // namespace

void pose_error(const Eigen::Isometry3d& tcp, const Eigen::Isometry3d& target, IkTarget mode,
                double& position_error, double& orientation_error) noexcept {
  position_error = (target.translation() - tcp.translation()).norm();
  rotation_error(tcp.linear(), target.linear(), mode, orientation_error);
}

IkSolver::IkSolver(const CollisionWorld& world, IkOptions options)
    : world_(world), kin_(world.kinematics()), options_(options) {}

IkSolver::Attempt IkSolver::refine(const Joints& start, const IkRequest& req) const noexcept {
  Attempt a{start, 0, 0, false, 0};
  Joints& q = a.q;
  q = q.cwiseMax(kin_.soft_lower()).cwiseMin(kin_.soft_upper());
  const double lambda2 = options_.damping * options_.damping;
  Eigen::Isometry3d tcp;
  Jacobian jac;
  for (int it = 0;; ++it) {
    kin_.tcp_and_jacobian(q, tcp, jac);
    const Eigen::Vector3d ep = req.target.translation() - tcp.translation();
    double angle = 0;
    const Eigen::Vector3d ew = rotation_error(tcp.linear(), req.target.linear(), req.mode, angle);
    a.position_error = ep.norm();
    a.orientation_error = angle;
    a.iterations = it;
    if (a.position_error <= options_.position_tolerance && angle <= options_.orientation_tolerance) {
      a.converged = true;
      return a;
    }
    if (it == options_.max_iterations) return a;
    Joints dq;
    if (req.mode == IkTarget::kVerticalGrasp) {
      // Position (3) and the tilt of tool z about base x and y (2); yaw about z is free.
      Eigen::Matrix<double, 5, kJoints> j;
      j.topRows<3>() = jac.topRows<3>();
      j.bottomRows<2>() = jac.block<2, kJoints>(3, 0);
      Eigen::Matrix<double, 5, 1> e;
      e << ep, ew.x(), ew.y();
      Eigen::Matrix<double, 5, 5> a5 = j * j.transpose();
      a5.diagonal().array() += lambda2;
      dq = j.transpose() * a5.ldlt().solve(e);
    } else {
      Eigen::Matrix<double, 6, 1> e;
      e << ep, ew;
      Eigen::Matrix<double, 6, 6> a6 = jac * jac.transpose();
      a6.diagonal().array() += lambda2;
      dq = jac.transpose() * a6.ldlt().solve(e);
    }
    const double biggest = dq.cwiseAbs().maxCoeff();
    if (!std::isfinite(biggest)) return a;
    if (biggest > options_.max_step) dq *= options_.max_step / biggest;
    q = (q + dq).cwiseMax(kin_.soft_lower()).cwiseMin(kin_.soft_upper());
  }
}

bool IkSolver::segment_free(const Joints& q0, const Joints& q1, double finger) const noexcept {
  const double span = (q1 - q0).cwiseAbs().maxCoeff();
  if (!std::isfinite(span)) return false;
  const int n = std::max(1, static_cast<int>(std::ceil(span / options_.segment_resolution)));
  for (int k = 1; k <= n; ++k) {
    const double s = static_cast<double>(k) / n;
    const Joints q = q0 + s * (q1 - q0);
    if (!world_.is_free(q, finger, options_.clearance)) return false;
  }
  return true;
}

IkResult IkSolver::solve(const IkRequest& req) const noexcept {
  IkResult out;
  out.rng = req.rng;
  out.q = req.q_current;
  if (!req.q_current.allFinite() || !req.target.matrix().allFinite() || !std::isfinite(req.finger)) {
    out.status = IkStatus::kInvalidInput;
    return out;
  }
  const Joints& q0 = req.q_current;
  bool have_free = false, have_free_segment = false, have_converged = false;
  Attempt best{q0, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), false, 0};
  double best_dist = std::numeric_limits<double>::infinity();
  Attempt nearest_unreached = best;
  double nearest_error = std::numeric_limits<double>::infinity();

  // Start 0: the current configuration; start 1: the hint (skipped without one); then samples.
  const bool hint = req.has_hint && req.q_hint.allFinite();
  const int total = 2 + std::max(0, options_.max_samples);
  for (int k = 0; k < total; ++k) {
    Joints start;
    if (k == 1 && !hint) continue;
    const int sample = k - 1;  // 1-based index of a sampled start
    if (k == 0) {
      start = q0;
    } else if (k == 1) {
      start = req.q_hint;
    } else if (sample <= options_.local_samples) {
      for (int i = 0; i < kJoints; ++i)
        start[i] = q0[i] + options_.local_radius * (2.0 * next_unit(out.rng) - 1.0);
    } else {
      for (int i = 0; i < kJoints; ++i)
        start[i] = kin_.soft_lower()[i] + next_unit(out.rng) * (kin_.soft_upper()[i] - kin_.soft_lower()[i]);
    }
    const Attempt a = refine(start, req);
    ++out.starts;
    out.iterations += a.iterations;
    if (!a.converged) {
      const double err = a.position_error + 0.1 * a.orientation_error;
      if (err < nearest_error) {
        nearest_error = err;
        nearest_unreached = a;
      }
      continue;
    }
    if (!have_converged && !have_free) best = a;  // best attempt so far: a converged one
    have_converged = true;
    if (!world_.is_free(a.q, req.finger, options_.clearance)) continue;
    const double dist = (a.q - q0).norm();
    const bool seg = segment_free(q0, a.q, req.finger);
    // Order: segment-free beats segment-blocked; then nearest to q_current.
    const bool better = !have_free || (seg && !have_free_segment) ||
                        (seg == have_free_segment && dist < best_dist);
    if (better) {
      best = a;
      best_dist = dist;
      have_free = true;
      have_free_segment = seg;
    }
    if (k <= 1 && seg) break;  // the warm start or the hint landed cleanly: done
  }

  if (!have_converged) best = nearest_unreached;
  out.q = best.q;
  out.position_error = best.position_error;
  out.orientation_error = best.orientation_error;
  out.status = have_free ? (have_free_segment ? IkStatus::kSolved : IkStatus::kSegmentBlocked)
                         : (have_converged ? IkStatus::kObstructed : IkStatus::kUnreachable);
  out.segment_free = have_free && have_free_segment;
  out.clearance = world_.check(out.q, req.finger).min_distance;
  return out;
}

}  // namespace surgauto::robot
