#pragma once
// What configure() takes: the task's learned gestures, the compiled rules (with its actions), the fact thresholds (both
// from the ontology) and the settings, grouped by the part of the controller that reads them.
// Every setting is listed once in visit_settings(), which the session writer, the reader and the
// tests walk: a session records every setting that reaches the core, so a changed default shows
// up as a changed session header, never as silently different outputs.
//
// Constants nobody varies are not settings; they are named here:
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/dmp_model.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/rule_table.hpp"
#include "surgauto/core/superquadric.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/core/time.hpp"
#include "surgauto/core/types.hpp"

namespace surgauto::core {

/// The DMP integration step: the paper's 10 ms. The set-point between two DMP samples is
/// interpolated at the control rate (README, "Why 10 ms DMP steps").
inline constexpr int64_t kDmpStepNs = 10 * kNsPerMs;
/// A DMP that has not converged after this many times its time scale is stopped (kStepLimit).
inline constexpr double kDmpMaxDurationFactor = 6.0;

/// The motions of the actions.
struct MotionSettings {
  Vec3 start_position{0.40, 0.0, 0.30};  ///< the standard location above the board, m
  double start_heading = 3.141592653589793;  ///< finger heading at the start location, rad
  double start_tau = 1.5;                ///< s: the to_start and finish motions (a straight, zero-forcing DMP)
  double grasp_tau = 0.0;                ///< s: DMP time scale of a grasp motion (0: its gesture's mean duration)
  double carry_tau = 0.0;                ///< s: likewise for a place motion (carrying the object)
  double approach_speed = 0.05;          ///< m/s: straight final approach and descent after a DMP
  double arrive_tolerance = 0.004;       ///< m: the measured TCP this close to a goal counts as arrived
  /// A grasp's descent whose set-point reached its goal while the measured tool stays farther than
  /// arrive_tolerance from it this long is blocked: the fingers close there (PhaseEvent::kBlocked).
  int64_t blocked_timeout_ns = kNsPerS;
  /// Letting a ring go (a place's kOpen, a release's kRetreat), the tool backs up only once the
  /// measured gripper width reads open (the ontology's OpenGripper width), or this long after the
  /// fingers began to open: backing up while they still pinch the tube lifts the ring off its peg (a
  /// real gripper takes about half a second to open; the physics world showed it, docs/controller.md).
  int64_t open_timeout_ns = 2 * kNsPerS;
  /// A grasp's close whose fingers still read open (the ontology's OpenGripper width) this long
  /// after they began to close has stalled: the pads stand on something (a tube's top, a ring moved
  /// under them) instead of closing across the tube. The tool backs up retreat_height with the
  /// fingers still closing (PhaseEvent::kCloseStalled), so that they close on nothing and the rules
  /// judge a failed grasp (tried again at most maxGraspAttempts times). A close across a tube takes
  /// about 0.6 s from 4.5 cm at the physics world's finger speed.
  int64_t close_timeout_ns = 1500 * kNsPerMs;
  /// Re-aims (GraspTarget::on_arrival: over to another candidate the check passed) one grasp may
  /// make before it stops with kGraspTargetUnsteady: the check's verdicts, redrawn as the hand
  /// hides part of the ring or its neighbour, can move a target back and forth for ever.
  int32_t max_reaims = 4;
  double aim_tolerance = 0.01;           ///< rad: the set-point orientation this close to its target counts as aimed
  double pregrasp_height = 0.03;         ///< m: a grasp motion's DMP ends this far above the grasp point
  double prerelease_height = 0.05;       ///< m: a place motion's DMP ends this far above the release point
  double release_clearance = 0.015;      ///< m: the ring's bottom this far above its peg's top at release
  double min_grasp_height = 0.008;       ///< m: grasp points are kept at least this far above the table
  double retreat_height = 0.06;          ///< m: a release motion backs the tool straight up this far (off the ring, out of the camera's way)
  double lift_height = 0.03;             ///< m: a place motion lifts the ring straight up this far before its DMP (0: none)
  /// m: where the tool looks from when a ring or peg the rules need stays unseen (the hand may hide
  /// it): start_position + (x, +y, z), then + (x, -y, z); a wait of ring_not_found_ns at each.
  /// Zero: no looking aside (the stop comes after the first wait).
  Vec3 view_offset{-0.10, 0.25, 0.10};
  /// rad: the heading of the fingers' closing axis, less the azimuth of the tool seen from the base,
  /// at which the wrist's last joint is at the middle of its range (the arm unturned: elbow over the
  /// shoulder-wrist plane). Of the two equivalent finger headings (the fingers are symmetric) the one
  /// within a quarter turn of (azimuth + this) is chosen, and a DMP's turn keeps away from the half
  /// turn opposite it (MotionPlan::wrist_way), so the wrist stays near the middle of its range
  /// whatever the direction of the target. The Panda: 5 pi / 4, the heading at joint 7 = 0 (its hand
  /// is mounted -pi/4 about the flange; the ready pose, joint 7 at pi/4, closes along -y: pi). It was
  /// pi, the ready pose's heading, until Monte Carlo seed 24122031 episode 355: the wrist's "middle"
  /// then lay at joint 7 = pi/4, a turn the model gave room for ran joint 7 into its limit at 2.9,
  /// the arm twisted its elbow to finish the turn and the IK's far answers after it took 17 s
  /// (RobotKinematics.TheHeadingReferenceIsTheWristsMiddle derives it from the published DH table).
  double heading_reference = 3.9269908169872414;
  /// m: a push (ActionMotion::kPush) drags the closed fingers this far across the table inside the
  /// ring's hole, from its side away from what is in the way (MotionPlan::plan_push): the ring moves
  /// about this far less the gap between the fingers and its tube.
  double push_distance = 0.05;
  /// m: along a push the hand (its capsule, obstacles.hand_radius around the closing axis) keeps this
  /// far beyond its radius from a peg's axis that stands above the hand's bottom, and the pushed ring
  /// ends this far from every peg's axis and every other ring beyond their radii (the peg's own
  /// radius is part of it).
  double push_clearance = 0.008;
  /// m: the closed fingers in the plane, half of each side: across the closing axis (the finger's
  /// width; the Panda's: 2 cm) and along it (two fingers' thickness; the Panda's: 2 x 12 mm). A push
  /// puts them into the ring's hole, which must hold them.
  double finger_half_width = 0.01;
  double finger_half_depth = 0.012;
};

/// The pegs as obstacles of the DMPs. Their radius while an action runs is the action's
/// (ActionSpec::obstacle_radius, from the ontology; the paper: 3 cm while moving to grasp, 8 cm
/// while carrying).
struct ObstacleSettings {
  /// m: the pegs' radius for the fingers (the TCP) while they hold a ring (the ring's rim is a
  /// point of its own then), and the reach of a peg over a grasp point without hand points
  double finger_radius = 0.03;
  double peg_height = 0.08;    ///< m: the peg stands from its top down to top - height
  double top_margin = 0.02;    ///< m: the potential reaches this far above a peg's top
  /// The potentials act on the hand too, not only on the tool centre point: two points at
  /// hand_height above the TCP, hand_half_span to either side along the closing axis, the hand
  /// hand_radius thick around them (the Panda hand's capsule); for them a peg has the radius
  /// hand_clearance (hand and peg radii: where they touch) whatever the action, which is also what
  /// the reach checks give a grasp beside a peg (MotionPlan::hand_reach, the camera's candidates).
  /// 0 hand_radius: the TCP alone.
  double hand_half_span = 0.05;
  double hand_height = 0.063;
  double hand_radius = 0.04;
  double hand_clearance = 0.046;
  /// m: the moving hand's potentials give a peg this much more than hand_clearance: the arm, a
  /// dynamic body, runs past its set-point where the set-point turns (3.7 mm measured beside a peg,
  /// docs/robustness.md). Only the potentials: a grasp beside a peg may still use hand_clearance.
  double hand_margin = 0.006;
  double hand_gain = 0.3;  ///< the hand's forces count this much (a grasp pose next to a peg stays reachable)
  double peg_clearance = 0.012;  ///< m: a carried ring's rim is kept this far from a peg's axis (peg radius and margin)
  PotentialParams potential{};
};

/// How percepts are fused and trusted.
struct PerceptionSettings {
  int64_t max_percept_age_ns = 300 * kNsPerMs;  ///< older: hold position until a fresh one (5 Hz full perception)
  double on_peg_radius = 0.012;          ///< m: at release, the ring centre this close to the peg axis threads it (a ring at rest: task.ring_major_radius)
  double goal_update_distance = 0.003;   ///< m: move the goal when the ring moved more than this
  double max_goal_jump = 0.10;           ///< m: larger apparent moves are perception errors: ignored
  double freeze_distance = 0.06;         ///< m: closer to the grasp point than this the goal stays
  int64_t ring_not_found_ns = 1000 * kNsPerMs;  ///< the rules want a ring not yet seen this long: stop
};

/// Placing a ring on its peg: settle, check with a fresh percept, correct, release.
struct PlacementSettings {
  int64_t settle_ns = 60 * kNsPerMs;          ///< wait this long after arriving before checking
  double settle_tolerance = 0.003;            ///< m: ring centre this close to the peg axis: release
  double max_correction = 0.01;               ///< m: larger errors are not corrected (no slip in the fingers is that large)
  int32_t max_corrections = 3;                ///< small corrections before releasing anyway
  int64_t settle_timeout_ns = 800 * kNsPerMs; ///< release anyway when no fresh percepts settle it
};

/// The safety envelope: workspace, set-point limits (a hold brakes within them), control period.
struct LimitSettings {
  Vec3 workspace_min{0.20, -0.40, -0.005};  ///< m: goals (ring grasp points, release points) inside
  Vec3 workspace_max{0.80, 0.40, 0.50};
  double setpoint_margin = 0.05;            ///< m: the set-point may leave the box by this much (not below it)
  double table_height = 0.0;                ///< m
  double max_speed = 0.5;                   ///< m/s: set-point speed
  double max_acceleration = 4.0;            ///< m/s^2
  double max_jerk = 400.0;                  ///< m/s^3
  double max_angular_speed = 1.5;           ///< rad/s
  double max_angular_acceleration = 10.0;   ///< rad/s^2
  double max_angular_jerk = 1000.0;         ///< rad/s^3
  double max_lag = 0.05;                    ///< m: a DMP this far ahead of the limited set-point stops the motion
  /// m: phase stopping on the robot. While the measured tool trails the set-point by more than
  /// robot_lag_slow, the gesture's clock slows (linearly), and it stops at robot_lag_stop: the
  /// arm's own path, off the set-point's while it trails, stays near the one the potentials shaped.
  double robot_lag_slow = 0.02;
  double robot_lag_stop = 0.05;
  /// The longest tick accepted: a longer gap since the last tick (many missed cycles) is invalid
  /// input and stops the motion.
  int64_t max_period_ns = 20 * kNsPerMs;
};

/// Per-ring defaults: ring i of colour i (the first four: red .. yellow; kColourNone beyond), the
/// sequence 0, 1, ..., and the training rings' major radius. Only the first ring_count entries are read.
inline constexpr std::array<int32_t, kMaxRings> default_ring_colours() noexcept {
  std::array<int32_t, kMaxRings> a{};
  for (int i = 0; i < kMaxRings; ++i) a[static_cast<std::size_t>(i)] = i <= kColourYellow ? i : kColourNone;
  return a;
}
inline constexpr std::array<int32_t, kMaxRings> default_sequence() noexcept {
  std::array<int32_t, kMaxRings> a{};
  for (int i = 0; i < kMaxRings; ++i) a[static_cast<std::size_t>(i)] = i;
  return a;
}
inline constexpr std::array<double, kMaxRings> default_major_radii() noexcept {
  std::array<double, kMaxRings> a{};
  for (auto& r : a) r = 0.03;
  return a;
}

inline constexpr std::array<std::array<int32_t, kMaxRings>, kMaxStages - 1> default_later_peg_colours() noexcept {
  std::array<std::array<int32_t, kMaxRings>, kMaxStages - 1> a{};
  for (auto& stage : a) stage = default_ring_colours();
  return a;
}

/// The task's objects: ring index i is the ring of colour ring_colour[i], placed on peg
/// rules.ring_peg[i], the peg perception reports by the colour peg_colour[i] (both from the
/// ontology: the ring's and its target peg's hasColor; a ring need not go to the peg of its colour).
struct TaskSettings {
  int32_t ring_count = 3;
  std::array<int32_t, kMaxRings> ring_colour = default_ring_colours();
  std::array<int32_t, kMaxRings> peg_colour = default_ring_colours();
  /// Stages (the ontology's data:target_peg, data:target_peg:2, ...): every ring is placed on its
  /// peg of stage 0 (peg_colour), then, once every ring was seen there, on its peg of stage 1
  /// (later_peg_colour[0]), and so on up to stage_count - 1; the task ends in the last stage.
  int32_t stage_count = 1;
  std::array<std::array<int32_t, kMaxRings>, kMaxStages - 1> later_peg_colour = default_later_peg_colours();
  /// The colour of ring `ring`'s peg in stage `stage` (0 .. kMaxStages - 1).
  int32_t peg_colour_in(int stage, int ring) const noexcept {
    const auto r = static_cast<std::size_t>(ring);
    return stage <= 0 ? peg_colour[r] : later_peg_colour[static_cast<std::size_t>(stage - 1)][r];
  }
  /// The order to place the rings (ring indices). sequence_from_percept: take the order from the
  /// first percept that shows every ring instead (left to right as the robot sees them, +y first).
  std::array<int32_t, kMaxRings> sequence = default_sequence();
  bool sequence_from_percept = false;
  double ring_minor_radius = 0.006;   ///< m: tube radius of the rings (the fingers hold the tube's centre)
  /// m: each ring's major radius (centre of the tube's circle). A ring is on its peg when its centre
  /// is within this of the peg's axis (and below its top): the middle of the band no flat ring can
  /// be in (threaded: within R - r - peg radius; beside the peg: beyond R + r + peg radius).
  std::array<double, kMaxRings> ring_major_radius = default_major_radii();
  /// m: what "open the gripper" opens the fingers to, before a grasp and to let a ring go. The
  /// finger inside the ring's hole must clear the far side of the tube: half the opening plus the
  /// finger's thickness (12 mm on the Panda) below 2R - r. 8 cm put the inner finger onto the far
  /// tube of rings under R 3 cm in the physics world (tilted, lost, or carried off on the finger);
  /// 4.5 cm clears R 2.5 cm and leaves 1.6 cm beside a 13 mm tube on each side. At least the
  /// ontology's OpenGripper width.
  double gripper_open_width = 0.045;
  /// A safe stop (kNoProgress) when no action or look aside began for this long: whatever holds
  /// the task up, it ends in a stop with the reason, never in an endless wait.
  int64_t stall_timeout_ns = 20 * kNsPerS;
};

struct ControllerSettings {
  /// The nominal control period, ns (250 Hz - 4 kHz). step() advances by the period each tick
  /// gives; this one bounds what a tick may give (LimitSettings::max_period_ns).
  int64_t control_period_ns = kNsPerMs;
  MotionSettings motion{};
  ObstacleSettings obstacles{};
  PerceptionSettings perception{};
  PlacementSettings placement{};
  LimitSettings limits{};
  TaskSettings task{};
};

struct ControllerConfig {
  /// The task's learned gestures, by index (ActionSpec::gesture; the ontology's data:gesture names).
  std::array<DmpModel, kMaxGestures> gestures{};
  int32_t gesture_count = 0;
  RuleTable rules;     ///< compiled from the ontology (adapters/knowledge), with the task's actions
  FactThresholds thresholds{};  ///< from the ontology's datatype restrictions
  ControllerSettings settings{};
};

/// Calls v(name, field) for every setting, in a fixed order, with a stable dotted name. Fields are
/// double, int32_t, int64_t, bool, an int32_t-based enum, Vec3 or std::array<int32_t, kMaxRings>. S is ControllerSettings
/// or const ControllerSettings. Adding a setting means adding one line here.
template <class S, class V>
void visit_settings(S& s, V&& v) {
  v("control_period_ns", s.control_period_ns);
  v("motion.start_position", s.motion.start_position);
  v("motion.start_heading", s.motion.start_heading);
  v("motion.start_tau", s.motion.start_tau);
  v("motion.grasp_tau", s.motion.grasp_tau);
  v("motion.carry_tau", s.motion.carry_tau);
  v("motion.approach_speed", s.motion.approach_speed);
  v("motion.arrive_tolerance", s.motion.arrive_tolerance);
  v("motion.blocked_timeout_ns", s.motion.blocked_timeout_ns);
  v("motion.open_timeout_ns", s.motion.open_timeout_ns);
  v("motion.close_timeout_ns", s.motion.close_timeout_ns);
  v("motion.max_reaims", s.motion.max_reaims);
  v("motion.aim_tolerance", s.motion.aim_tolerance);
  v("motion.pregrasp_height", s.motion.pregrasp_height);
  v("motion.prerelease_height", s.motion.prerelease_height);
  v("motion.release_clearance", s.motion.release_clearance);
  v("motion.min_grasp_height", s.motion.min_grasp_height);
  v("motion.retreat_height", s.motion.retreat_height);
  v("motion.lift_height", s.motion.lift_height);
  v("motion.view_offset", s.motion.view_offset);
  v("motion.heading_reference", s.motion.heading_reference);
  v("motion.push_distance", s.motion.push_distance);
  v("motion.push_clearance", s.motion.push_clearance);
  v("motion.finger_half_width", s.motion.finger_half_width);
  v("motion.finger_half_depth", s.motion.finger_half_depth);
  v("obstacles.finger_radius", s.obstacles.finger_radius);
  v("obstacles.peg_height", s.obstacles.peg_height);
  v("obstacles.top_margin", s.obstacles.top_margin);
  v("obstacles.hand_half_span", s.obstacles.hand_half_span);
  v("obstacles.hand_height", s.obstacles.hand_height);
  v("obstacles.hand_radius", s.obstacles.hand_radius);
  v("obstacles.hand_clearance", s.obstacles.hand_clearance);
  v("obstacles.hand_margin", s.obstacles.hand_margin);
  v("obstacles.hand_gain", s.obstacles.hand_gain);
  v("obstacles.peg_clearance", s.obstacles.peg_clearance);
  v("obstacles.potential.kind", s.obstacles.potential.kind);
  v("obstacles.potential.gain", s.obstacles.potential.gain);
  v("obstacles.potential.eta", s.obstacles.potential.eta);
  v("obstacles.potential.lambda", s.obstacles.potential.lambda);
  v("obstacles.potential.beta", s.obstacles.potential.beta);
  v("obstacles.potential.c_min", s.obstacles.potential.c_min);
  v("obstacles.potential.max_force", s.obstacles.potential.max_force);
  v("perception.max_percept_age_ns", s.perception.max_percept_age_ns);
  v("perception.on_peg_radius", s.perception.on_peg_radius);
  v("perception.goal_update_distance", s.perception.goal_update_distance);
  v("perception.max_goal_jump", s.perception.max_goal_jump);
  v("perception.freeze_distance", s.perception.freeze_distance);
  v("perception.ring_not_found_ns", s.perception.ring_not_found_ns);
  v("placement.settle_ns", s.placement.settle_ns);
  v("placement.settle_tolerance", s.placement.settle_tolerance);
  v("placement.max_correction", s.placement.max_correction);
  v("placement.max_corrections", s.placement.max_corrections);
  v("placement.settle_timeout_ns", s.placement.settle_timeout_ns);
  v("limits.workspace_min", s.limits.workspace_min);
  v("limits.workspace_max", s.limits.workspace_max);
  v("limits.setpoint_margin", s.limits.setpoint_margin);
  v("limits.table_height", s.limits.table_height);
  v("limits.max_speed", s.limits.max_speed);
  v("limits.max_acceleration", s.limits.max_acceleration);
  v("limits.max_jerk", s.limits.max_jerk);
  v("limits.max_angular_speed", s.limits.max_angular_speed);
  v("limits.max_angular_acceleration", s.limits.max_angular_acceleration);
  v("limits.max_angular_jerk", s.limits.max_angular_jerk);
  v("limits.max_lag", s.limits.max_lag);
  v("limits.robot_lag_slow", s.limits.robot_lag_slow);
  v("limits.robot_lag_stop", s.limits.robot_lag_stop);
  v("limits.max_period_ns", s.limits.max_period_ns);
  v("task.ring_count", s.task.ring_count);
  v("task.ring_colour", s.task.ring_colour);
  v("task.peg_colour", s.task.peg_colour);
  v("task.stage_count", s.task.stage_count);
  v("task.peg_colour_stage2", s.task.later_peg_colour[0]);
  v("task.peg_colour_stage3", s.task.later_peg_colour[1]);
  v("task.peg_colour_stage4", s.task.later_peg_colour[2]);
  v("task.sequence", s.task.sequence);
  v("task.sequence_from_percept", s.task.sequence_from_percept);
  v("task.ring_minor_radius", s.task.ring_minor_radius);
  v("task.ring_major_radius", s.task.ring_major_radius);
  v("task.gripper_open_width", s.task.gripper_open_width);
  v("task.stall_timeout_ns", s.task.stall_timeout_ns);
}

/// Which setting is wrong, for configure(): the first setting (in visit_settings order) or part of
/// the configuration that fails its check.
struct ConfigError {
  Status status = Status::kOk;  ///< kOk when the configuration is valid
  const char* field = "";       ///< the setting's dotted name, or "gestures", "rules", ...
  const char* reason = "";      ///< what is expected, e.g. "must be > 0"
};

/// Checks a configuration without configuring anything (Ruckig's validate_input()). Pure.
ConfigError validate(const ControllerConfig& config) noexcept;

}  // namespace surgauto::core
