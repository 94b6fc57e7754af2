#pragma once
// The per-tick controller: the paper's framework in one real-time-safe call.
//
//   Controller::step(input, output)      -- every robot tick (1 kHz), real-time safe:
//     1. validate the inputs (finite robot state and percept, percept age);
//     2. facts from the robot state and the latest percept (rings on pegs, gripper, tracking);
//     3. the rule engine chooses the action and its target ring (the ontology's Rules 1-5);
//     4. the motion of that action: the action's DMP (MoveAndGrasp / CarryAndLeave gesture, or a
//        straight DMP for MoveToStart) started or continued toward a goal taken from the percept
//        (the ring's grasp point; a point above its peg), bent around the pegs by superquadric
//        potentials whose radius depends on the action (3 cm grasping, 8 cm carrying), the goal
//        moved when the ring moves; a short straight approach closes the DMP's 5 % stop
//        tolerance; then the gripper closes (grasp) or opens (release);
//     5. safety: workspace box, set-point speed, stale percept, NaN: a safe hold and a reason.
//
// The DMP is stepped at dmp_period_ms (the paper's 10 ms) one step ahead, and the set-point is
// interpolated linearly between DMP samples at every 1 ms tick (README: "Why 10 ms DMP steps").
// Every number in the output is finite, always. Same inputs, same bytes out.
#include <array>
#include <cstdint>

#include "surgauto/core/dmp_rollout.hpp"
#include "surgauto/core/obstacle_field.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/robot_state.hpp"
#include "surgauto/core/rules.hpp"

namespace surgauto::core {

struct ControllerConfig {
  DmpModel grasp_dmp;  ///< the MoveAndGrasp gesture
  DmpModel carry_dmp;  ///< the CarryAndLeave gesture
  RuleTable rules;     ///< compiled from the ontology (adapters/knowledge)
  FactThresholds thresholds{};
  PotentialParams potential{};

  Vec3 start_position{0.40, 0.0, 0.30};  ///< the standard location above the board, m
  double dmp_dt = 0.01;                  ///< DMP integration step, s (paper: 10 ms)
  int32_t dmp_period_ms = 10;            ///< ticks per DMP step (dmp_dt in ms)
  double grasp_tau = 0.0;                ///< DMP time scale, s (0: the gesture's mean duration)
  double carry_tau = 0.0;
  double start_tau = 1.5;                ///< MoveToStart (a straight, zero-forcing DMP)
  double approach_speed = 0.05;          ///< m/s: straight final approach after the DMP stops
  double arrive_tolerance = 0.004;       ///< m: the measured TCP this close to a goal counts as arrived
  double pregrasp_height = 0.03;         ///< m: MoveAndGrasp's DMP ends this far above the grasp point; the
                                         ///< fingers then descend straight down onto the tube

  // Obstacles: pegs as cylinder-like superquadrics around the calibrated peg axes.
  double grasp_radius = 0.03;  ///< potential radius while moving to grasp (paper: 3 cm)
  double carry_radius = 0.08;  ///< potential radius while carrying (paper: 8 cm)
  double peg_height = 0.08;    ///< m; the peg stands from its top down to top - height
  double potential_top_margin = 0.02;  ///< the potential reaches this far above a peg's top

  // Where to release: the ring's bottom this far above its peg's top, centred on the peg.
  double release_clearance = 0.015;
  double ring_minor_radius = 0.006;      ///< tube radius of the rings, m
  double on_peg_radius = 0.012;          ///< ring centre this close to the peg axis: on the peg
  double goal_update_distance = 0.003;   ///< move the goal when the ring moved more than this
  double max_goal_jump = 0.10;           ///< larger apparent moves are perception errors: ignored
  double freeze_distance = 0.06;         ///< m: closer to the grasp point than this the goal stays
  double yaw_rate = 1.5;                 ///< rad/s: turning the fingers across the ring's tube
  double settle_ms = 60;                 ///< wait this long after arriving before checking the ring
  double settle_tolerance = 0.003;       ///< m: ring centre this close to the peg axis: release
  int32_t max_corrections = 3;           ///< small corrections before releasing anyway
  int64_t settle_timeout_ms = 400;       ///< release anyway when no percept shows the ring

  double gripper_open_width = 0.08;      ///< m
  // Safety.
  Vec3 workspace_min{0.20, -0.40, -0.005};
  Vec3 workspace_max{0.80, 0.40, 0.50};
  int64_t max_percept_age_ms = 300;      ///< older than this: hold position (full perception runs at 5 Hz)
  double max_speed = 0.5;                ///< m/s: the set-point never moves faster (rate limit)
  double max_lag = 0.05;                 ///< m: a DMP this far ahead of the rate-limited set-point stops the motion
  double setpoint_margin = 0.05;         ///< m: the set-point may leave the ring workspace by this much (not below it)
  double table_height = 0.0;             ///< m: grasp points are kept at least min_grasp_height above it
  double min_grasp_height = 0.008;       ///< m: the fingers' tips (5 mm below the TCP) stay 3 mm clear of the table
  double prerelease_height = 0.05;       ///< m: CarryAndLeave's DMP ends this far above the release point

  // The rings of the task: ring index i is the ring of colour ring_colour[i].
  int32_t ring_count = 3;
  std::array<int32_t, kMaxRings> ring_colour{kColourRed, kColourGreen, kColourBlue, kColourYellow};
  /// The order to place the rings (ring indices). sequence_from_percept: take the order from the
  /// first percept that shows every ring instead (left to right as the robot sees them, +y first).
  std::array<int8_t, kMaxRings> sequence{0, 1, 2, 3};
  bool sequence_from_percept = false;
};

/// What the core is given each tick.
struct ControllerInput {
  int64_t tick = 0;   ///< integer time, ms (the time base)
  RobotState robot;   ///< measured this tick; the controller reads tcp_position, gripper_width,
                      ///< gripper_grasped (joints are the robot adapter's business)
  Percept percept;    ///< the latest percept (its time_ms says how old it is)
};

enum class MotionPhase : int8_t {
  kIdle = 0,      ///< nothing commanded yet
  kDmp = 1,       ///< following the action's DMP
  kApproach = 2,  ///< straight final approach to the exact goal
  kGripper = 3,   ///< at the goal, gripper closing or opening
  kHold = 4,      ///< holding position (Drop, End, or a safe stop)
  kSettle = 5,    ///< carrying: arrived, checking with a fresh percept that the ring is centred over its peg
};

/// What the core returns each tick.
struct ControllerOutput {
  int64_t tick = 0;
  Status status = Status::kNotConfigured;  ///< kOk, kTaskDone, kStalePercept (holding), or an error
  TaskAction action = TaskAction::kMoveToStart;
  int8_t target_ring = -1;
  int8_t target_peg = -1;
  MotionPhase phase = MotionPhase::kIdle;
  Vec3 setpoint = Vec3::Zero();  ///< tool centre point, base frame, m (tool z down)
  /// Heading of the fingers' closing axis, rad: the axis is (-sin yaw, cos yaw, 0) (yaw 0: base +y).
  double yaw = 0.0;
  GripperAction gripper = GripperAction::kNone;  ///< the desired gripper state, every tick
  double gripper_width = 0.08;
  int32_t track_colour = kColourNone;  ///< colour the camera should track (the carried ring)
  int16_t decided_by = -1;             ///< rule that changed the action this tick, -1: none
  int8_t fired_count = 0;
  std::array<uint8_t, kMaxRules> fired{};
  uint32_t clamped_mask = 0;           ///< pegs whose potential surface the DMP touched
  bool action_changed = false;
};

class Controller {
 public:
  /// Set-up (allocates): copies the configuration, configures the rule engine and the three
  /// DMP rollouts (SUNDIALS memory), then reset().
  Status configure(const ControllerConfig& config);
  /// Back to the initial state (MoveToStart, nothing perceived). Real-time safe.
  void reset() noexcept;
  /// One tick. Real-time safe: no allocation, no I/O, no throw; output always finite.
  Status step(const ControllerInput& in, ControllerOutput& out) noexcept;

  const ControllerConfig& config() const noexcept { return config_; }
  const ObstacleField& obstacles() const noexcept { return field_; }
  bool pegs_calibrated() const noexcept { return pegs_calibrated_; }
  const Vec3& peg_top(int ring) const noexcept { return peg_top_[ring]; }
  const Vec3& motion_goal() const noexcept { return goal_; }
  /// The DMP start of the current motion (for pictures).
  const Vec3& motion_start() const noexcept { return motion_start_; }

 private:
  Status ingest_percept(const ControllerInput& in) noexcept;
  void enter(TaskAction action, int8_t ring, const Vec3& from) noexcept;
  Status start_motion(DmpRollout* rollout, const Vec3& from, const Vec3& goal, double tau) noexcept;
  Vec3 grasp_goal(int ring) const noexcept;
  Vec3 carry_goal(int ring) const noexcept;
  void advance_motion(int64_t tick, const Vec3& tcp) noexcept;
  void aim_fingers(int ring) noexcept;
  void hold(ControllerOutput& out, Status why) noexcept;

  ControllerConfig config_{};
  bool configured_ = false;
  RuleEngine engine_;
  DmpRollout grasp_, carry_, straight_;
  ObstacleField field_;

  // Task state.
  TaskAction action_ = TaskAction::kMoveToStart;
  int8_t target_ring_ = -1;
  MotionPhase phase_ = MotionPhase::kIdle;
  DmpRollout* active_ = nullptr;
  Vec3 setpoint_ = Vec3::Zero(), dmp_prev_ = Vec3::Zero(), dmp_next_ = Vec3::Zero();
  Vec3 goal_ = Vec3::Zero(), motion_start_ = Vec3::Zero();
  int32_t period_tick_ = 0;
  bool dmp_done_ = false;
  GripperAction gripper_ = GripperAction::kOpen;
  double yaw_ = 0.0, yaw_target_ = 0.0;
  int64_t settle_start_ = 0;
  int32_t corrections_ = 0;
  int64_t unseen_since_ = -1;  ///< tick since the rules want a ring perception has not found
  bool descending_ = false;    ///< the DMP is done, going straight down to the grasp or release point
  Vec3 release_goal_ = Vec3::Zero();
  Vec3 grasp_offset_ = Vec3::Zero();  ///< grasp point minus ring centre, seen from afar
  uint32_t clamped_mask_ = 0;
  Status latched_ = Status::kOk;  ///< a safe stop stays until reset()
  bool started_ = false;

  // What perception has told us.
  bool have_percept_ = false;
  int64_t percept_time_ = 0;
  bool pegs_calibrated_ = false;
  bool sequence_known_ = false;
  std::array<int8_t, kMaxRings> sequence_{};
  std::array<Vec3, kMaxRings> peg_top_{};
  std::array<Vec3, kMaxRings> ring_centre_{};
  std::array<Vec3, kMaxRings> ring_grasp_{};
  std::array<bool, kMaxRings> ring_seen_{};
  std::array<int64_t, kMaxRings> ring_time_{};  ///< percept time the ring was last seen
  std::array<bool, kMaxRings> ring_on_peg_{};
  bool tracking_valid_ = false;
  double last_width_ = 0.0;
  bool have_width_ = false;
};

}  // namespace surgauto::core
