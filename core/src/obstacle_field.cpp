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
  inflate(i);
}

void ObstacleField::inflate(int i) noexcept {
  // For each point: its own radius (or the action's) and reaching its lift higher (the bottom
  // stays: pegs stand on the table).
  for (int c = 0; c < point_count_; ++c) {
    Superquadric q = active_[i];
    const ControlPoint& p = points_[static_cast<std::size_t>(c)];
    if (p.radius > 0) q.semi_axes.x() = q.semi_axes.y() = p.radius;
    q.semi_axes.z() += 0.5 * p.lift;
    q.centre += q.rotation.col(2) * (0.5 * p.lift);
    inflated_[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] = q;
  }
}

Status ObstacleField::set_control_points(const ControlPoint* points, int count) noexcept {
  if (count < 0 || count > kMaxControlPoints || (count > 0 && points == nullptr)) return Status::kInvalidInput;
  for (int c = 0; c < count; ++c)
    if (!all_finite(points[c].offset) || !is_finite(points[c].radius) || points[c].radius < 0 || !is_finite(points[c].lift) ||
        points[c].lift < 0 || !(points[c].gain >= 0 && points[c].gain <= 1))
      return Status::kInvalidInput;
  point_count_ = count;
  for (int c = 0; c < count; ++c) points_[static_cast<std::size_t>(c)] = points[c];
  for (int i = 0; i < count_; ++i) inflate(i);
  return Status::kOk;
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
  inflate(index);
  return Status::kOk;
}

Vec3 ObstacleField::force(const Vec3& x, const Vec3& velocity, uint32_t* clamped_mask) const noexcept {
  Vec3 total = Vec3::Zero();
  uint32_t mask = 0;
  for (int i = 0; i < count_; ++i) {
    if (!enabled_[i]) continue;
    if (point_count_ == 0) {
      bool clamped = false;
      total += potential_force(active_[i], params_, x, velocity, &clamped);
      if (clamped) mask |= 1u << i;
      continue;
    }
    for (int c = 0; c < point_count_; ++c) {
      bool clamped = false;
      const ControlPoint& p = points_[static_cast<std::size_t>(c)];
      total += p.gain * potential_force(inflated_[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)], params_, x + p.offset,
                                        velocity, &clamped);
      if (clamped) mask |= 1u << i;
    }
  }
  if (clamped_mask) *clamped_mask = mask;
  return total;
}

double ObstacleField::min_isopotential(const Vec3& x) const noexcept {
  double c = INFINITY;
  for (int i = 0; i < count_; ++i) {
    if (!enabled_[i]) continue;
    if (point_count_ == 0) c = std::fmin(c, superquadric_isopotential(active_[i], x));
    for (int p = 0; p < point_count_; ++p)
      c = std::fmin(c, superquadric_isopotential(inflated_[static_cast<std::size_t>(i)][static_cast<std::size_t>(p)],
                                                  x + points_[static_cast<std::size_t>(p)].offset));
  }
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
