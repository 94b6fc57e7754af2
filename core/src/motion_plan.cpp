// The geometry of safe motion (motion_plan.hpp).
#include "surgauto/core/motion_plan.hpp"

#include <cmath>
#include <limits>

namespace surgauto::core {
namespace {

constexpr double kPi = 3.141592653589793;
/// m: the closed fingers keep this far inside the ring's hole (a ring's fitted centre is about a
/// millimetre off).
constexpr double kHoleMargin = 0.003;
/// The ways a push tries: away from what is in the way, then turned by these (rad) to either side,
/// round to straight at it (a ring squeezed between two things goes out sideways).
constexpr double kPushTurns[] = {0.0,          kPi / 6,          -kPi / 6,     kPi / 3,  -kPi / 3, kPi / 2,
                                 -kPi / 2,     2 * kPi / 3,      -2 * kPi / 3, 5 * kPi / 6, -5 * kPi / 6, kPi};
/// Samples along the drag at which the hand and the ring are checked.
constexpr int kPushSamples = 8;

double planar_distance(const Vec3& a, const Vec3& b) noexcept { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

/// In the plane: from p to the segment a +- u * half.
double distance_to_span(const Vec3& p, const Vec3& a, const Vec3& u, double half) noexcept {
  const double dx = p.x() - a.x(), dy = p.y() - a.y();
  const double t = std::fmax(-half, std::fmin(half, dx * u.x() + dy * u.y()));
  return std::hypot(dx - t * u.x(), dy - t * u.y());
}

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

Vec3 MotionPlan::keep_in_bounds(const Vec3& desired, const Vec3& before, const Vec3& motion_start, const Vec3& goal,
                                double dt) const noexcept {
  // The floor includes `before`: a floor that rose under the tool (a goal raised mid-gesture) holds
  // it where it is rather than lifting it in one tick; the DMP climbs by itself.
  const double ends = std::fmin(std::fmin(motion_start.z(), goal.z()), before.z());
  const double floor = std::fmax(ends, s_->limits.table_height + s_->motion.min_grasp_height);
  Vec3 x = desired;
  x.z() = std::fmax(x.z(), floor);
  // Coming down onto the floor, it brakes: no faster than it can stop at kFloorBraking of the
  // set-point's acceleration limit. A sample cut off at the floor in one tick would leave the
  // safety filter, still moving down at the DMP's speed, to stop by itself below the floor (by
  // v^2 / 2a: 2 cm from 0.4 m/s at 4 m/s^2), where the hand meets what the floor keeps it above.
  const double above = before.z() - floor;
  if (above > 0.0 && dt > 0.0)
    x.z() = std::fmax(x.z(), before.z() - dt * std::sqrt(2.0 * kFloorBraking * s_->limits.max_acceleration * above));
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

bool MotionPlan::plan_push(const WorldModel& w, int ring, Push& out) const noexcept {
  if (ring < 0 || ring >= s_->task.ring_count || !w.ring_seen(ring)) return false;
  const TaskSettings& task = s_->task;
  const MotionSettings& m = s_->motion;
  const ObstacleSettings& o = s_->obstacles;
  const Vec3 c = w.ring_centre(ring);
  const double big = task.ring_major_radius[static_cast<std::size_t>(ring)], small = task.ring_minor_radius;
  const double hole = big - small;
  const double finger_reach = std::hypot(m.finger_half_width, m.finger_half_depth);  // the closed fingers' corners
  if (finger_reach + kHoleMargin > hole) return false;
  // What is in the way: the nearest peg or other ring, by the gap between them in plan view.
  double nearest = std::numeric_limits<double>::infinity();
  Vec3 from = Vec3::Zero();
  for (int j = 0; j < w.place_count(); ++j) {
    const double d = planar_distance(c, w.place_top(j));
    if (d < hole) return false;  // the peg stands in the ring's hole
    if (d - (big + small) < nearest) {
      nearest = d - (big + small);
      from = w.place_top(j);
    }
  }
  for (int k = 0; k < task.ring_count; ++k) {
    if (k == ring || !w.ring_seen(k)) continue;
    const double d = planar_distance(c, w.ring_centre(k));
    const double gap = d - (big + small) - (task.ring_major_radius[static_cast<std::size_t>(k)] + small);
    if (gap < nearest && d > 1e-6) {
      nearest = gap;
      from = w.ring_centre(k);
    }
  }
  if (!std::isfinite(nearest) || planar_distance(c, from) < 1e-6) return false;
  const double away = std::atan2(c.y() - from.y(), c.x() - from.x());
  const double hand_bottom = o.hand_height - o.hand_radius;  // above the TCP
  // The hand's narrow side leads (the closing axis across the drag) on every way first; only when
  // none clears does the hand turn its long side to the drag (the closing axis along it): beside a
  // peg at the workspace's edge, the ways that leave the edge run past the peg, and across them
  // the hand's 10 cm span reaches the peg (Monte Carlo seed 24122051, episode 121).
  for (const bool along : {false, true}) {
    // The fingers go down at the hole's far side from it (against the tube there), at a grasp's
    // height; what leads is the fingers' half width across the closing axis, or their half depth along it.
    const double lead = along ? m.finger_half_depth : m.finger_half_width;
    const double offset = std::fmax(0.0, hole - lead - kHoleMargin);
    const double moved = m.push_distance - (hole - offset - lead);  // the ring's travel
    for (const double turn : kPushTurns) {
      const double a = away + turn;
      const Vec3 dir(std::cos(a), std::sin(a), 0.0), u(-std::sin(a), std::cos(a), 0.0);
      const Vec3 span = along ? dir : u;  // the hand's long axis (its closing axis)
      const Vec3 start = grasp_goal(Vec3(c.x(), c.y(), c.z()) + dir * offset);
      const Vec3 end = start + dir * m.push_distance;
      if (!inside_workspace(start) || !inside_workspace(end)) continue;
      bool clear = true;
      for (int j = 0; j < w.place_count() && clear; ++j) {
        const Vec3& top = w.place_top(j);
        const double need_hand = o.hand_radius + m.push_clearance;
        const bool hand_meets = top.z() > start.z() + hand_bottom;
        const double ring0 = planar_distance(c, top) - (big + small);
        for (int i = 0; i <= kPushSamples && clear; ++i) {
          const double f = static_cast<double>(i) / kPushSamples;
          if (hand_meets && distance_to_span(top, start + dir * (f * m.push_distance), span, o.hand_half_span) < need_hand) clear = false;
          if (planar_distance(c + dir * (f * moved), top) - (big + small) < std::fmin(m.push_clearance, ring0)) clear = false;
        }
      }
      for (int k = 0; k < task.ring_count && clear; ++k) {
        if (k == ring || !w.ring_seen(k)) continue;
        const double big_k = task.ring_major_radius[static_cast<std::size_t>(k)];
        const double radii = big + small + big_k + small;
        const double ring0 = planar_distance(c, w.ring_centre(k)) - radii;
        for (int i = 0; i <= kPushSamples && clear; ++i) {
          const double f = static_cast<double>(i) / kPushSamples;
          if (i > 0 && planar_distance(c + dir * (f * moved), w.ring_centre(k)) - radii < std::fmin(m.push_clearance, ring0)) clear = false;
          // The fingers never come down on, or drag over, another ring's tube (a ring lying on
          // another: the lower one's tube under the hole; the pads would press it).
          const double over = std::abs(planar_distance(start + dir * (f * m.push_distance), w.ring_centre(k)) - big_k);
          if (over < small + finger_reach + kHoleMargin) clear = false;
        }
      }
      if (!clear) continue;
      out.start = start;
      out.end = end;
      // tool_down's heading h puts the closing axis at (-sin h, cos h): u for a = h (across the
      // drag), dir for h = a - pi / 2 (along it).
      out.axis_heading = along ? a - 0.5 * kPi : a;
      return true;
    }
  }
  return false;
}

double MotionPlan::choose_heading(double axis_heading, const Vec3& target, double current) const noexcept {
  const double ref = std::atan2(target.y(), target.x()) + s_->motion.heading_reference;
  const double a = wrap_angle(axis_heading), b = wrap_angle(axis_heading + kPi);
  const bool a_nearer = std::abs(wrap_angle(a - current)) <= std::abs(wrap_angle(b - current));
  const double near = a_nearer ? a : b, far = a_nearer ? b : a;
  return std::abs(wrap_angle(near - ref)) <= 0.5 * kPi + kHeadingHysteresis ? near : far;
}

}  // namespace surgauto::core
