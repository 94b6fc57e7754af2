#pragma once
// Runs the motion of the action the rules chose, phase by phase, and says what the gripper should
// do. The action's ActionSpec (from the ontology) says which motion of the repertoire runs, with
// which learned gesture. The desired pose it produces is continuous in time (every motion starts
// where the last one's desired pose is); the safety filter downstream limits how the set-point
// follows it.
//
// The phases change only by the phase table (kPhaseTable, printed in docs/controller.md): a row
// (phase, event, motions) -> (next phase, what to do). Events are what happened: a move began or
// climbed first, a DMP reached its last sample, a straight move arrived, the grasp target refused
// or lost its candidate, the settle judge's answer. Three units answer the questions the table
// asks: GraspTarget (which candidate, and the robot side's verdicts on it), MotionPlan (where a
// motion may go and how high), SettleJudge (is the ring centred over its peg).
//
// Every kDmp motion moves the whole pose: the position and the fingers' orientation by the
// gesture's quaternion DMP, from the orientation the robot was last sent to the motion's heading.
//
// enter(), look_from(), follow_target() and advance() are real-time safe: no allocation, no I/O,
// no throw.
#include <array>
#include <cstdint>

#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/dmp_rollout.hpp"
#include "surgauto/core/grasp_target.hpp"
#include "surgauto/core/motion_plan.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/core/robot_state.hpp"
#include "surgauto/core/settle_judge.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

/// The phases of an action's motion. Fixed values (they appear in recorded outputs).
enum class MotionPhase : int8_t {
  kIdle = 0,      ///< nothing commanded yet
  kDmp = 1,       ///< following the action's DMP
  kApproach = 2,  ///< straight to the DMP's goal, fingers turning to their heading
  kDescend = 3,   ///< straight down onto the tube (grasp) or over the peg (place)
  kClose = 4,     ///< at the grasp point, the gripper closing (the rules see it close)
  kSettle = 5,    ///< at the release point, the settle judge waiting for fresh percepts
  kCorrect = 6,   ///< moving by the error the judge agreed on
  kOpen = 7,      ///< a place lets its ring go: the gripper opening, the tool backing up (the release is judged from here)
  kHold = 8,      ///< holding position: a move's end (start, finish, a look aside, a retreat), or an abort / a lost target
  kRetreat = 9,   ///< a release (drop, missed grasp): the gripper open, the tool backing straight up
  kLift = 10,     ///< straight up first: a place's lift, or a move that would leave from below a peg top it passes
  kBackOff = 11,  ///< a grasp's close stalled open: the tool backs straight up, the fingers still closing
  kPush = 12,     ///< a push: the closed fingers dragged straight across the table inside the ring's hole
  kRise = 13,     ///< a push's end: straight up, the fingers still closed (they open once up: kHold)
};
inline constexpr int kMotionPhaseCount = 14;
const char* phase_name(MotionPhase p) noexcept;

/// What happened, for the phase table. Fixed values.
enum class PhaseEvent : int8_t {
  kReset = 0,       ///< reset()
  kClimb = 1,       ///< a move (or a place's lift) starts straight up
  kDmpStarted = 2,  ///< a DMP began
  kDmpDone = 3,     ///< a DMP reached its last sample (or began within its tolerance)
  kArrived = 4,     ///< a straight move reached its goal (and the fingers their heading)
  kRefused = 5,     ///< above the ring, the grasp target re-aims (GraspTarget::on_arrival)
  kLost = 6,        ///< above the ring, no candidate the check passed is left
  kOffPeg = 7,      ///< the settle judge asks for a correction
  kSettled = 8,     ///< the settle judge says let go
  kTimeout = 9,     ///< the settle judge saw no fresh percept settle it in time: let go
  kRetreat = 10,    ///< a release begins: open and back up
  kHalt = 11,       ///< an abort: hold
  kBlocked = 12,    ///< a grasp's descent: the set-point at its goal, the measured tool short of it for motion.blocked_timeout_ns
  kCloseStalled = 13,  ///< a grasp's close: the fingers still read open motion.close_timeout_ns after they began to close
};
inline constexpr int kPhaseEventCount = 14;
const char* event_name(PhaseEvent e) noexcept;

/// What a transition does besides changing the phase. Fixed values.
enum class PhaseEffect : int8_t {
  kNone = 0,
  kFirstDmpStep = 1,    ///< take the DMP's first step
  kDescendToGrasp = 2,  ///< the goal: the grasp target (the point the pre-grasp was set over)
  kDescendToRelease = 3,///< the goal: the release point
  kCloseGripper = 4,
  kStartSettle = 5,     ///< the settle judge starts (fresh percepts from now)
  kRestartSettle = 6,   ///< ... again after a correction
  kCorrect = 7,         ///< the goal moves by the judge's correction
  kLetGo = 8,           ///< the gripper opens, the goal backs up by retreat_height, the release is noted
  kBeginMove = 9,       ///< the move the climb was for begins (raises dmp_started or dmp_done)
  kCloseWhereBlocked = 10,  ///< the goal: the tool where it stopped, arrive_tolerance up (no longer pressing); close the gripper
  kBackOffClosing = 11,     ///< the goal: the tool where it is, retreat_height up; the fingers keep closing
  kDescendIntoRing = 12,    ///< the goal: the push's start, in the ring's hole
  kDrag = 13,               ///< the goal: the push's end
  kRiseClosed = 14,         ///< the goal: the tool where it is, retreat_height up; the fingers stay closed
  kOpenAfterPush = 15,      ///< open the gripper, note the push's end (the ring is awaited where it came to rest)
};
const char* effect_name(PhaseEffect e) noexcept;

/// The motion a row applies to: a bit per ActionMotion (a look aside is kLookAside's).
inline constexpr uint8_t motion_bit(ActionMotion m) noexcept { return static_cast<uint8_t>(1u << static_cast<int>(m)); }
inline constexpr uint8_t kLookBit = motion_bit(ActionMotion::kLookAside);
inline constexpr uint8_t kAllMotions = static_cast<uint8_t>((1u << kActionMotionCount) - 1u);
static_assert(kAllMotions == 0xff, "the phase table's motions are eight bits");

/// One row of the phase table. `any_phase`: the row applies whatever the phase.
struct PhaseTransition {
  MotionPhase from;
  bool any_phase;
  PhaseEvent event;
  uint8_t motions;
  MotionPhase to;
  PhaseEffect effect;
};

/// The phase table: the first row that matches (phase, event, motion) applies.
extern const std::array<PhaseTransition, 30> kPhaseTable;
/// The row for (phase, event, motion bit), or null when none.
const PhaseTransition* find_transition(MotionPhase from, PhaseEvent event, uint8_t motion) noexcept;

class ActionExecutor {
 public:
  ActionExecutor() = default;
  ActionExecutor(const ActionExecutor&) = delete;
  ActionExecutor& operator=(const ActionExecutor&) = delete;

  /// Set-up (allocates: SUNDIALS memory of the gestures' rollouts and the straight one). The
  /// configuration is kept by reference and must outlive the executor.
  Status configure(const ControllerConfig& config);
  /// Idle at `start` (the measured pose), nothing remembered. Real-time safe.
  void reset(const Pose& start) noexcept;

  /// Starts the motion of `action` (an index into the rules' actions) aimed at `ring` from the
  /// current desired pose. kOk, or the reason it cannot start (kNoAction: no ring to aim at, or no
  /// such action; kOutOfWorkspace: its goal is outside; kRingOutOfReach: GraspTarget::choose).
  /// grasp_failures: how many grasps of `ring` closed on nothing so far.
  Status enter(ActionId action, int8_t ring, const WorldModel& world, const ObstacleField* field,
               int32_t grasp_failures = 0) noexcept;
  /// While approaching a ring: moves the goal when perception shows the ring moved
  /// (GraspTarget::follow). kOutOfWorkspace when it moved out of the workspace.
  Status follow_target(const WorldModel& world) noexcept;
  /// Advances the motion by dt_ns of time. setpoint: the pose the robot was last sent (the
  /// fingers' heading is checked on it); measured: the robot's measured TCP pose (arrival; a DMP's
  /// clock slows while it or the set-point trails the DMP, in position or orientation); gripper_width:
  /// the measured opening (letting a ring go, the tool backs up once it reads open).
  Status advance(int64_t dt_ns, int64_t now_ns, const Pose& setpoint, const Pose& measured, double gripper_width,
                 const WorldModel& world,
                 const ObstacleField* field) noexcept;
  /// Moves the tool, fingers as they are, straight (the zero-forcing DMP, around the pegs) to a
  /// place the camera may see past it, keeping the action and its ring; ends in kHold. The next
  /// enter() ends the look.
  Status look_from(const Vec3& position, const WorldModel& world, const ObstacleField* field) noexcept;

  ActionId action() const noexcept { return action_; }
  /// The motion the current action runs (its ActionSpec's).
  ActionMotion motion() const noexcept { return motion_; }
  int8_t target_ring() const noexcept { return ring_; }
  MotionPhase phase() const noexcept { return phase_; }
  const Pose& desired() const noexcept { return desired_; }
  GripperAction gripper() const noexcept { return gripper_; }
  /// The current goal: the DMP's goal while it runs, the straight move's target after it.
  const Vec3& goal() const noexcept { return goal_; }
  const Vec3& motion_start() const noexcept { return motion_start_; }
  bool in_dmp() const noexcept { return phase_ == MotionPhase::kDmp; }
  bool looking() const noexcept { return looking_; }
  /// A look aside that reached the place it looks from.
  bool looked() const noexcept { return looking_ && phase_ == MotionPhase::kHold; }
  /// Whether a grasp of `ring` would find a candidate (GraspTarget::choose's answer, nothing changed):
  /// kOk, kOutOfWorkspace or kRingOutOfReach.
  Status grasp_reach(const WorldModel& world, int ring) const noexcept { return target_.reach(world, ring); }
  /// The current action's own motion reached its end (kHold) since it began; a look aside after it
  /// does not undo that.
  bool motion_done() const noexcept { return motion_done_; }
  /// A place letting its ring go (kOpen).
  bool letting_go() const noexcept { return motion_ == ActionMotion::kPlace && phase_ == MotionPhase::kOpen; }
  /// A motion that ended where it holds (kHold) for the motion m.
  bool holding(ActionMotion m) const noexcept { return motion_ == m && phase_ == MotionPhase::kHold; }
  /// Whether the executor has not begun any motion since reset().
  bool idle() const noexcept { return phase_ == MotionPhase::kIdle; }
  int32_t corrections() const noexcept { return settle_.corrections(); }
  /// The grasp point minus the ring's centre, as seen before the fingers came close, m.
  const Vec3& grasp_offset() const noexcept { return target_.offset(); }
  const GraspTarget& grasp_target() const noexcept { return target_; }
  /// When the fingers last began to let a ring go (a place's kOpen, or a release), ns.
  int64_t release_time() const noexcept { return release_ns_; }
  /// The ring it let go then (-1: none yet).
  int8_t released_ring() const noexcept { return released_ring_; }
  /// Whether the fingers had lifted that ring (it was carried) or only closed on it and missed.
  bool released_lifted() const noexcept { return released_lifted_; }
  /// Whether the ring was let go where it threads onto its peg (SettleJudge::release_confirmed).
  bool release_confirmed() const noexcept { return release_confirmed_; }
  /// Pegs whose potential surface a DMP stage touched since the last call (and clears it).
  uint32_t take_clamped_mask() noexcept {
    const uint32_t m = clamped_mask_;
    clamped_mask_ = 0;
    return m;
  }

 private:
  /// The phase table's dispatcher: the only writer of phase_.
  Status fire(PhaseEvent e) noexcept;
  Status apply(PhaseEffect effect) noexcept;
  uint8_t route() const noexcept;  ///< the motion bit the table reads
  // A move to `goal` by `rollout`: straight up first (kClimb) when the plan says it must climb,
  // then the DMP (begin_dmp).
  Status begin_move(DmpRollout* rollout, const Vec3& goal, double tau) noexcept;
  Status begin_dmp(DmpRollout* rollout, const Vec3& goal, double tau) noexcept;
  Status begin_carry() noexcept;  ///< the place motion's DMP, to above release_
  DmpRollout* gesture_rollout() noexcept;  ///< the current action's gesture (or the straight one)
  double gesture_duration() const noexcept;  ///< its mean duration, s
  Status step_dmp(int64_t& left_ns) noexcept;
  bool straight(double dt) noexcept;  ///< moves the desired position toward goal_; true on it
  bool aimed(const Pose& setpoint) const noexcept;
  bool arrived(const Vec3& measured) const noexcept;
  /// Letting a ring go: the fingers read open (the OpenGripper width), or motion.open_timeout_ns passed.
  bool fingers_let_go() const noexcept;
  Status arrive() noexcept;  ///< a straight move arrived: the grasp target's answer, then the table
  void take_grasp(const Vec3& grasp) noexcept;  ///< the fingers aimed at the grasp target, which takes `grasp`
  void settle() noexcept;  ///< the settle judge's answer, then the table
  double dmp_slowdown(const Pose& setpoint, const Pose& measured) const noexcept;

  const ControllerConfig* config_ = nullptr;
  MotionPlan plan_;
  GraspTarget target_;
  SettleJudge settle_;
  std::array<DmpRollout, kMaxGestures> gestures_;
  DmpRollout straight_;
  DmpRollout* active_ = nullptr;
  // The move begin_move() begins after its climb (kLift); null: none (a place's lift: the carry).
  DmpRollout* pending_ = nullptr;
  Vec3 pending_goal_ = Vec3::Zero();
  double pending_tau_ = 0.0;
  // The context of the call in progress (enter, look_from, follow_target, advance).
  const WorldModel* world_ = nullptr;
  const ObstacleField* field_ = nullptr;

  ActionId action_ = 0;
  ActionMotion motion_ = ActionMotion::kToStart;
  int8_t ring_ = -1;
  MotionPhase phase_ = MotionPhase::kIdle;
  GripperAction gripper_ = GripperAction::kOpen;
  Pose desired_{};
  double heading_ = 0.0;  ///< the fingers' target heading (desired orientation tool_down(heading_))
  Vec3 goal_ = Vec3::Zero(), motion_start_ = Vec3::Zero();
  // DMP sampling: samples every kDmpStepNs of motion time, the desired position interpolated.
  int64_t dmp_time_ns_ = 0;  ///< motion time since the last sample, ns
  Vec3 dmp_prev_ = Vec3::Zero(), dmp_next_ = Vec3::Zero();
  // ... and its orientation, slerped; the orientation it turns to (MotionPlan::wrist_way); the one
  // the motion ends at, where the DMP began, and the set-point's at the last advance.
  Quat dmp_prev_q_ = Quat::Identity(), dmp_next_q_ = Quat::Identity(), dmp_target_q_ = Quat::Identity();
  Quat dmp_final_q_ = Quat::Identity(), dmp_start_q_ = Quat::Identity();
  Quat setpoint_q_ = Quat::Identity();
  bool dmp_done_ = false;
  Vec3 release_ = Vec3::Zero();
  MotionPlan::Push push_{};  ///< the push under way
  int64_t release_ns_ = 0;
  int8_t released_ring_ = -1;
  bool released_lifted_ = false;
  bool looking_ = false;  ///< the motion is a look aside (look_from), not the action's own
  bool motion_done_ = false;  ///< the action's own motion reached kHold (motion_done())
  bool release_confirmed_ = false;
  int64_t open_since_ns_ = 0;  ///< when the fingers last began to open on a ring (kOpen, kRetreat)
  double gripper_width_ = 0;   ///< the measured width at the last advance, m
  int64_t now_ns_ = 0;  ///< the clock at the last advance (a release entered between ticks takes it)
  double tick_s_ = 0.0;  ///< s: the last advance's real period (the floor's braking, keep_in_bounds)
  int64_t blocked_since_ns_ = -1;  ///< a descent's set-point at its goal, the tool not there, since; -1: not so
  int64_t close_since_ns_ = 0;  ///< when the fingers last began to close on a grasp (kClose)
  Vec3 measured_ = Vec3::Zero();  ///< the measured tool position at the last advance
  uint32_t clamped_mask_ = 0;
};

}  // namespace surgauto::core
