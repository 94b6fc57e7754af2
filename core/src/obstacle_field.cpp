#include "surgauto/core/obstacle_field.hpp"

#include <cmath>

namespace surgauto::core {

Status ObstacleField::add(const Obstacle& obstacle) noexcept {
  if (count_ >= kMaxObstacles) return Status::kCapacityExceeded;
  if (!obstacle.shape.valid()) return Status::kInvalidInput;
  for (double r : obstacle.radius_by_action)
    if (!is_finite(r)) return Status::kInvalidInput;
  obstacles_[count_] = obstacle;
  apply(count_);
  ++count_;
  return Status::kOk;
}

Status ObstacleField::set_params(const PotentialParams& params) noexcept {
  if (!params.valid()) return Status::kInvalidInput;
  params_ = params;
  return Status::kOk;
}

void ObstacleField::apply(int i) noexcept {
  const Obstacle& o = obstacles_[i];
  active_[i] = o.shape;
  const double r = o.radius_by_action[action_];
  if (r > 0) active_[i].semi_axes.x() = active_[i].semi_axes.y() = r;
  enabled_[i] = o.enabled_by_action[action_];
}

Status ObstacleField::set_action(int action) noexcept {
  if (action < 0 || action >= kMaxActions) return Status::kInvalidInput;
  action_ = action;
  for (int i = 0; i < count_; ++i) apply(i);
  return Status::kOk;
}

Status ObstacleField::set_enabled(int index, bool enabled) noexcept {
  if (index < 0 || index >= count_) return Status::kInvalidInput;
  enabled_[index] = enabled;
  return Status::kOk;
}

Status ObstacleField::set_centre(int index, const Vec3& centre) noexcept {
  if (index < 0 || index >= count_ || !all_finite(centre)) return Status::kInvalidInput;
  obstacles_[index].shape.centre = centre;
  active_[index].centre = centre;
  return Status::kOk;
}

Vec3 ObstacleField::force(const Vec3& x, const Vec3& velocity, uint32_t* clamped_mask) const noexcept {
  Vec3 total = Vec3::Zero();
  uint32_t mask = 0;
  for (int i = 0; i < count_; ++i) {
    if (!enabled_[i]) continue;
    bool clamped = false;
    total += potential_force(active_[i], params_, x, velocity, &clamped);
    if (clamped) mask |= 1u << i;
  }
  if (clamped_mask) *clamped_mask = mask;
  return total;
}

double ObstacleField::min_isopotential(const Vec3& x) const noexcept {
  double c = INFINITY;
  for (int i = 0; i < count_; ++i)
    if (enabled_[i]) c = std::fmin(c, superquadric_isopotential(active_[i], x));
  return c;
}

Superquadric peg_superquadric(const Vec3& base, double height, double radius, double top_margin) noexcept {
  Superquadric q;
  const double half = 0.5 * (height + top_margin);
  q.centre = base + Vec3(0, 0, half);
  q.semi_axes = Vec3(radius, radius, half);
  q.n = 1;
  q.m = 4;
  return q;
}

}  // namespace surgauto::core
