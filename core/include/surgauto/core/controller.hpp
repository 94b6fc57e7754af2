#pragma once
// The per-tick controller: the paper's framework in one real-time-safe call.
//
//   Controller::step(input, output) -- every control tick, any rate from 250 Hz to 4 kHz:
//     1. validate   the tick's period and the measured robot state (finite, in range);
//     2. world      fuse the latest percept (rings, pegs calibrated once, tracking): WorldModel;
//     3. decide     facts from the measurements and the world, the ontology's rules choose the
//                   action and its ring (RuleEngine);
//     4. execute    the action's motion phase by phase: DMP bent around the pegs, straight
//                   approach and descent, gripper, settle and correct (ActionExecutor);
//     5. filter     the set-point follows the desired pose within speed, acceleration and jerk
//                   limits; a safe stop brakes within them (SafetyFilter).
//   Every hold (stale percept, invalid input, a safe stop with its reason) leaves through one
//   exit: the set-point brakes to rest, the gripper keeps its state, the status says why.
//
// Time: step() advances the controller's clock by input.period_ns, the real elapsed time of the
// tick (libfranka's `period`, ros2_control's `period`), so a missed cycle keeps every motion and
// timer on time. The first step() after reset() is time 0 and its output is the measured pose.
// Every number in the output is finite, always. Same inputs, same bytes out.
#include <array>
#include <cstdint>

#include "surgauto/core/action_executor.hpp"
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/obstacle_field.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/core/robot_state.hpp"
#include "surgauto/core/rule_engine.hpp"
#include "surgauto/core/safety_filter.hpp"
#include "surgauto/core/world_model.hpp"

namespace surgauto::core {

/// What the core is given each tick.
struct ControllerInput {
  /// Time since the previous tick, ns (the first tick after reset(): ignored, it is time 0).
  /// 0 .. settings.limits.max_period_ns; outside that the motion stops (kInvalidInput).
  int64_t period_ns = kNsPerMs;
  /// Measured this tick; the controller reads tcp_position, tcp_orientation, gripper_width and
  /// gripper_grasped (joints are the robot adapter's business).
  RobotState robot;
  /// The latest percept, stamped on the controller's clock (time_ns() when it arrived, minus its
  /// age); a new one is noticed by its time.
  Percept percept;
};

/// What the core returns each tick.
struct ControllerOutput {
  int64_t time_ns = 0;                     ///< the controller's clock at this tick
  Status status = Status::kNotConfigured;  ///< kOk, kTaskDone, kStalePercept (holding), or an error (safe stop)
  ActionId action = 0;                     ///< index into the rules' actions (names: the ontology's)
  int8_t target_ring = -1;
  int8_t target_peg = -1;
  MotionPhase phase = MotionPhase::kIdle;
  /// The tool centre point's set-point, base frame: position (m) and orientation (tool z down
  /// while working; the fingers' closing axis, tool y, at the heading the task wants).
  Pose setpoint{};
  Vec3 linear_velocity = Vec3::Zero();   ///< of the set-point, m/s
  Vec3 angular_velocity = Vec3::Zero();  ///< of the set-point, rad/s (base frame)
  GripperAction gripper = GripperAction::kOpen;  ///< the desired gripper state, every tick
  /// kOpen or kClose on the tick a gripper command starts (an edge), kNone otherwise.
  GripperAction gripper_event = GripperAction::kNone;
  double gripper_width = 0.08;           ///< opening for kOpen, m
  int32_t track_colour = kColourNone;    ///< colour the camera should track (the carried ring)
  int16_t decided_by = -1;               ///< rule that changed the action this tick, -1: none
  int8_t fired_count = 0;
  std::array<uint8_t, kMaxRules> fired{};
  uint32_t clamped_mask = 0;             ///< pegs whose potential surface the DMP touched
  bool action_changed = false;
};

class Controller {
 public:
  Controller() = default;
  Controller(const Controller&) = delete;  // parts keep references into the configuration
  Controller& operator=(const Controller&) = delete;

  /// Set-up (allocates): validates and copies the configuration, configures the rule engine and
  /// the DMP rollouts (SUNDIALS memory), then reset(). On failure returns the status and
  /// config_error() says which setting or part and why.
  Status configure(const ControllerConfig& config);
  const ConfigError& config_error() const noexcept { return error_; }
  /// Back to the initial state (the rules' initial action, nothing perceived, clock at 0). Real-time safe.
  void reset() noexcept;
  /// One tick. Real-time safe: no allocation, no I/O, no throw; output always finite.
  Status step(const ControllerInput& in, ControllerOutput& out) noexcept;

  /// The controller's clock: 0 at the first step() after reset(), ns.
  int64_t time_ns() const noexcept { return now_; }
  const ControllerConfig& config() const noexcept { return config_; }
  const ObstacleField& obstacles() const noexcept { return field_; }
  const WorldModel& world() const noexcept { return world_; }
  const ActionExecutor& executor() const noexcept { return exec_; }
  const SafetyFilter& filter() const noexcept { return filter_; }
  bool pegs_calibrated() const noexcept { return world_.pegs_calibrated(); }
  const Vec3& peg_top(int ring) const noexcept { return world_.peg_top(ring); }  ///< in the current stage
  /// The task's stage (0 .. task.stage_count - 1; latched once every ring was seen on its peg of the one before).
  int32_t stage() const noexcept { return world_.stage(); }
  const Vec3& motion_goal() const noexcept { return exec_.goal(); }
  const Vec3& motion_start() const noexcept { return exec_.motion_start(); }
  /// How many times a grasp started for a ring, and how many of those grasps closed on nothing.
  int32_t grasp_attempts(int ring) const noexcept { return grasp_attempts_[static_cast<std::size_t>(ring)]; }
  /// The ring the rules want grasped while perception has not found it recently (or its peg is
  /// unknown), -1 otherwise: what a ring_not_found or peg_not_found stop was waiting for; after a
  /// ring_out_of_reach stop where no push or grasp could begin, that ring.
  int8_t awaited_ring() const noexcept { return awaited_ring_; }
  int32_t grasp_failures(int ring) const noexcept { return grasp_failures_[static_cast<std::size_t>(ring)]; }
  int32_t push_attempts(int ring) const noexcept { return push_attempts_[static_cast<std::size_t>(ring)]; }
  bool ring_out_of_reach(int ring) const noexcept { return out_of_reach_[static_cast<std::size_t>(ring)]; }

 private:
  Status validate(const ControllerInput& in) const noexcept;
  Status decide(const ControllerInput& in, ControllerOutput& out) noexcept;
  Status execute(const ControllerInput& in) noexcept;
  Status filter(double dt) noexcept;
  Status check_done() noexcept;
  Status check_stage() noexcept;
  /// A place unseen: wait, then look aside while the rules choose it; placement_unseen once they
  /// conclude it (or a look cannot begin); a wait that ends in neither starts again.
  Status wait_then_look(int64_t& since) noexcept;
  /// A wait ran out: the rules' decision on the tick's observation with the wait's facts
  /// (wait_expired, awaits_placement, the looks left): a look aside, a conclusion, or nothing.
  Decision after_wait(bool placement) noexcept;
  /// That decision chose a look aside.
  bool chooses_look(const Decision& d) const noexcept { return d.status == Status::kOk && motion_of(d.action) == ActionMotion::kLookAside; }
  /// The parts of the tick's observation a stage advance changes: the stage, each ring on its
  /// peg of it, whether every place was seen, the grasp attempts and the perceived order.
  void observe_piles(TaskObservation& obs) const noexcept;  ///< covered_by: which ring lies on which
  void observe_stage(TaskObservation& obs) const noexcept;
  Status enter(ActionId action, int8_t ring) noexcept;
  ActionMotion motion_of(ActionId a) const noexcept { return core::motion_of(config_.rules, a); }
  bool look_aside() noexcept;  ///< starts the next look aside (the rules chose it); false when it cannot begin
  void aim_tool_points() noexcept;
  void write(Status status, ControllerOutput& out) noexcept;

  ControllerConfig config_{};
  ConfigError error_{};
  bool configured_ = false;
  RuleEngine engine_;
  WorldModel world_;
  ActionExecutor exec_;
  SafetyFilter filter_;
  ObstacleField field_;

  bool started_ = false;
  int64_t now_ = 0;
  Status latched_ = Status::kOk;   ///< a safe stop stays until reset()
  GripperAction sent_gripper_ = GripperAction::kNone;  ///< for the gripper event
  int64_t unseen_since_ = -1;      ///< since when the rules want a ring perception has not found
  int8_t awaited_ring_ = -1;       ///< the ring the rules want while it is awaited (or -1)
  int32_t looks_ = 0;              ///< looks aside since the last action began (the rules bound them: maxLookAttempts)
  double look_side_ = 1.0;         ///< the side (+-1 in y) of the first look aside
  int64_t progress_ns_ = 0;        ///< when the last action or look aside began
  int64_t end_wait_since_ = -1;    ///< since when a finish waits at the start for a ring's place to be seen
  int64_t stage_wait_since_ = -1;  ///< since when a stage before the last waits for a ring's place to be seen
  bool task_done_ = false;
  TaskObservation obs_{};          ///< the tick's observation (decide()), for the rules asked when a wait runs out
  uint32_t targeted_ = 0;          ///< targeted_actions(config_.rules), from configure()
  double last_width_ = 0.0;
  bool have_width_ = false;
  std::array<int32_t, kMaxRings> grasp_attempts_{};  ///< grasp starts per ring
  std::array<int32_t, kMaxRings> grasp_failures_{};  ///< grasps per ring that closed on nothing
  std::array<int32_t, kMaxRings> push_attempts_{};   ///< push starts per ring
  /// per ring: no grasp reaches it (the check refused every candidate when a grasp was due, or on
  /// the hand's arrival); cleared when a push of it begins
  std::array<bool, kMaxRings> out_of_reach_{};
  bool has_push_ = false;  ///< the rules have a push action (configure())
};

}  // namespace surgauto::core
