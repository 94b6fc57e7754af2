// The geometry of safe motion (motion_plan.hpp).
#include "surgauto/core/motion_plan.hpp"

#include <cmath>
#include <limits>

namespace surgauto::core {
namespace {

constexpr double kPi = 3.141592653589793;

}  // namespace

double MotionPlan::hand_reach() const noexcept {
  const ObstacleSettings& o = s_->obstacles;
  return o.hand_radius > 0 ? o.hand_half_span + o.hand_clearance : o.finger_radius;
}

double MotionPlan::clear_height(const WorldModel& w, const Vec3& from, const Vec3& to) const noexcept {
  double h = -std::numeric_limits<double>::infinity();
  if (!w.pegs_calibrated()) return h;
  const double reach = hand_reach();
  const double dx = to.x() - from.x(), dy = to.y() - from.y();
  const double len2 = dx * dx + dy * dy;
  for (int i = 0; i < w.place_count(); ++i) {
    const Vec3& top = w.place_top(i);
    // Distance in the plane from the peg's axis to the segment from -> to.
    double t = len2 > 0 ? ((top.x() - from.x()) * dx + (top.y() - from.y()) * dy) / len2 : 0.0;
    t = std::fmin(1.0, std::fmax(0.0, t));
    const double d = std::hypot(from.x() + t * dx - top.x(), from.y() + t * dy - top.y());
    if (d < reach) h = std::fmax(h, top.z() + s_->obstacles.top_margin);
  }
  return h;
}

bool MotionPlan::needs_climb(const WorldModel& w, const Vec3& from, const Vec3& to, double& height) const noexcept {
  height = std::fmin(clear_height(w, from, to), s_->limits.workspace_max.z());
  return from.z() < height - s_->motion.arrive_tolerance;
}

Vec3 MotionPlan::pregrasp_goal(const WorldModel& w, const Vec3& grasp) const noexcept {
  Vec3 g = grasp + Vec3(0, 0, s_->motion.pregrasp_height);
  if (!w.pegs_calibrated()) return g;
  const double reach = hand_reach();
  for (int i = 0; i < w.place_count(); ++i) {
    const Vec3& top = w.place_top(i);
    if (std::hypot(top.x() - grasp.x(), top.y() - grasp.y()) < reach) g.z() = std::fmax(g.z(), top.z() + s_->obstacles.top_margin);
  }
  return g;
}

Vec3 MotionPlan::grasp_goal(const Vec3& point) const noexcept {
  Vec3 g = point;
  g.z() = std::fmax(g.z(), s_->limits.table_height + s_->motion.min_grasp_height);
  return g;
}

bool MotionPlan::inside_workspace(const Vec3& x) const noexcept {
  return (x.array() >= s_->limits.workspace_min.array()).all() && (x.array() <= s_->limits.workspace_max.array()).all();
}

bool MotionPlan::grasp_inside(const GraspCandidate& c) const noexcept { return inside_workspace(grasp_goal(c.point)); }

Vec3 MotionPlan::release_goal(const WorldModel& w, int ring, const Vec3& grasp_offset) const noexcept {
  Vec3 g = w.peg_top(ring) + Vec3(grasp_offset.x(), grasp_offset.y(), 0.0);
  g.z() = w.peg_top(ring).z() + s_->motion.release_clearance + s_->task.ring_minor_radius;
  return g;
}

Vec3 MotionPlan::lift_goal(const WorldModel& w, int ring, const Vec3& from) const noexcept {
  Vec3 goal = from + Vec3(0, 0, s_->motion.lift_height);
  const Vec3 c = w.ring_centre(ring);
  double nearest = s_->task.ring_major_radius[static_cast<std::size_t>(ring)];
  for (int j = 0; j < w.place_count(); ++j) {
    const Vec3& top = w.place_top(j);
    const double d = std::hypot(top.x() - c.x(), top.y() - c.y());
    if (d < nearest && c.z() < top.z()) {
      nearest = d;
      goal.x() = from.x() + (top.x() - c.x());
      goal.y() = from.y() + (top.y() - c.y());
    }
  }
  return goal;
}

Vec3 MotionPlan::keep_in_bounds(const Vec3& desired, const Vec3& before, const Vec3& motion_start, const Vec3& goal) const noexcept {
  // The floor includes `before`: a floor that rose under the tool (a goal raised mid-gesture) holds
  // it where it is rather than lifting it in one tick; the DMP climbs by itself.
  const double ends = std::fmin(std::fmin(motion_start.z(), goal.z()), before.z());
  const double floor = std::fmax(ends, s_->limits.table_height + s_->motion.min_grasp_height);
  Vec3 x = desired;
  x.z() = std::fmax(x.z(), floor);
  // A sample between two inside points runs along the boundary; one that began outside is not
  // pulled in by more than it moves.
  const Vec3 lo = s_->limits.workspace_min.cwiseMin(before), hi = s_->limits.workspace_max.cwiseMax(before);
  return x.cwiseMax(lo).cwiseMin(hi);
}

Quat MotionPlan::wrist_way(const Vec3& from, const Quat& from_q, const Vec3& to, const Quat& to_q) const noexcept {
  const double ref_offset = s_->motion.heading_reference;
  const double h0 = finger_heading(from_q), h1 = finger_heading(to_q);
  const double ref0 = planar_angle(from) + ref_offset, ref1 = planar_angle(to) + ref_offset;
  const double turn = (wrap_angle(h1 - ref1) - wrap_angle(h0 - ref0)) + wrap_angle(ref1 - ref0);
  if (!(std::abs(turn) > kMaxDmpTurn)) return to_q;
  return tool_down(h0 + std::copysign(kMaxDmpTurn, turn));
}

double MotionPlan::choose_heading(double axis_heading, const Vec3& target, double current) const noexcept {
  const double ref = std::atan2(target.y(), target.x()) + s_->motion.heading_reference;
  const double a = wrap_angle(axis_heading), b = wrap_angle(axis_heading + kPi);
  const bool a_nearer = std::abs(wrap_angle(a - current)) <= std::abs(wrap_angle(b - current));
  const double near = a_nearer ? a : b, far = a_nearer ? b : a;
  return std::abs(wrap_angle(near - ref)) <= 0.5 * kPi + kHeadingHysteresis ? near : far;
}

}  // namespace surgauto::core
