#pragma once
// Joint-space path planning for moves whose straight joint segment is blocked: RRT-Connect
// (OMPL) over the soft joint limits, the world's collision query as the state check and its
// certified swept-segment check as the motion check (so every straight piece of the returned
// path is certified free), then deterministic shortcutting.
//
// Deterministic: the result is a pure function of (world state, request, options): samples come
// from the request's seed (SplitMix64, not OMPL's process-wide generator), the trees use OMPL's
// linear nearest-neighbour search, and the shortcutting is our own. Bounded: the search stops
// after max_iterations RRT-Connect iterations or max_checks collision checks; a wall-clock cap
// only turns a search that runs that long into kTimedOut, never into another path. Quiet: OMPL's
// log output is dropped while a plan runs.
// Set-up level: plan() allocates; it uses the world's query scratch, so a world (and its
// planners) serves one thread at a time. Throws only std::bad_alloc.
#include <cstdint>
#include <vector>

#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/kinematics.hpp"

namespace surgauto::robot {

/// Fixed integer codes: >= 0 a path, < 0 none (waypoints empty).
enum class PlanStatus : int32_t {
  kPlanned = 0,              ///< a path around the obstacles, shortened
  kDirect = 1,               ///< the straight segment is certified free: waypoints {from, to}
  kStartInCollision = -1,    ///< `from` is within the margin of a collision
  kGoalInCollision = -2,     ///< `to` is within the margin of a collision
  kNoPathWithinBudget = -3,  ///< max_iterations or max_checks spent without a path
  kInvalidInput = -4,        ///< non-finite or outside the soft limits, finger out of range, bad options
  kTimedOut = -5,            ///< the wall-clock cap stopped it (the one outcome that depends on time)
};
const char* plan_status_name(PlanStatus s) noexcept;

struct PlannerOptions {
  int max_iterations = 20000;  ///< RRT-Connect iterations (deterministic budget)
  int max_checks = 100000;     ///< state and segment checks of the search (deterministic budget)
  double max_seconds = 10.0;   ///< wall-clock safety cap of the whole plan, s
  double range = 1.0;          ///< longest tree edge, rad (joint-space Euclidean)
  int shortcut_rounds = 64;    ///< random shortcut attempts (besides two greedy passes)
  SegmentOptions segment;      ///< certified check settings; segment.margin is the clearance kept
};

struct PlanRequest {
  Joints from = Joints::Zero();
  Joints to = Joints::Zero();
  double finger = 0.04;  ///< one finger's opening during the move (gripper width / 2), m
  uint64_t seed = 1;     ///< the planner's random stream
};

struct JointPath {
  PlanStatus status = PlanStatus::kInvalidInput;
  std::vector<Joints> waypoints;  ///< from first, to last (exactly); every piece certified free
  int iterations = 0;             ///< RRT-Connect iterations (termination-condition evaluations)
  int checks = 0;                 ///< state and segment checks of the search
  int segment_checks = 0;         ///< certified segment checks in all (search, shortcuts, final)
  double length = 0;              ///< sum of joint-space Euclidean piece lengths, rad
  /// Smallest pair distance found along the path by the final certification (exact at every
  /// waypoint), m; the true minimum lies between clearance_bound and this.
  double min_clearance = 0;
  double clearance_bound = 0;  ///< certified lower bound of the clearance all along the path, m
};

class JointPlanner {
 public:
  explicit JointPlanner(const CollisionWorld& world, PlannerOptions options = {});
  JointPath plan(const PlanRequest& request) const;
  const PlannerOptions& options() const noexcept { return options_; }

 private:
  bool certified(const Joints& a, const Joints& b, double finger, int& checks) const noexcept;
  void shortcut(std::vector<Joints>& path, double finger, uint64_t seed, int& checks) const;

  const CollisionWorld& world_;
  PlannerOptions options_;
};

}  // namespace surgauto::robot
