#pragma once
// Status codes shared by every real-time entry point of surgauto::core.
// Fixed integer values (documented in README.md, "Status codes"): >= 0 normal, < 0 error.
// New codes are appended; existing values never change.
#include <cstdint>

namespace surgauto::core {

enum class Status : int32_t {
  // --- normal (>= 0) -----------------------------------------------------------------------
  kOk = 0,              ///< stepped; still running
  kConverged = 1,       ///< the motion reached its goal within tolerance (DMP stop rule)
  kInsideObstacle = 2,  ///< stepped, but the point is at or inside an obstacle surface (C <= 0);
                        ///< the repulsive force was clamped and stays finite
  kHolding = 3,         ///< nothing to do: output holds the last set-point
  kTaskDone = 4,        ///< the task is complete
  kActionKept = 20,     ///< rules: no action rule fired; the current action and target continue

  // --- errors (< 0): the output is a defined safe command (hold, open nothing) ---------------
  kNotConfigured = -1,     ///< configure() was not called or failed
  kInvalidInput = -2,      ///< NaN/Inf or out-of-range input; rejected, state unchanged
  kCapacityExceeded = -3,  ///< more basis functions/obstacles/rules than the compile-time capacity
  kIntegratorFailure = -4, ///< SUNDIALS returned an error
  kStepLimit = -5,         ///< hard cap on steps reached without converging
  kNotStarted = -6,        ///< step() before start()
  kStalePercept = -7,      ///< the latest percept is older than allowed
  kOutOfWorkspace = -8,    ///< a target or state lies outside the workspace box
  kVelocityLimit = -9,     ///< the commanded motion exceeds the velocity limit
  kNoAction = -10,         ///< the rules chose no action (or more than one)
  kRingNotFound = -11,     ///< the rules chose a ring that perception has not found for 1 s (missing, out of reach)
  kRingOutOfReach = -12,   ///< no grasp candidate of the ring passed the robot's reachability check
  kGraspAttemptsExhausted = -13,  ///< the rules stopped the task: a ring cannot be grasped within the ontology's maximum of attempts
  kPlacementUnseen = -14,  ///< every ring was let go on its peg, but one was never seen there afterwards (1 s at the start location)
  kPegNotFound = -15,      ///< a peg was never seen (1 s after the rules wanted a ring grasped): no ring is picked up it could not be placed
  kNoProgress = -16,       ///< no action or look aside began for task.stall_timeout_ns (20 s): the task is held up
  kGraspTargetUnsteady = -17,  ///< a grasp re-aimed motion.max_reaims times without descending: the check's verdicts on the ring's candidates keep changing
  kRuleTableInvalid = -20,  ///< rules: the compiled rule table fails validation
  kRuleConflict = -21,      ///< rules: two rules of equal priority chose different decisions
  kFactsOutOfTable = -22,   ///< rules: ring count or target ring does not fit the table
  kNoTransition = -23,      ///< the executor's phase table has no row for what happened (a bug, never a decision)
};

/// True for the normal codes (>= 0).
constexpr bool is_ok(Status s) noexcept { return static_cast<int32_t>(s) >= 0; }

/// Short stable name of a status code, e.g. "converged". Never null.
const char* status_name(Status s) noexcept;

}  // namespace surgauto::core
