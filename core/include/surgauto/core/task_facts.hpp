#pragma once
// The facts of one control tick, computed from a plain observation by small pure predicates
// with named thresholds. The fact indices below are the observation vocabulary that an ontology
// maps its properties onto (annotation surgauto:observedAs, see docs/knowledge.md); indices from
// kFirstDerivedFact on are left to facts that rules derive (the loader allocates them).
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/fact_set.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/types.hpp"

namespace surgauto::core {

/// Fixed indices of the observed facts. Per-ring facts occupy kMaxRings consecutive indices
/// (ring i at base + i), the current action kMaxActions (action a at kFactCurrentAction + a).
/// New facts go after the last block, so that the indices of the older ones keep their values.
enum FactIndex : int {
  kFactEeAtStart = 0,        ///< end effector within start_tolerance of the start position
  kFactGripperOpen = 1,      ///< gripper width >= open_width
  kFactGripperHoldsRing = 2, ///< ring_width_min <= gripper width < open_width
  kFactGripperMoving = 3,    ///< the gripper fingers are still moving
  kFactTrackingValid = 4,    ///< perception tracks the ring at the gripper
  kFactAllRingsPlaced = 5,   ///< every ring of the task sits on its peg, in the task's last stage
  kFactRingOnPeg = 8,        ///< + ring: that ring sits on its own peg
  kFactNextRing = kFactRingOnPeg + kMaxRings,  ///< + ring: first ring of the sequence off its peg
  kFactTargetRing = kFactNextRing + kMaxRings, ///< + ring: the controller's current target ring
  kFactCurrentAction = kFactTargetRing + kMaxRings,  ///< + action index: the current action
  kFactRingExhausted = kFactCurrentAction + kMaxActions,  ///< + ring: its grasp attempts reached the maximum
  kFactRingSeenRecently = kFactRingExhausted + kMaxRings,  ///< + ring: seen whole since its release, within ring_recent_ns
  kFactPegsKnown = kFactRingSeenRecently + kMaxRings,      ///< every peg's place is known (calibrated)
  kFactWaitExpired = kFactPegsKnown + 1,       ///< a wait for perception ran past its time (the controller's timer)
  kFactLooksExhausted = kFactWaitExpired + 1,  ///< no look aside is left (max_look_attempts, or nowhere to look from)
  kFactAwaitsPlacement = kFactLooksExhausted + 1,  ///< the wait is for a ring's place to be seen (not for a ring or a peg)
  kFactStageRingsPlaced = kFactAwaitsPlacement + 1,  ///< every ring sits on its peg of the current stage (last or not)
  kFactFinalStage = kFactStageRingsPlaced + 1,       ///< the task is in its last stage
  kFactPlacementsSeen = kFactFinalStage + 1,         ///< every ring's place was seen by perception, not only assumed from its release
  /// + ring: no grasp reaches it: the robot side's check refused every candidate when a grasp of it
  /// was due, or on the hand's arrival above it (until a push of it begins)
  kFactRingOutOfReach = kFactPlacementsSeen + 1,
  kFactPushesExhausted = kFactRingOutOfReach + kMaxRings,  ///< + ring: its pushes reached the maximum
  kFactMotionDone = kFactPushesExhausted + kMaxRings,      ///< the current action's motion ended where it holds
  kFirstDerivedFact = kFactMotionDone + 1,
};
static_assert(kFirstDerivedFact < kMaxFacts, "no room left for derived facts");

/// Named thresholds of the fact predicates (SI units). Defaults fit the Panda hand (0-80 mm
/// opening) and the training rings (tube about 8 mm thick, gripped across the tube).
struct FactThresholds {
  double start_tolerance = 0.005;  ///< m: end effector "at the start configuration"
  double open_width = 0.040;       ///< m: fingers at least this far apart count as open
  double ring_width_min = 0.004;   ///< m: closed on less than this means closed on nothing
  /// Move and Grasp starts per ring after which the ring counts as exhausted (the ontology's
  /// maxGraspAttempts, surgautoRole "data:max_grasp_attempts"): attempts >= this.
  int32_t max_grasp_attempts = 4;
  /// Looks aside per wait after which none is left (the ontology's maxLookAttempts, surgautoRole
  /// "data:max_look_attempts"): looks >= this.
  int32_t max_look_attempts = 2;
  /// Pushes per ring after which none is left (the ontology's maxPushAttempts, surgautoRole
  /// "data:max_push_attempts"): pushes >= this.
  int32_t max_push_attempts = 2;
  /// ns: a sighting at most this old is recent (the setting perception.ring_not_found_ns, which
  /// Controller::configure copies here; the ontology states no time).
  int64_t ring_recent_ns = 1'000'000'000;
};

/// What the controller knows at one tick, before any rule runs.
struct TaskObservation {
  Vec3 ee_position = Vec3::Zero();     ///< end-effector position, base frame, m
  Vec3 start_position = Vec3::Zero();  ///< the standard start position, base frame, m
  double gripper_width = 0.0;          ///< m, distance between the fingers
  bool gripper_moving = false;         ///< fingers still moving (a grasp or release under way)
  bool tracking_valid = false;         ///< perception tracks the ring at the gripper
  int32_t ring_count = 0;              ///< rings of the task, 1..kMaxRings
  std::array<bool, kMaxRings> ring_on_peg{};   ///< per ring index: sits on its own peg
  std::array<int8_t, kMaxRings> sequence{};    ///< ring indices in the order perception reported
  ActionId current_action = 0;         ///< index into the task's actions (0 .. kMaxActions - 1)
  /// Bit a set: action a is aimed at a ring and needs a target (targeted_actions(table)); 0: none checked.
  uint32_t targeted_actions = 0;
  int8_t target_ring = -1;             ///< the controller's current target ring, -1 for none
  /// per ring index: how many times Move and Grasp has started for that ring (counted by the
  /// controller, every start of the action for the ring; never negative)
  std::array<int32_t, kMaxRings> grasp_attempts{};
  /// The task is in its last stage (TaskSettings::stage_count): only then does every ring on its
  /// peg make all_rings_placed (before, the controller latches the next stage instead).
  bool final_stage = true;
  /// per ring index: ns since perception last saw it whole, counted only for a sighting after the
  /// fingers last let it go; -1 for none such
  std::array<int64_t, kMaxRings> ring_sighting_age_ns{-1, -1, -1, -1, -1, -1, -1, -1};
  bool pegs_known = false;        ///< every peg's place is known (the world model calibrated them)
  bool wait_expired = false;      ///< the controller waited for perception longer than it waits
  int32_t look_attempts = 0;      ///< looks aside begun in the current wait (never negative)
  bool can_look = true;           ///< there is a place to look from (motion.view_offset is not zero)
  bool awaits_placement = false;  ///< the wait is for a ring's place to be seen
  /// every ring's place (on its peg of this stage, or off it) was seen by perception since its
  /// release, not only assumed from where the fingers let it go (WorldModel::placements_seen)
  bool placements_seen = false;
  /// per ring index: no grasp reaches it (the controller's latch: the check refused every candidate
  /// when a grasp of it was due, or when the hand arrived above it; cleared when a push of it begins)
  std::array<bool, kMaxRings> ring_out_of_reach{};
  /// per ring index: pushes of it begun (never negative)
  std::array<int32_t, kMaxRings> push_attempts{};
  /// the current action's own motion has ended where it holds (ActionExecutor::motion_done: a look
  /// aside after it does not undo that)
  bool motion_done = false;
  /// per ring index: the ring lying on it (off its peg, the two overlapping in plan view, its centre
  /// higher), -1 for none. The next ring is then the one on top (next_ring).
  std::array<int8_t, kMaxRings> covered_by{-1, -1, -1, -1, -1, -1, -1, -1};
};
static_assert(kMaxRings == 8, "TaskObservation::ring_sighting_age_ns and covered_by list kMaxRings values");

/// The facts of one tick plus the two numbers the engine keeps when no rule decides.
struct TaskFacts {
  FactSet bits;
  ActionId current_action = 0;
  int8_t target_ring = -1;
  int8_t ring_count = 0;
};

// --- the predicates (pure, noexcept; real-time safe: no allocation, no I/O, no throw) ---------

/// End effector within `t.start_tolerance` (Euclidean) of the start position.
bool ee_at_start(const TaskObservation& o, const FactThresholds& t) noexcept;
/// Fingers at least `t.open_width` apart.
bool gripper_open(const TaskObservation& o, const FactThresholds& t) noexcept;
/// Fingers stopped between `t.ring_width_min` and `t.open_width`: closed on a ring.
bool gripper_holds_ring(const TaskObservation& o, const FactThresholds& t) noexcept;
/// The first ring of the perceived sequence that is not on its peg, or -1 when all are placed;
/// when another ring off its peg lies on it (covered_by), that one (and so on up, at most
/// ring_count steps): a ring is taken from under another only once the one on top is gone.
int next_ring(const TaskObservation& o) noexcept;
/// Ring `ring` has used up its grasp attempts: grasp_attempts[ring] >= t.max_grasp_attempts
/// (false for a ring index outside [0, ring_count)).
bool ring_attempts_exhausted(const TaskObservation& o, const FactThresholds& t, int ring) noexcept;
/// Ring `ring` was seen whole since its release at most `t.ring_recent_ns` ago:
/// 0 <= ring_sighting_age_ns[ring] <= t.ring_recent_ns (false for a ring outside [0, ring_count)).
bool ring_seen_recently(const TaskObservation& o, const FactThresholds& t, int ring) noexcept;
/// No look aside is left: !can_look, or look_attempts >= t.max_look_attempts.
bool looks_exhausted(const TaskObservation& o, const FactThresholds& t) noexcept;
/// Ring `ring` has used up its pushes: push_attempts[ring] >= t.max_push_attempts (false for a ring
/// index outside [0, ring_count)).
bool ring_pushes_exhausted(const TaskObservation& o, const FactThresholds& t, int ring) noexcept;

/// Checks an observation: finite numbers, ring_count in range, sequence a permutation of the
/// rings, no negative grasp or push attempts (of the task's rings) or look attempts, current action in 0 .. kMaxActions - 1,
/// target ring in range (and present when the current action is one of targeted_actions). Real-time safe.
Status validate(const TaskObservation& o) noexcept;

/// Computes every observed fact of the tick. On an invalid observation returns the error of
/// validate() and leaves `out` with no facts. Real-time safe: no allocation, no I/O, no throw.
Status compute_facts(const TaskObservation& o, const FactThresholds& t, TaskFacts& out) noexcept;

}  // namespace surgauto::core
