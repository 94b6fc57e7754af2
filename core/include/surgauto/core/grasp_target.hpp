#pragma once
// The grasp target: which of perception's grasp candidates a grasp goes to, and what the robot
// side's verdicts on them (Verdict: unchecked, passed, refused) mean for it. It owns the choice of
// candidate and the memory of refusals; the executor asks it when a grasp begins (choose), while
// the hand approaches (follow) and when the hand arrives above the ring (on_arrival).
//
// Identity: the target is the candidate at the planar angle around its ring's fitted centre it
// was chosen at; associate() is the one place a frame's candidates are matched to it (the nearest
// in angle), and the one place a refusal is matched to the target's pose (within kSamePoint of
// its point and kSameDirection of its angle).
//
// Every function is real-time safe: no allocation, no I/O, no throw.
#include <cstdint>

#include "surgauto/core/motion_plan.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

class GraspTarget {
 public:
  /// What follow() and on_arrival() answer.
  enum class Answer : int8_t {
    kKeep = 0,            ///< go on to the target as it is (follow), or descend onto it (on_arrival)
    kRetarget = 1,        ///< the ring moved: the pre-grasp moves to the new grasp point
    kReaim = 2,           ///< over to another candidate the check passed, at no lower height, then down
    kOutOfReach = 3,      ///< no candidate the check passed is left: kRingOutOfReach
    kOutOfWorkspace = 4,  ///< the moved ring's grasp point is outside the workspace
    kUnsteady = 5,        ///< a re-aim is due but this grasp made max_reaims already: kGraspTargetUnsteady
  };
  /// Why, for the explanation of a decision (docs/controller.md).
  enum class Reason : int8_t {
    kNone = 0,
    kCloseAbove = 1,     ///< the hand is within freeze_distance of the grasp point: it hides the ring
    kPartView = 2,       ///< the ring was seen in part: a fit of the rest may be centimetres off
    kSmallMove = 3,      ///< the goal moved less than goal_update_distance (or a jump no push makes)
    kMoved = 4,          ///< the ring moved
    kMovedToPassed = 5,  ///< ... and the candidate at the old angle is not one the check passed
    kRefusedHere = 6,    ///< the check refused the target's pose on a percept since it was set
    kNotPassed = 7,      ///< the target is one the check did not pass (refused, or unchecked beside passed ones)
    kNonePassed = 8,     ///< ... and no other candidate the check passed is left
    kGrasp = 9,          ///< nothing against the target: descend
    kReaimLimit = 10,    ///< (with kUnsteady) the grasp re-aimed max_reaims times
  };
  struct Update {
    Answer answer = Answer::kKeep;
    Reason reason = Reason::kNone;
  };
  /// The frame's view of the target: its candidate, and whether the check refused or passed its pose.
  struct Association {
    const GraspCandidate* matched = nullptr;  ///< null when the target is the percept's own grasp point
    bool refused_here = false;
    bool passed_here = false;
  };

  /// The plan is kept by reference and must outlive the target; `max_reaims`: re-aims one grasp
  /// may make (motion.max_reaims).
  void configure(const MotionPlan& plan, const PerceptionSettings& perception, int32_t max_reaims) noexcept {
    plan_ = &plan;
    perception_ = &perception;
    max_reaims_ = max_reaims;
  }
  /// No target, no verdict remembered, no re-aim counted.
  void reset() noexcept;

  /// A grasp of `ring` begins, after `failures` grasps of it closed on nothing: takes the
  /// failures-th usable candidate (mod their count) in perception's order. Usable: not refused,
  /// its grasp inside the workspace, and one the check passed whenever it passed any. kOk (also
  /// when the ring has no candidates: its grasp point), kOutOfWorkspace (the only candidates not
  /// refused lie outside the workspace) or kRingOutOfReach (every candidate refused). The grasp's
  /// re-aims are counted from here.
  Status choose(const WorldModel& world, int ring, int32_t failures) noexcept;
  /// What choose() would answer, with nothing changed.
  Status reach(const WorldModel& world, int ring) const noexcept;
  /// The one place a frame's candidates are associated with the target.
  Association associate(const WorldModel& world, int ring) const noexcept;
  /// The target's grasp point in this frame (the percept's grasp point when no candidate is in use).
  Vec3 point(const WorldModel& world, int ring) const noexcept;
  /// The heading the fingers close with at the target: the one the check passed it with, else
  /// across the tube (the nearer of the two to `current`, plan's choice). False: no heading (the
  /// point is the ring's centre), `heading` unchanged.
  bool aim(const WorldModel& world, int ring, double current, double& heading) const noexcept;
  /// The pre-grasp is set over `grasp`: it becomes the target, its offset from the ring centre is
  /// kept for the release, and the check's verdicts on its pose are remembered from this frame on.
  void take(const WorldModel& world, int ring, const Vec3& grasp) noexcept;
  /// Every frame of the approach: remembers a refusal, and a pass, of the target's pose.
  void note_verdicts(const WorldModel& world, int ring) noexcept;

  /// While the hand approaches (hand: its desired position; goal: the pre-grasp now): kKeep, or
  /// kRetarget with the new grasp and pre-grasp points (the caller aims and take()s), or
  /// kOutOfWorkspace. A moved ring is followed to the candidate at the old one's angle around it,
  /// or to the first the check passed when that one did not pass and others did (a target the check
  /// passed since take() and has only left unchecked since, at its point, is kept).
  Update follow(const WorldModel& world, int ring, const Vec3& hand, const Vec3& goal, Vec3& grasp, Vec3& pregrasp) noexcept;
  /// The hand arrived above the ring: kKeep (descend onto target()), kReaim with the new grasp and
  /// pre-grasp points (the caller aims and take()s), kOutOfReach, or kUnsteady (a re-aim is due and
  /// max_reaims were made). It does not descend onto a pose the check refused on any percept since
  /// take(), nor onto one it did not pass while it passed another (or refused this one) on a whole
  /// view of the ring, unless the check passed that pose since take() and has left it unchecked
  /// since (it stops checking a ring's candidates after want_reachable passed: no verdict).
  Update on_arrival(const WorldModel& world, int ring, Vec3& grasp, Vec3& pregrasp) noexcept;

  /// The grasp point the pre-grasp was set over (where the descent goes).
  const Vec3& target() const noexcept { return target_; }
  /// It minus the ring's centre, as seen before the fingers came close, m.
  const Vec3& offset() const noexcept { return offset_; }
  bool refused() const noexcept { return refused_; }
  /// A percept since take() had the check pass the target's pose.
  bool passed() const noexcept { return passed_; }
  int32_t reaims() const noexcept { return reaims_; }

  /// m: a candidate this close (in the plane) to the target is a verdict on its point (a fit moves
  /// about a millimetre from frame to frame; neighbouring candidates are 2 cm apart).
  static constexpr double kSamePoint = 0.008;
  /// rad: ... and at an angle around its ring's fitted centre this close to the target's: a
  /// refusal is of a pose (a part fit centimetres off can put a candidate on the point at a right angle).
  static constexpr double kSameDirection = 0.35;

 private:
  static bool any_passed(const WorldModel& world, int ring) noexcept;
  bool at_target(const GraspCandidate& c) const noexcept;
  bool usable(const GraspCandidate& c, bool passed_any) const noexcept;
  void use(const WorldModel& world, int ring, const GraspCandidate& c) noexcept;

  const MotionPlan* plan_ = nullptr;
  const PerceptionSettings* perception_ = nullptr;
  bool use_candidate_ = false;  ///< the target is one of perception's candidates
  double angle_ = 0.0;          ///< ... the one at this planar angle around the ring centre
  Vec3 target_ = Vec3::Zero();
  double target_angle_ = 0.0;   ///< the target's planar angle around the ring centre when taken
  Vec3 offset_ = Vec3::Zero();
  bool refused_ = false;        ///< a percept since take() had the check refuse the target's pose
  bool passed_ = false;         ///< ... pass it
  int32_t max_reaims_ = 4;
  int32_t reaims_ = 0;          ///< since choose()
};

}  // namespace surgauto::core
