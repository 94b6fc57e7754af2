#pragma once
// Runs the motion of the action the rules chose, phase by phase (MotionPhase), and says what the
// gripper should do. The action's ActionSpec (from the ontology) says which motion of the
// repertoire below it runs, with which learned gesture. The desired pose it produces is continuous
// in time (every motion starts where the last one's desired pose is); the safety filter downstream
// limits how the set-point follows it.
//
// Every kDmp motion moves the whole pose: the position and the fingers' orientation by the gesture's
// quaternion DMP (its learned wrist motion; the zero-forcing one turns by the attractor alone),
// from the orientation the robot was last sent to the motion's heading.
//
//   to_start   kDmp (straight, zero forcing) -> kApproach -> kHold
//   grasp      kDmp (its gesture, to pregrasp_height above the grasp point) -> kApproach
//              (closing the DMP's 5 % tolerance, the fingers' last turn across the tube) -> kDescend
//              (straight down onto the tube) -> kClose
//   place      kLift (straight up by motion.lift_height: a gesture that starts sideways would
//              drag the ring over the table) -> kDmp (its gesture, to prerelease_height above
//              the release point) -> kApproach
//              -> kDescend -> kSettle (a fresh percept: is the ring centred over its peg?)
//              -> kCorrect (move by the error seen, at most max_corrections times) -> kSettle
//              ... -> kOpen
//   release    kRetreat (gripper open, straight up by motion.retreat_height) -> kHold
//   finish     kDmp (straight, to the start location) -> kApproach -> kHold, gripper open
//   abort      kHold, gripper open
// While a grasp approaches its ring the goal follows it when it moves (the DMP continues to the
// new goal), except close above it, where the fingers hide it from the camera.
//
// enter(), follow_target() and advance() are real-time safe: no allocation, no I/O, no throw.
#include <array>
#include <cstdint>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/dmp_rollout.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/core/robot_state.hpp"
#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

/// The phases of an action's motion. Fixed values (they appear in recorded outputs).
enum class MotionPhase : int8_t {
  kIdle = 0,      ///< nothing commanded yet
  kDmp = 1,       ///< following the action's DMP
  kApproach = 2,  ///< straight to the DMP's goal, fingers turning to their heading
  kDescend = 3,   ///< straight down onto the tube (grasp) or over the peg (release)
  kClose = 4,     ///< at the grasp point, the gripper closing
  kSettle = 5,    ///< at the release point, waiting for a fresh percept of the ring over its peg
  kCorrect = 6,   ///< moving by the error that percept showed
  kOpen = 7,      ///< releasing: the gripper opening, the tool backing straight up
  kHold = 8,      ///< holding position (finish, abort, the start reached, a release once backed off)
  kRetreat = 9,   ///< release: the fingers open and the tool backs straight up
  kLift = 10,     ///< straight up before a DMP: place (the ring off the table), or a move leaving from below a peg top it passes
};
const char* phase_name(MotionPhase p) noexcept;

class ActionExecutor {
 public:
  ActionExecutor() = default;
  ActionExecutor(const ActionExecutor&) = delete;
  ActionExecutor& operator=(const ActionExecutor&) = delete;

  /// Set-up (allocates: SUNDIALS memory of the gestures' rollouts and the straight one). The configuration is kept by
  /// reference and must outlive the executor.
  Status configure(const ControllerConfig& config);
  /// Idle at `start` (the measured pose). Real-time safe.
  void reset(const Pose& start) noexcept;

  /// Starts the motion of `action` (an index into the rules' actions) aimed at `ring` from the
  /// current desired pose. kOk, or the reason it cannot start (kNoAction: no ring to aim at, or no
  /// such action; kOutOfWorkspace: its goal is outside).
  /// grasp_failures: how many grasps of `ring` closed on nothing so far: a grasp takes the next
  /// usable grasp candidate (the first when 0); kRingOutOfReach when the ring has candidates but
  /// the robot-side check passed none.
  Status enter(ActionId action, int8_t ring, const WorldModel& world, const ObstacleField* field,
               int32_t grasp_failures = 0) noexcept;
  /// While approaching a ring: moves the goal when perception shows the ring moved.
  /// kOutOfWorkspace when it moved out of the workspace.
  Status follow_target(const WorldModel& world) noexcept;
  /// Advances the motion by dt_ns of time. setpoint: the pose the robot was last sent (the
  /// fingers' heading is checked on it); measured: the robot's measured TCP pose (arrival; a DMP's
  /// clock slows while it or the set-point trails the DMP, in position or orientation).
  Status advance(int64_t dt_ns, int64_t now_ns, const Pose& setpoint, const Pose& measured, const WorldModel& world,
                 const ObstacleField* field) noexcept;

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
  int32_t corrections() const noexcept { return corrections_; }
  /// The grasp point minus the ring's centre, as seen before the fingers came close, m.
  const Vec3& grasp_offset() const noexcept { return grasp_offset_; }
  /// When the fingers last began to let a ring go (kOpen of a place motion), ns.
  int64_t release_time() const noexcept { return release_ns_; }
  /// The ring it let go then (-1: none yet).
  int8_t released_ring() const noexcept { return released_ring_; }
  /// Whether the fingers had lifted that ring (it was carried) or only closed on it and missed.
  bool released_lifted() const noexcept { return released_lifted_; }
  /// Moves the tool, fingers as they are, straight (the zero-forcing DMP, around the pegs) to a
  /// place the camera may see past it, keeping the action and its ring: the controller's look
  /// aside while it waits for a ring or a peg perception has not found (the hand may hide it).
  /// The motion ends in kHold; the next enter() ends the look.
  /// It starts, like every move of the executor, with a climb straight up when it would leave from
  /// below the top of a peg it passes (see start_clear()).
  Status look_from(const Vec3& position, const WorldModel& world, const ObstacleField* field) noexcept;
  bool looking() const noexcept { return looking_; }
  /// Whether the ring was let go where it threads onto its peg: centred over it by the release
  /// point (the peg's calibration and the grasp offset), and no fresh percept while settling showed
  /// it further off the axis than a threaded ring can be.
  bool release_confirmed() const noexcept { return release_confirmed_; }
  /// Pegs whose potential surface a DMP stage touched since the last call (and clears it).
  uint32_t take_clamped_mask() noexcept {
    const uint32_t m = clamped_mask_;
    clamped_mask_ = 0;
    return m;
  }

 private:
  Status start_dmp(DmpRollout* rollout, const Vec3& goal, double tau, const ObstacleField* field) noexcept;
  Status start_carry(const ObstacleField* field) noexcept;  ///< the place motion's DMP, to above release_
  // start_dmp(), but first straight up (kLift) to clear_height() when the move would leave from
  // below it: a DMP's potentials bend a path around a peg, but a move that starts low beside a peg
  // (after a missed grasp, a look aside from the table) swept the open fingers into its top.
  Status start_clear(DmpRollout* rollout, const Vec3& goal, double tau, const WorldModel& world,
                     const ObstacleField* field) noexcept;
  // The lowest height a move from `from` to `to` may cross at: top_margin over the top of every
  // peg the hand could touch on the way (within its reach of the segment, in the plane); -inf: none.
  double clear_height(const WorldModel& world, const Vec3& from, const Vec3& to) const noexcept;
  // How far from a point the hand can reach in the plane (its span and clearance; the fingers' radius without a hand model), m.
  double hand_reach() const noexcept;
  DmpRollout* gesture_rollout() noexcept;  ///< the current action's gesture (or the straight one)
  double gesture_duration() const noexcept;  ///< its mean duration, s
  Status step_dmp(int64_t& left_ns, const ObstacleField* field) noexcept;
  bool straight(double dt) noexcept;  ///< moves the desired position toward goal_; true on it
  // A DMP step stays above its floor and inside the workspace; before: the desired position before it.
  void keep_in_bounds(const Vec3& before) noexcept;
  bool aimed(const Pose& setpoint) const noexcept;
  bool arrived(const Vec3& measured) const noexcept;
  // The next phase on arriving; kRingOutOfReach when no grasp candidate is left to re-aim at.
  Status arrive(int64_t now_ns, const WorldModel& world) noexcept;
  // Over to the first candidate the robot-side check passed, at no lower height (arrive()).
  bool reaim(const WorldModel& w) noexcept;
  static bool has_reachable(const WorldModel& w, int ring) noexcept;  ///< a candidate the check passed
  // The grasp point the pre-grasp is set over: the fingers aimed at it, its offset from the ring.
  void take_grasp(const WorldModel& w, const Vec3& grasp) noexcept;
  /// Sets target_refused_ when the percept at hand has the check refuse a candidate at grasp_target_
  /// (within kSamePoint) and in its direction around the ring (within kSameDirection of target_angle_).
  void note_refusal(const WorldModel& w) noexcept;
  bool at_target(const GraspCandidate& c) const noexcept;  ///< within kSamePoint of grasp_target_ (in the plane)
  Vec3 grasp_goal(const WorldModel& world, int ring) const noexcept;
  Vec3 pregrasp_goal(const WorldModel& world, const Vec3& grasp) const noexcept;
  Vec3 release_goal(const WorldModel& world, int ring) const noexcept;
  void aim_at_ring(const WorldModel& world, int ring) noexcept;
  Status select_candidate(const WorldModel& world, int ring, int32_t failures) noexcept;
  bool grasp_inside(const GraspCandidate& c) const noexcept;  ///< its grasp goal inside the workspace
  const GraspCandidate* matched_candidate(const WorldModel& world, int ring) const noexcept;
  Vec3 grasp_point(const WorldModel& world, int ring) const noexcept;
  double choose_heading(double axis_heading, const Vec3& target) const noexcept;
  Quat wrist_way(const Vec3& from, const Quat& from_q, const Vec3& to, const Quat& to_q) const noexcept;

  const ControllerConfig* config_ = nullptr;
  std::array<DmpRollout, kMaxGestures> gestures_;
  DmpRollout straight_;
  DmpRollout* active_ = nullptr;
  // The move start_clear() begins after its climb (kLift); null: none (a place motion's lift: the carry).
  DmpRollout* pending_ = nullptr;
  Vec3 pending_goal_ = Vec3::Zero();
  double pending_tau_ = 0.0;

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
  // ... and its orientation, slerped; the orientation it turns to; the set-point's orientation at
  // the last advance (where a new motion's orientation starts).
  Quat dmp_prev_q_ = Quat::Identity(), dmp_next_q_ = Quat::Identity(), dmp_target_q_ = Quat::Identity();
  /// The orientation the motion ends at (dmp_target_q_ is it, or a heading on the way to it the
  /// DMP turns to when the turn is longer than it takes: wrist_way), and where the DMP began.
  Quat dmp_final_q_ = Quat::Identity(), dmp_start_q_ = Quat::Identity();
  Quat setpoint_q_ = Quat::Identity();
  bool dmp_done_ = false;
  Vec3 grasp_offset_ = Vec3::Zero();  ///< grasp point minus ring centre, seen from afar
  Vec3 grasp_target_ = Vec3::Zero();  ///< the grasp point the pre-grasp was set over (with grasp_offset_)
  double target_angle_ = 0.0;         ///< its planar angle around the ring centre it was taken from
  /// A percept since grasp_target_ was set had the robot-side check refuse a candidate at that
  /// point (within kSamePoint): the descent does not go there, whatever later percepts say.
  bool target_refused_ = false;
  bool use_candidate_ = false;        ///< the grasp point is one of perception's candidates
  double candidate_angle_ = 0.0;      ///< ... the one at this planar angle around the ring centre
  Vec3 release_ = Vec3::Zero();
  int64_t settle_start_ns_ = 0;
  int64_t release_ns_ = 0;
  int8_t released_ring_ = -1;
  bool released_lifted_ = false;
  bool looking_ = false;  ///< the motion is a look aside (look_from), not the action's own
  bool release_confirmed_ = false;
  int64_t now_ns_ = 0;  ///< the clock at the last advance (a release entered between ticks takes it)
  int32_t corrections_ = 0;
  int32_t samples_ = 0;            ///< fresh percepts of the ring seen while settling
  int64_t sample_time_ = -1;       ///< scene time of the last one
  Vec3 sample_error_ = Vec3::Zero();  ///< its error (ring centre minus peg axis)
  uint32_t clamped_mask_ = 0;
};

}  // namespace surgauto::core
