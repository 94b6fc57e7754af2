// Set-up of the controller and its parts (controller.hpp, controller_config.hpp,
// action_executor.hpp): validation of a configuration that names the setting at fault, and
// configure(), which makes the SUNDIALS memory of the rollouts. Nothing here runs per tick.
#include <cmath>

#include "surgauto/core/action_executor.hpp"
#include "surgauto/core/controller.hpp"

namespace surgauto::core {
namespace {

bool finite_vec(const Vec3& v) noexcept { return all_finite(v); }
bool pos(double v) noexcept { return is_finite(v) && v > 0; }
bool nonneg(double v) noexcept { return is_finite(v) && v >= 0; }

}  // namespace

ConfigError validate(const ControllerConfig& c) noexcept {
  const ControllerSettings& s = c.settings;
  ConfigError e;
  auto fail = [&](Status st, const char* field, const char* reason) {
    if (e.status == Status::kOk) e = ConfigError{st, field, reason};
  };
  const Status bad = Status::kInvalidInput;
  if (s.control_period_ns < kMinControlPeriodNs || s.control_period_ns > kMaxControlPeriodNs)
    fail(bad, "control_period_ns", "must be 250000 .. 4000000 ns (4 kHz .. 250 Hz)");
  // Motion.
  if (!finite_vec(s.motion.start_position)) fail(bad, "motion.start_position", "must be finite");
  if (!is_finite(s.motion.start_heading)) fail(bad, "motion.start_heading", "must be finite");
  if (!pos(s.motion.start_tau)) fail(bad, "motion.start_tau", "must be > 0 s");
  if (!nonneg(s.motion.grasp_tau)) fail(bad, "motion.grasp_tau", "must be >= 0 s (0: the gesture's mean duration)");
  if (!nonneg(s.motion.carry_tau)) fail(bad, "motion.carry_tau", "must be >= 0 s (0: the gesture's mean duration)");
  if (!pos(s.motion.approach_speed)) fail(bad, "motion.approach_speed", "must be > 0 m/s");
  if (!pos(s.motion.arrive_tolerance)) fail(bad, "motion.arrive_tolerance", "must be > 0 m");
  if (s.motion.blocked_timeout_ns < 10 * kNsPerMs) fail(bad, "motion.blocked_timeout_ns", "must be >= 10 ms");
  if (s.motion.open_timeout_ns < 0) fail(bad, "motion.open_timeout_ns", "must be >= 0 ns");
  if (s.motion.close_timeout_ns < 10 * kNsPerMs) fail(bad, "motion.close_timeout_ns", "must be >= 10 ms");
  if (s.motion.max_reaims < 0) fail(bad, "motion.max_reaims", "must be >= 0");
  if (!pos(s.motion.aim_tolerance)) fail(bad, "motion.aim_tolerance", "must be > 0 rad");
  if (!nonneg(s.motion.pregrasp_height)) fail(bad, "motion.pregrasp_height", "must be >= 0 m");
  if (!nonneg(s.motion.prerelease_height)) fail(bad, "motion.prerelease_height", "must be >= 0 m");
  if (!nonneg(s.motion.release_clearance)) fail(bad, "motion.release_clearance", "must be >= 0 m");
  if (!nonneg(s.motion.min_grasp_height)) fail(bad, "motion.min_grasp_height", "must be >= 0 m");
  if (!nonneg(s.motion.retreat_height)) fail(bad, "motion.retreat_height", "must be >= 0 m");
  if (!nonneg(s.motion.lift_height)) fail(bad, "motion.lift_height", "must be >= 0 m");
  if (!finite_vec(s.motion.view_offset)) fail(bad, "motion.view_offset", "must be finite");
  if (!is_finite(s.motion.heading_reference)) fail(bad, "motion.heading_reference", "must be finite");
  if (!pos(s.motion.push_distance) || s.motion.push_distance > 0.2) fail(bad, "motion.push_distance", "must be > 0 and <= 0.2 m");
  if (!nonneg(s.motion.push_clearance)) fail(bad, "motion.push_clearance", "must be >= 0 m");
  if (!pos(s.motion.finger_half_width)) fail(bad, "motion.finger_half_width", "must be > 0 m");
  if (!pos(s.motion.finger_half_depth)) fail(bad, "motion.finger_half_depth", "must be > 0 m");
  // Obstacles.
  if (!pos(s.obstacles.finger_radius)) fail(bad, "obstacles.finger_radius", "must be > 0 m");
  if (!pos(s.obstacles.peg_height)) fail(bad, "obstacles.peg_height", "must be > 0 m");
  if (!nonneg(s.obstacles.top_margin)) fail(bad, "obstacles.top_margin", "must be >= 0 m");
  if (!nonneg(s.obstacles.hand_half_span)) fail(bad, "obstacles.hand_half_span", "must be >= 0 m");
  if (!is_finite(s.obstacles.hand_height)) fail(bad, "obstacles.hand_height", "must be finite");
  if (!nonneg(s.obstacles.hand_radius)) fail(bad, "obstacles.hand_radius", "must be >= 0 m");
  if (!nonneg(s.obstacles.hand_clearance)) fail(bad, "obstacles.hand_clearance", "must be >= 0 m");
  if (!nonneg(s.obstacles.hand_margin)) fail(bad, "obstacles.hand_margin", "must be >= 0 m");
  if (!(s.obstacles.hand_gain >= 0 && s.obstacles.hand_gain <= 1)) fail(bad, "obstacles.hand_gain", "must be 0 .. 1");
  if (!nonneg(s.obstacles.peg_clearance)) fail(bad, "obstacles.peg_clearance", "must be >= 0 m");
  if (!s.obstacles.potential.valid()) fail(bad, "obstacles.potential", "invalid potential parameters (superquadric.hpp)");
  // Perception.
  if (s.perception.max_percept_age_ns < 1) fail(bad, "perception.max_percept_age_ns", "must be > 0 ns");
  if (!pos(s.perception.on_peg_radius)) fail(bad, "perception.on_peg_radius", "must be > 0 m");
  if (!nonneg(s.perception.goal_update_distance)) fail(bad, "perception.goal_update_distance", "must be >= 0 m");
  if (!(is_finite(s.perception.max_goal_jump) && s.perception.max_goal_jump > s.perception.goal_update_distance))
    fail(bad, "perception.max_goal_jump", "must be > perception.goal_update_distance");
  if (!nonneg(s.perception.freeze_distance)) fail(bad, "perception.freeze_distance", "must be >= 0 m");
  if (s.perception.ring_not_found_ns < 0) fail(bad, "perception.ring_not_found_ns", "must be >= 0 ns");
  // Placement.
  if (s.placement.settle_ns < 0) fail(bad, "placement.settle_ns", "must be >= 0 ns");
  if (!pos(s.placement.settle_tolerance)) fail(bad, "placement.settle_tolerance", "must be > 0 m");
  if (!pos(s.placement.max_correction)) fail(bad, "placement.max_correction", "must be > 0 m");
  if (s.placement.max_corrections < 0 || s.placement.max_corrections > 100)
    fail(bad, "placement.max_corrections", "must be 0 .. 100");
  if (s.placement.settle_timeout_ns < 0) fail(bad, "placement.settle_timeout_ns", "must be >= 0 ns");
  // Limits.
  const LimitSettings& l = s.limits;
  if (!finite_vec(l.workspace_min) || !finite_vec(l.workspace_max) || !(l.workspace_min.array() < l.workspace_max.array()).all())
    fail(bad, "limits.workspace_min", "must be finite and below limits.workspace_max on every axis");
  if (!nonneg(l.setpoint_margin)) fail(bad, "limits.setpoint_margin", "must be >= 0 m");
  if (!is_finite(l.table_height)) fail(bad, "limits.table_height", "must be finite");
  if (!pos(l.max_speed)) fail(bad, "limits.max_speed", "must be > 0 m/s");
  if (!pos(l.max_acceleration)) fail(bad, "limits.max_acceleration", "must be > 0 m/s^2");
  if (!pos(l.max_jerk)) fail(bad, "limits.max_jerk", "must be > 0 m/s^3");
  if (!pos(l.max_angular_speed)) fail(bad, "limits.max_angular_speed", "must be > 0 rad/s");
  if (!pos(l.max_angular_acceleration)) fail(bad, "limits.max_angular_acceleration", "must be > 0 rad/s^2");
  if (!pos(l.max_angular_jerk)) fail(bad, "limits.max_angular_jerk", "must be > 0 rad/s^3");
  if (!pos(l.max_lag)) fail(bad, "limits.max_lag", "must be > 0 m");
  if (!pos(l.robot_lag_slow)) fail(bad, "limits.robot_lag_slow", "must be > 0 m");
  if (!(l.robot_lag_stop > l.robot_lag_slow)) fail(bad, "limits.robot_lag_stop", "must be > limits.robot_lag_slow");
  for (const double side : {1.0, -1.0}) {
    const Vec3 o = s.motion.view_offset, p = s.motion.start_position + Vec3(o.x(), side * o.y(), o.z());
    if (o.norm() > 0 && !((p.array() >= l.workspace_min.array()).all() && (p.array() <= l.workspace_max.array()).all()))
      fail(bad, "motion.view_offset", "start_position + (x, +-y, z) must lie inside the workspace");
  }
  if (l.max_period_ns < s.control_period_ns || l.max_period_ns > 100 * kNsPerMs)
    fail(bad, "limits.max_period_ns", "must be control_period_ns .. 100 ms");
  // Task.
  const TaskSettings& t = s.task;
  static_assert(kMaxRings == 8, "the message below names kMaxRings");
  if (t.ring_count < 1 || t.ring_count > kMaxRings) fail(Status::kCapacityExceeded, "task.ring_count", "must be 1 .. kMaxRings (8)");
  else {
    bool colours_ok = true, sequence_ok = true, pegs_ok = true;
    std::array<bool, kMaxRings> seen{};
    for (int i = 0; i < t.ring_count; ++i) {
      const int32_t col = t.ring_colour[static_cast<std::size_t>(i)];
      colours_ok = colours_ok && col >= 0 && col < kColourCount;
      for (int j = 0; j < i; ++j) colours_ok = colours_ok && t.ring_colour[static_cast<std::size_t>(j)] != col;
      const int32_t pc = t.peg_colour[static_cast<std::size_t>(i)];
      pegs_ok = pegs_ok && pc >= 0 && pc < kMaxPegs;
      for (int j = 0; j < i; ++j) pegs_ok = pegs_ok && t.peg_colour[static_cast<std::size_t>(j)] != pc;
      const int32_t r = t.sequence[static_cast<std::size_t>(i)];
      sequence_ok = sequence_ok && r >= 0 && r < t.ring_count && !seen[static_cast<std::size_t>(r)];
      if (r >= 0 && r < kMaxRings) seen[static_cast<std::size_t>(r)] = true;
    }
    if (!colours_ok) fail(bad, "task.ring_colour", "must be distinct colour ids 0 .. 6, one per ring");
    if (!pegs_ok) fail(bad, "task.peg_colour", "must be distinct peg slots 0 .. 11, one peg per ring");
    if (!sequence_ok) fail(bad, "task.sequence", "must be a permutation of the ring indices 0 .. ring_count-1");
    if (c.rules.ring_count != t.ring_count) fail(Status::kFactsOutOfTable, "rules", "the rule table's ring count differs from task.ring_count");
    if (t.stage_count < 1 || t.stage_count > kMaxStages) {
      fail(Status::kCapacityExceeded, "task.stage_count", "must be 1 .. kMaxStages (4)");
    } else {
      static_assert(kMaxStages == 4 && kMaxPegs == 12 && kColourCount == 7, "the messages here name kMaxStages, kMaxPegs and kColourCount");
      bool later_ok = true;
      for (int st = 1; st < t.stage_count; ++st)
        for (int i = 0; i < t.ring_count; ++i) {
          const int32_t pc = t.peg_colour_in(st, i);
          later_ok = later_ok && pc >= 0 && pc < kMaxPegs;
          for (int j = 0; j < i; ++j) later_ok = later_ok && t.peg_colour_in(st, j) != pc;
        }
      if (!later_ok) fail(bad, "task.peg_colour_stage2", "each later stage: distinct peg slots 0 .. 11, one peg per ring");
      if (c.rules.stage_count != t.stage_count) fail(Status::kFactsOutOfTable, "rules", "the rule table's stage count differs from task.stage_count");
    }
  }
  if (!pos(t.ring_minor_radius)) fail(bad, "task.ring_minor_radius", "must be > 0 m");
  for (const double R : t.ring_major_radius)
    if (!(is_finite(R) && R > t.ring_minor_radius && R < 0.5)) fail(bad, "task.ring_major_radius", "must be > task.ring_minor_radius and < 0.5 m");
  if (!pos(t.gripper_open_width)) fail(bad, "task.gripper_open_width", "must be > 0 m");
  else if (t.gripper_open_width < c.thresholds.open_width)
    fail(bad, "task.gripper_open_width", "must be >= the ontology's OpenGripper width (fingers opened to it must read as open)");
  if (t.stall_timeout_ns < kNsPerS) fail(bad, "task.stall_timeout_ns", "must be >= 1 s");
  // The parts from files.
  if (c.gesture_count < 0 || c.gesture_count > kMaxGestures) fail(Status::kCapacityExceeded, "gestures", "must be 0 .. kMaxGestures (4)");
  for (int g = 0; g < c.gesture_count && g < kMaxGestures; ++g)
    if (c.gestures[static_cast<std::size_t>(g)].basis.count() < 2)
      fail(Status::kNotConfigured, "gestures", "not a learned DMP (fewer than 2 basis functions)");
  if (e.status == Status::kOk) {
    const Status r = validate(c.rules);
    if (r != Status::kOk) fail(r, "rules", "the compiled rule table fails validation");
  }
  if (e.status == Status::kOk)
    for (int a = 0; a < c.rules.action_count; ++a)
      if (c.rules.actions[static_cast<std::size_t>(a)].gesture >= c.gesture_count)
        fail(Status::kNotConfigured, "gestures", "an action of the rules uses a gesture that is not given");
  return e;
}

Status ActionExecutor::configure(const ControllerConfig& c) {
  config_ = &c;
  RolloutConfig rc;
  rc.dt = seconds(kDmpStepNs);
  rc.max_duration_factor = kDmpMaxDurationFactor;
  Status s = Status::kOk;
  for (int g = 0; g < c.gesture_count && s == Status::kOk; ++g)
    s = gestures_[static_cast<std::size_t>(g)].configure(c.gestures[static_cast<std::size_t>(g)], rc);
  if (s != Status::kOk) return s;
  DmpModel straight;
  // The straight motion has the first gesture's parameters (K, D, alpha, dt), or the paper's.
  DmpParams sp = c.gesture_count > 0 ? c.gestures[0].params : DmpParams{};
  sp.basis_count = 2;
  s = straight.configure(sp);  // zero forcing: a critically damped straight movement
  if (s == Status::kOk) s = straight_.configure(straight, rc);
  if (s != Status::kOk) return s;
  reset(Pose{});
  return Status::kOk;
}

Status Controller::configure(const ControllerConfig& config) {
  configured_ = false;
  error_ = core::validate(config);
  if (error_.status != Status::kOk) return error_.status;
  config_ = config;
  // "Ring seen recently" is recent by the setting the waits use (the ontology states no time).
  config_.thresholds.ring_recent_ns = config_.settings.perception.ring_not_found_ns;
  Status s = engine_.configure(config_.rules);
  if (s != Status::kOk) {
    error_ = ConfigError{s, "rules", "the rule engine rejected the table"};
    return s;
  }
  targeted_ = targeted_actions(config_.rules);
  has_push_ = false;
  for (int i = 0; i < config_.rules.action_count; ++i)
    has_push_ = has_push_ || config_.rules.actions[static_cast<std::size_t>(i)].motion == ActionMotion::kPush;
  world_.configure(config_.settings, config_.rules);
  filter_.configure(config_.settings.limits);
  s = exec_.configure(config_);
  if (s != Status::kOk) {
    error_ = ConfigError{s, "gestures", "a DMP rollout could not be set up (SUNDIALS)"};
    return s;
  }
  if (field_.set_params(config_.settings.obstacles.potential) != Status::kOk) {
    error_ = ConfigError{Status::kInvalidInput, "obstacles.potential", "rejected by the obstacle field"};
    return error_.status;
  }
  configured_ = true;
  reset();
  return Status::kOk;
}

}  // namespace surgauto::core
