#pragma once
// A fixed-capacity set of superquadric obstacles whose repulsive forces add up to the DMP's
// phi(x, v). Each obstacle has a radius per action (the paper: 3 cm around the pegs while moving
// to grasp, 8 cm while carrying a ring) and may be switched off per action (the peg a ring is
// being placed on). Choosing the active action rewrites only the semi-axes: no reallocation.
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/core/superquadric.hpp"

namespace surgauto::core {

struct Obstacle {
  Superquadric shape;  ///< semi-axes x, y are replaced by the active action's radius
  /// Radial semi-axis per action; <= 0 means "keep shape.semi_axes" for that action.
  std::array<double, kMaxActions> radius_by_action{};
  /// Whether the obstacle repels during each action.
  std::array<bool, kMaxActions> enabled_by_action{true, true, true, true, true, true, true, true};
};

/// A point of the tool the potentials act on: its offset from the tool centre point (base frame,
/// set as the tool turns), the radius the obstacles have for it (0: the action's radius, the one
/// the tool centre point has) and how much higher they reach for it (its own thickness: the part
/// of the tool around the point reaches that far below it).
struct ControlPoint {
  Vec3 offset = Vec3::Zero();
  double radius = 0.0;  ///< m, >= 0
  double lift = 0.0;    ///< m, >= 0
  double gain = 1.0;    ///< its forces count this much, 0 .. 1
};

class ObstacleField {
 public:
  /// Set-up: add an obstacle. kCapacityExceeded beyond kMaxObstacles, kInvalidInput if invalid.
  Status add(const Obstacle& obstacle) noexcept;
  void clear() noexcept { count_ = 0; }
  Status set_params(const PotentialParams& params) noexcept;

  /// Selects the action whose radii and switches apply. Real-time safe.
  Status set_action(int action) noexcept;
  /// Switches one obstacle on or off for the current action only (until the next set_action).
  Status set_enabled(int index, bool enabled) noexcept;
  /// Moves one obstacle (a peg re-calibrated, a dynamic obstacle). Real-time safe.
  Status set_centre(int index, const Vec3& centre) noexcept;

  int count() const noexcept { return count_; }
  int action() const noexcept { return action_; }
  const PotentialParams& params() const noexcept { return params_; }
  /// The active shape of obstacle i (radius of the current action applied).
  const Superquadric& active_shape(int i) const noexcept { return active_[i]; }
  bool enabled(int i) const noexcept { return enabled_[i]; }
  const Obstacle& obstacle(int i) const noexcept { return obstacles_[i]; }

  /// The points of the tool the potentials act on (none: the tool centre point alone). Their forces
  /// add up at the tool centre point, the DMP's state: a rigid tool is pushed by every part of it.
  /// Real-time safe.
  Status set_control_points(const ControlPoint* points, int count) noexcept;
  int control_point_count() const noexcept { return point_count_; }
  /// phi(x, v): the summed repulsive force (over the control points when set). *clamped_mask
  /// gets bit i set when a control point is at or inside obstacle i's surface. Real-time safe.
  Vec3 force(const Vec3& x, const Vec3& velocity, uint32_t* clamped_mask = nullptr) const noexcept;

  /// Smallest isopotential C over the enabled obstacles at x (+inf when none): < 0 means inside.
  double min_isopotential(const Vec3& x) const noexcept;

 private:
  void apply(int i) noexcept;
  void inflate(int i) noexcept;

  int count_ = 0;
  int action_ = 0;
  int point_count_ = 0;
  std::array<ControlPoint, kMaxControlPoints> points_{};
  std::array<std::array<Superquadric, kMaxControlPoints>, kMaxObstacles> inflated_{};  ///< active shapes grown by each point
  PotentialParams params_{};
  std::array<Obstacle, kMaxObstacles> obstacles_{};
  std::array<Superquadric, kMaxObstacles> active_{};
  std::array<bool, kMaxObstacles> enabled_{};
};

/// A peg as a cylinder-like superquadric standing on the table: foot centre `base`, height h.
/// The vertical semi-axis covers the peg plus `top_margin` above it; n = 1, m = 4.
Superquadric peg_superquadric(const Vec3& base, double height, double radius,
                              double top_margin = 0.02) noexcept;

}  // namespace surgauto::core
