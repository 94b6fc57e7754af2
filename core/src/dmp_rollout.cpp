// DmpRollout stepping (dmp_rollout.hpp): real-time safe, no allocation. Set-up is in
// dmp_rollout_setup.cpp.
#include "surgauto/core/dmp_rollout.hpp"

#include <cmath>

#include <arkode/arkode_arkstep.h>
#include <arkode/arkode_butcher.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

namespace surgauto::core {
int DmpRollout::rhs(double t, void* y, void* ydot, void* self_ptr) noexcept {
  auto* self = static_cast<DmpRollout*>(self_ptr);
  const double* Y = N_VGetArrayPointer(static_cast<N_Vector>(y));
  double* dY = N_VGetArrayPointer(static_cast<N_Vector>(ydot));
  const Vec3 x(Y[0], Y[1], Y[2]), v(Y[3], Y[4], Y[5]);
  Vec3 dx, dv;
  uint32_t clamped = 0;
  self->derivatives_at(t, x, v, self->obstacles_, dx, dv, &clamped);
  self->clamped_mask_ |= clamped;
  for (int i = 0; i < 3; ++i) {
    dY[i] = dx[i];
    dY[3 + i] = dv[i];
  }
  for (int i = 0; i < 6; ++i)
    if (!is_finite(dY[i])) return 1;  // recoverable error: ARKStep reports failure
  return 0;
}

const Vec3& DmpRollout::forcing_at(double t) noexcept {
  // RK4 evaluates the forcing term at t, t + h/2 (twice) and t + h; the phase depends on t alone
  // (s = exp(-alpha t / tau), the canonical system in closed form), so two cached values serve
  // the four stages.
  // The last stage of step k (SUNDIALS: t_k + h) and the first of step k+1 ((k+1) dt from the
  // integer counter) may differ in the last bit of t: such a pair counts as the same time.
  for (auto& c : cache_)
    if (c.valid && std::abs(c.t - t) <= 1e-12 * (1.0 + std::abs(t))) return c.f;
  ForcingCache& c = cache_[cache_next_];
  cache_next_ ^= 1;
  c.t = t;
  c.f = model_.forcing(std::exp(-model_.params.alpha * t / tau_), transform_);
  c.valid = true;
  return c.f;
}

void DmpRollout::derivatives_at(double t, const Vec3& x, const Vec3& v, const ObstacleField* obstacles, Vec3& dx,
                                Vec3& dv, uint32_t* clamped) noexcept {
  const DmpParams& p = model_.params;
  const Vec3& K = p.stiffness;
  const Vec3 s_term = K.cwiseProduct(goal_ - x0_) * std::exp(-p.alpha * t / tau_);
  const Vec3& f = forcing_at(t);
  Vec3 phi = Vec3::Zero();
  if (obstacles != nullptr && obstacles->count() > 0) phi = obstacles->force(x, v / tau_, clamped);
  dx = v / tau_;
  dv = (K.cwiseProduct(goal_ - x) - damping_.cwiseProduct(v) - s_term + K.cwiseProduct(f) + phi) / tau_;
}

bool DmpRollout::within_tolerance() const noexcept {
  return (x_ - goal_).norm() <= model_.params.tolerance * (goal_ - x0_).norm();
}

Status DmpRollout::start(const Vec3& x0, const Vec3& goal, double tau) noexcept {
  if (!configured()) return Status::kNotConfigured;
  if (!all_finite(x0) || !all_finite(goal) || !is_finite(tau) || !(tau > 0)) return Status::kInvalidInput;
  const double steps = std::ceil(config_.max_duration_factor * tau / config_.dt);
  if (!(steps < 1e15)) return Status::kInvalidInput;
  x0_ = x0;
  goal_ = goal;
  tau_ = tau;
  x_ = x0;
  v_.setZero();
  s_ = 1.0;
  step_ = 0;
  max_steps_ = static_cast<int64_t>(steps);
  transform_ = movement_transform(model_, x0, goal);
  damping_ = model_.params.damping();
  cache_[0].valid = cache_[1].valid = false;
  started_ = true;
  clamped_mask_ = 0;
  converged_ = within_tolerance();  // start == goal: nothing to do (no division by zero)
  return converged_ ? Status::kConverged : Status::kOk;
}

Status DmpRollout::set_goal(const Vec3& goal) noexcept {
  if (!configured()) return Status::kNotConfigured;
  if (!started_) return Status::kNotStarted;
  if (!all_finite(goal)) return Status::kInvalidInput;
  goal_ = goal;
  transform_ = movement_transform(model_, x0_, goal);
  cache_[0].valid = cache_[1].valid = false;  // f depends on the goal through the transform
  converged_ = within_tolerance();
  return converged_ ? Status::kConverged : Status::kOk;
}

Status DmpRollout::step(const ObstacleField* obstacles) noexcept {
  if (!configured()) return Status::kNotConfigured;
  if (!started_) return Status::kNotStarted;
  if (converged_) return Status::kConverged;
  if (step_ >= max_steps_) return Status::kStepLimit;

  for (int i = 0; i < 3; ++i) {
    y_[i] = x_[i];
    y_[3 + i] = v_[i];
  }
  const double t0 = static_cast<double>(step_) * config_.dt;
  const double t1 = static_cast<double>(step_ + 1) * config_.dt;
  N_Vector y = static_cast<N_Vector>(y_nv_);
  obstacles_ = obstacles;
  clamped_mask_ = 0;
  // Re-seat the integrator at (t_k, y_k): time from the integer counter, and no right-hand side
  // cached from before a goal or obstacle change.
  int flag = ARKStepReset(mem_, t0, y);
  realtype tret = t0;
  if (flag == ARK_SUCCESS) flag = ARKStepEvolve(mem_, t1, y, &tret, ARK_ONE_STEP);
  obstacles_ = nullptr;
  bool finite = flag >= 0;
  for (int i = 0; i < 6 && finite; ++i) finite = is_finite(y_[i]);
  if (!finite) return Status::kIntegratorFailure;  // state (x_, v_) is unchanged

  x_ = Vec3(y_[0], y_[1], y_[2]);
  v_ = Vec3(y_[3], y_[4], y_[5]);
  ++step_;
  s_ = std::exp(-model_.params.alpha * time() / tau_);
  converged_ = within_tolerance();
  if (obstacles != nullptr && obstacles->count() > 0 &&
      (clamped_mask_ != 0 || obstacles->min_isopotential(x_) <= 0.0))
    return Status::kInsideObstacle;
  if (converged_) return Status::kConverged;
  if (step_ >= max_steps_) return Status::kStepLimit;
  return Status::kOk;
}

}  // namespace surgauto::core
