#pragma once
// Why a closed-loop run stopped, in one line: the text of a core safe stop from the facts it is
// about (StopFacts, gathered once when the stop happens), and the harness's own stops.
#include <cstdint>
#include <string>

#include "surgauto/core/controller.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::harness {

/// A time as the reasons write it: seconds, shortest round-trip form.
std::string at_time(int64_t ns);

/// What a safe stop's text says, read from the controller, its output and the last percept.
struct StopFacts {
  int64_t time_ns = 0;     ///< the tick the stop happened at
  std::string action;      ///< the action that was running (its ontology name)
  /// The ring the stop is about, e.g. "red ring" ("ring" when none): the awaited one for
  /// ring_not_found and peg_not_found, else the output's target.
  std::string ring = "ring";
  int32_t attempts = 0;    ///< grasp starts for the output's target ring
  /// Where that ring lies (ring_out_of_reach): around another ring's peg (the peg's axis passes
  /// through its hole, peg_through_hole), or beside a peg.
  enum class NearPeg { kNone, kAround, kBeside } near = NearPeg::kNone;
  std::string near_peg;    ///< the peg it lies around or beside
  /// degrees: how far the ring's fitted axis leans from the vertical (ring_out_of_reach names a
  /// tilt of kNamedTilt or more: the grasps are built top-down, and a steep ring has few).
  double tilt_deg = 0.0;
  static constexpr double kNamedTilt = 10.0;
  /// ... or, near no peg, over another ring (their circles overlap in plan view): that ring, e.g.
  /// "red ring", and whether this one lies on it (its centre the higher) or under it.
  std::string over_ring;
  bool on_top = true;
  /// Another ring the named one crosses in plan view at about its height, neither on top (the
  /// robot-side check refuses a tangled ring's grasps: GraspCheckOptions::tangle_height).
  std::string tangled_ring;
  bool object_at_edge = false;  ///< the last frame had a ring or peg cut by the image border
  std::string missing_peg; ///< the first of the task's pegs the last percept lacks ("" : none)
  int64_t unseen_wait_ns = 0;    ///< perception.ring_not_found_ns
  int64_t stall_timeout_ns = 0;  ///< task.stall_timeout_ns
  int32_t max_reaims = 0;        ///< motion.max_reaims
  /// ring_out_of_reach: whether the task has a push, the pushes of that ring begun and the
  /// ontology's maximum (fewer than it: the push could not begin, no way clears the ring).
  bool can_push = false;
  int32_t pushes = 0;
  int32_t max_pushes = 0;
};

/// Whether a vertical peg axis through `peg` (x, y) passes through the hole of the ring of centre
/// `centre`, unit `axis` and major radius `major`: where the axis meets the ring's plane is within
/// `major` of the centre (a flat ring: the centre within `major` of the axis in plan view; a ring
/// on edge, its axis within about 6 degrees of horizontal: never).
bool peg_through_hole(const core::Vec3& centre, const core::Vec3& axis, const core::Vec3& peg, double major);

/// The facts of the stop `out.status` at tick t. The one place StopFacts is filled.
StopFacts stop_facts(const core::ControllerSettings& settings, const scene::Board& board, const core::Controller& controller,
                     const core::ControllerOutput& out, const core::Percept& percept, int64_t t, const std::string& action);

/// The text of a core safe stop (a status that is not ok and not stale_percept).
std::string stop_reason(core::Status status, const StopFacts& facts);

/// No fresh percept for 2 s: the harness ends the run.
std::string stale_percept_reason(int64_t t);

/// The arm did not follow the set-point for 300 ticks in a row (the last IK's status, and what obstructed it).
std::string arm_stop_reason(robot::IkStatus status, const std::string& obstruction, int64_t t, const std::string& action,
                            core::MotionPhase phase);

}  // namespace surgauto::harness
