#pragma once
// The geometry of safe motion, in one planning unit: where each motion of the executor may go and
// how high it must be on the way. Pure functions of the settings and the world model; the
// executor (action_executor.hpp) asks, and the phase table decides when.
//
//   clear_height    climb first: the height a move must start from to pass every peg top
//   pregrasp_goal   the raised pre-grasp: above the grasp point and every peg the hand can reach there
//   grasp_goal      a grasp point no lower than the fingers may go
//   release_goal    the release point: the ring centred over its peg, just clear of its top
//   lift_goal       the lift after a grasp, centring a ring taken from around a peg on that peg
//   keep_in_bounds  the floor and the workspace a DMP sample stays within
//   wrist_way       the wrist's half turn: a turn the DMP takes the way the wrist has room for
//   choose_heading  which of the two equivalent finger headings to close with
//   plan_push       where a push puts the closed fingers into a ring's hole, which way it drags them
//
// Every function is real-time safe: no allocation, no I/O, no throw.
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

class MotionPlan {
 public:
  MotionPlan() = default;
  /// The settings are kept by reference and must outlive the plan.
  void configure(const ControllerSettings& settings) noexcept { s_ = &settings; }

  /// How far from a point the hand reaches in the plane (its span and clearance; the fingers'
  /// radius without a hand model), m.
  double hand_reach() const noexcept;
  /// The lowest height a move from `from` to `to` may cross at: top_margin over the top of every
  /// peg within the hand's reach of the segment (in the plane); -inf when none (or no pegs known).
  double clear_height(const WorldModel& world, const Vec3& from, const Vec3& to) const noexcept;
  /// Whether a move from `from` must first climb straight up, and to which height (`height`).
  bool needs_climb(const WorldModel& world, const Vec3& from, const Vec3& to, double& height) const noexcept;
  /// pregrasp_height above the grasp point, and top_margin above every peg within the hand's
  /// reach of it: the descent then goes down beside such a peg, between two checked poses.
  Vec3 pregrasp_goal(const WorldModel& world, const Vec3& grasp) const noexcept;
  /// The point raised to the lowest height the fingers may grasp at.
  Vec3 grasp_goal(const Vec3& point) const noexcept;
  /// Whether a candidate's grasp goal lies inside the workspace.
  bool grasp_inside(const GraspCandidate& c) const noexcept;
  bool inside_workspace(const Vec3& x) const noexcept;
  /// The release point of `ring`: its peg's top plus the grasp offset in the plane, the ring's
  /// bottom release_clearance above the top (the fingers hold the tube at its centre height).
  Vec3 release_goal(const WorldModel& world, int ring, const Vec3& grasp_offset) const noexcept;
  /// Straight up by lift_height from `from`; a ring whose centre lies within its major radius of a
  /// peg's axis, below the top, is also moved over by its offset from that axis (the nearest such peg).
  Vec3 lift_goal(const WorldModel& world, int ring, const Vec3& from) const noexcept;
  /// A DMP sample `desired`, moved from `before` in `dt` seconds, kept no lower than the lower of the
  /// motion's two ends and of `before` (and than the fingers grasp), coming down onto that floor no
  /// faster than it can stop there at kFloorBraking x limits.max_acceleration (v = sqrt(2 a h)), and
  /// inside the workspace widened to `before`.
  Vec3 keep_in_bounds(const Vec3& desired, const Vec3& before, const Vec3& motion_start, const Vec3& goal,
                      double dt) const noexcept;
  /// The orientation a DMP from (from, from_q) to (to, to_q) turns to: to_q when the turn of the
  /// heading relative to the wrist's middle is at most kMaxDmpTurn, else kMaxDmpTurn of it, the way
  /// that never crosses the half turn opposite the wrist's middle.
  Quat wrist_way(const Vec3& from, const Quat& from_q, const Vec3& to, const Quat& to_q) const noexcept;
  /// Of the two headings of a closing axis, the one nearer `current`, unless it lies more than a
  /// quarter turn (plus hysteresis) from the wrist's middle over `target`.
  double choose_heading(double axis_heading, const Vec3& target, double current) const noexcept;

  /// A push of a ring (ActionMotion::kPush): the closed fingers go down at `start` (inside the
  /// ring's hole, on its side away from what is in the way, at the height a grasp takes the tube)
  /// and are dragged straight to `end`; `axis_heading`: the fingers' heading (tool_down's: the
  /// closing axis), across the drag so that the hand's narrow side leads and trails, or along it
  /// when no way clears with the narrow side leading.
  struct Push {
    Vec3 start = Vec3::Zero(), end = Vec3::Zero();
    double axis_heading = 0.0;
  };
  /// The push of `ring`: away from the nearest peg or other ring perception found (in plan view,
  /// beyond their radii), or turned from there by 30, 60, ... 180 degrees, the first way along which
  /// the hand keeps motion.push_clearance beyond obstacles.hand_radius from every peg standing above
  /// its bottom (from the start), the ring keeps motion.push_clearance from every peg and ring (or
  /// gets no nearer one already closer at the start), the closed fingers keep off every other ring's
  /// tube (a ring lying on another is pushed only where the fingers miss the lower one), and they
  /// stay inside the workspace; every way with the closing axis across the drag first, then every
  /// way with it along the drag (the hand's long side leading). False when no way does, when a peg stands
  /// inside the ring's hole (a push cannot take it off; it needs a lift), or when the hole cannot hold
  /// the closed fingers.
  bool plan_push(const WorldModel& world, int ring, Push& out) const noexcept;

  /// rad: the most a DMP turns the fingers' heading (wrist_way).
  static constexpr double kMaxDmpTurn = 2.6;
  /// rad: a heading already chosen is kept while it is this far past a quarter turn from the reference.
  static constexpr double kHeadingHysteresis = 0.35;
  /// The share of limits.max_acceleration a DMP sample brakes at onto its floor (keep_in_bounds): a
  /// quarter, so that the safety filter, whose own braking reaches the whole limit, follows it down
  /// without overshooting the floor.
  static constexpr double kFloorBraking = 0.25;

 private:
  const ControllerSettings* s_ = nullptr;
};

}  // namespace surgauto::core
