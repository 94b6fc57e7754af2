// The per-tick controller (controller.hpp). Set-up is in controller_setup.cpp.
#include "surgauto/core/controller.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surgauto::core {
namespace {

bool inside(const Vec3& x, const Vec3& lo, const Vec3& hi) noexcept {
  return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
}

}  // namespace

void Controller::reset() noexcept {
  world_.reset();
  field_.clear();
  exec_.reset(Pose{});
  filter_.reset(Pose{});
  started_ = false;
  now_ = 0;
  latched_ = Status::kOk;
  sent_gripper_ = GripperAction::kNone;
  unseen_since_ = -1;
  awaited_ring_ = -1;
  looks_ = 0;
  progress_ns_ = 0;
  end_wait_since_ = -1;
  stage_wait_since_ = -1;
  task_done_ = false;
  last_width_ = 0.0;
  have_width_ = false;
  grasp_attempts_.fill(0);
  grasp_failures_.fill(0);
  push_attempts_.fill(0);
  out_of_reach_.fill(false);
}

Status Controller::validate(const ControllerInput& in) const noexcept {
  // The tick: time never runs backwards, and a gap longer than max_period_ns (many missed cycles)
  // is no basis for continuing a motion.
  if (started_ && (in.period_ns < 0 || in.period_ns > config_.settings.limits.max_period_ns)) return Status::kInvalidInput;
  // The controller reads the tool pose, the gripper width and its grasp flag (not the joints:
  // inverse kinematics is the robot adapter's job), so those are what must be finite.
  const RobotState& r = in.robot;
  if (!all_finite(r.tcp_position) || !all_finite(r.tcp_orientation.coeffs())) return Status::kInvalidInput;
  if (std::abs(r.tcp_orientation.norm() - 1.0) > 1e-3) return Status::kInvalidInput;
  if (!is_finite(r.gripper_width) || r.gripper_width < 0) return Status::kInvalidInput;
  return Status::kOk;
}

void Controller::aim_tool_points() noexcept {
  // The potentials act on the tool centre point and on the hand's two ends, placed by the
  // orientation the tool is turning to (the hand is the part of the tool that reaches the pegs).
  const ObstacleSettings& o = config_.settings.obstacles;
  if (!(o.hand_radius > 0)) {
    field_.set_control_points(nullptr, 0);
    return;
  }
  const Mat3 r = exec_.desired().orientation.toRotationMatrix();
  std::array<ControlPoint, 4> p{};
  int n = 3;
  p[1].offset = r * Vec3(0.0, o.hand_half_span, -o.hand_height);
  p[2].offset = r * Vec3(0.0, -o.hand_half_span, -o.hand_height);
  p[1].radius = p[2].radius = o.hand_clearance + o.hand_margin;
  p[1].lift = p[2].lift = o.hand_radius;
  p[1].gain = p[2].gain = o.hand_gain;
  if (exec_.motion() == ActionMotion::kPlace) {
    // Carrying: the held ring is a point of the tool too, its centre one grasp offset from the
    // TCP, as big as the ring; the TCP itself is then only the fingers (the grasping radius). The
    // paper's carrying radius is for the TCP alone (hand_radius 0).
    const Vec3 off = exec_.grasp_offset();
    const double major = std::hypot(off.x(), off.y());
    p[0].radius = o.finger_radius;
    p[3].offset = Vec3(-off.x(), -off.y(), 0.0);
    p[3].radius = major + config_.settings.task.ring_minor_radius + o.peg_clearance;
    p[3].lift = config_.settings.task.ring_minor_radius;
    n = 4;
  }
  field_.set_control_points(p.data(), n);
}

Status Controller::enter(ActionId action, int8_t ring) noexcept {
  // The attempts per ring: every start of a grasp counts (the rules bound them). A release right
  // after a grasp is a grasp that closed on nothing, and one while a place lifts its ring is a ring
  // that slipped out of that grasp: either way the grasp was bad, and the next takes the next candidate.
  const ActionMotion m = motion_of(action);
  const bool bad_grasp = exec_.motion() == ActionMotion::kGrasp ||
                         (exec_.motion() == ActionMotion::kPlace && exec_.phase() == MotionPhase::kLift);
  if (m == ActionMotion::kRelease && bad_grasp && exec_.target_ring() >= 0)
    ++grasp_failures_[static_cast<std::size_t>(exec_.target_ring())];
  if (m == ActionMotion::kGrasp && ring >= 0) ++grasp_attempts_[static_cast<std::size_t>(ring)];
  if (m == ActionMotion::kPush && ring >= 0) {
    ++push_attempts_[static_cast<std::size_t>(ring)];
    out_of_reach_[static_cast<std::size_t>(ring)] = false;  // judged again on where the push leaves it
  }
  if (world_.pegs_calibrated()) field_.set_action(static_cast<int>(action));
  progress_ns_ = now_;
  const Status s = exec_.enter(action, ring, world_, world_.pegs_calibrated() ? &field_ : nullptr,
                               ring >= 0 ? grasp_failures_[static_cast<std::size_t>(ring)] : 0);
  aim_tool_points();
  return s;
}

Status Controller::decide(const ControllerInput& in, ControllerOutput& out) noexcept {
  const TaskSettings& task = config_.settings.task;
  TaskObservation& obs = obs_;
  obs = TaskObservation{};
  obs.ee_position = in.robot.tcp_position;
  // While the tool looks aside, the place it looks from stands in for the start location.
  obs.start_position = exec_.looking() ? exec_.goal() : config_.settings.motion.start_position;
  obs.gripper_width = in.robot.gripper_width;
  obs.gripper_moving = have_width_ && std::abs(in.robot.gripper_width - last_width_) > 1e-6;
  last_width_ = in.robot.gripper_width;
  have_width_ = true;
  obs.tracking_valid = world_.tracking_valid();
  obs.ring_count = task.ring_count;
  obs.current_action = exec_.action();
  obs.targeted_actions = targeted_;
  obs.target_ring = exec_.target_ring();
  // Each ring's sighting, counted only when whole and after the fingers last let it go.
  for (int i = 0; i < task.ring_count; ++i) {
    const int64_t seen = world_.ring_time(i);
    const bool since = i != exec_.released_ring() || seen > exec_.release_time();
    obs.ring_sighting_age_ns[static_cast<std::size_t>(i)] =
        world_.ring_seen(i) && world_.ring_seen_whole(i) && since ? std::max<int64_t>(0, now_ - seen) : -1;
  }
  obs.pegs_known = world_.pegs_calibrated();
  obs.look_attempts = looks_;
  obs.can_look = config_.settings.motion.view_offset.squaredNorm() != 0;
  obs.motion_done = exec_.motion_done();
  observe_stage(obs);
  TaskFacts facts;
  Status fs = compute_facts(obs, config_.thresholds, facts);
  if (fs != Status::kOk) return fs;
  Decision d = engine_.evaluate(facts);
  // The rules concluded that every ring was seen on its peg of a stage before the last: the next
  // stage is latched (its pegs are the rings' targets from here on, and the grasp attempts count
  // afresh), and the tick decides on the new stage's facts.
  if (concluded(config_.rules, d.facts, kConcludeNextStage)) {
    world_.advance_stage();
    grasp_attempts_.fill(0);
    grasp_failures_.fill(0);  // and the grasps that closed on nothing (they chose among the candidates)
    push_attempts_.fill(0);
    out_of_reach_.fill(false);
    observe_stage(obs);
    fs = compute_facts(obs, config_.thresholds, facts);
    if (fs != Status::kOk) return fs;
    d = engine_.evaluate(facts);
  }
  // A grasp the rules want of a ring no candidate of which the robot side's check passed: that is
  // observed (ringOutOfReach), and the tick decides on it (a push, or the stop that names it).
  if (d.status == Status::kOk && motion_of(d.action) == ActionMotion::kGrasp && d.target_ring >= 0 &&
      (d.action != exec_.action() || d.target_ring != exec_.target_ring())) {
    const auto r = static_cast<std::size_t>(d.target_ring);
    if (!out_of_reach_[r] && exec_.grasp_reach(world_, d.target_ring) == Status::kRingOutOfReach) {
      out_of_reach_[r] = true;
      observe_stage(obs);
      fs = compute_facts(obs, config_.thresholds, facts);
      if (fs != Status::kOk) return fs;
      d = engine_.evaluate(facts);
    }
  }
  // After the fingers let a ring go, where it came to rest is what the next decision rests on:
  // the rules wait (at most ring_not_found_ns) for a percept of it taken after the release began,
  // rather than decide on where it was seen in the gripper.
  if (exec_.letting_go() && exec_.target_ring() >= 0 &&
      !exec_.release_confirmed() && world_.ring_time(exec_.target_ring()) <= exec_.release_time() &&
      now_ - exec_.release_time() < config_.settings.perception.ring_not_found_ns)
    return Status::kOk;
  if (!is_ok(d.status)) return d.status;
  out.fired_count = d.fired_count;
  out.fired = d.fired;

  // A new action (or a new target ring) starts its motion from the current desired pose; so does a
  // push the rules choose again for the ring its finished push left out of reach.
  const bool again = motion_of(d.action) == ActionMotion::kPush && exec_.motion() == ActionMotion::kPush && exec_.motion_done();
  if (d.status == Status::kOk && (d.action != exec_.action() || d.target_ring != exec_.target_ring() || again)) {
    const Status s = enter(d.action, d.target_ring);
    if (s == Status::kRingOutOfReach) awaited_ring_ = d.target_ring;  // the ring the stop is about (no push or grasp began)
    if (s != Status::kOk) return s;
    out.decided_by = d.decided_by;
    out.action_changed = true;
    unseen_since_ = -1;
    awaited_ring_ = -1;
    looks_ = 0;
    // The rules gave up on a ring (its attempts reached the ontology's maximum): a safe stop
    // that says so, latched like every other.
    if (motion_of(d.action) == ActionMotion::kAbort)
      return d.target_ring >= 0 && out_of_reach_[static_cast<std::size_t>(d.target_ring)] ? Status::kRingOutOfReach
                                                                                          : Status::kGraspAttemptsExhausted;
  } else if (concluded(config_.rules, d.facts, kConcludeAwaitsSighting)) {
    // The rules want the next ring but it was not seen recently, or the pegs are not known: wait
    // for perception; when the wait runs out, the rules choose a look aside or nothing (the stop).
    const int ring = next_ring(obs);
    const bool ring_recent = ring >= 0 && facts.bits.test(kFactRingSeenRecently + ring);
    const bool pegs_known = facts.bits.test(kFactPegsKnown);
    if (unseen_since_ < 0) {
      unseen_since_ = now_;
      awaited_ring_ = static_cast<int8_t>(ring);
    } else if (exec_.looking() && !exec_.looked()) {
      unseen_since_ = now_;  // the wait starts again once the tool is where it looks from
    } else if (now_ - unseen_since_ > config_.settings.perception.ring_not_found_ns) {
      if (!chooses_look(after_wait(false)) || !look_aside()) return ring_recent && !pegs_known ? Status::kPegNotFound : Status::kRingNotFound;
      unseen_since_ = now_;
    }
  } else if (exec_.idle() && exec_.action() == config_.rules.initial_action) {
    const Status s = enter(config_.rules.initial_action, -1);
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}

Status Controller::execute(const ControllerInput& in) noexcept {
  const Status s = exec_.follow_target(world_);
  if (s != Status::kOk) return s;
  aim_tool_points();
  const bool was_letting_go = exec_.letting_go();
  const Status a = exec_.advance(started_ ? in.period_ns : 0, now_, filter_.pose(),
                                 Pose{in.robot.tcp_position, in.robot.tcp_orientation.normalized()}, in.robot.gripper_width, world_,
                                 world_.pegs_calibrated() ? &field_ : nullptr);
  // Above the ring, no candidate the check passed is left: observed (ringOutOfReach); the rules
  // decide next tick (a push, or the stop). A task without a push action stops here.
  if (a == Status::kRingOutOfReach && has_push_ && exec_.motion() == ActionMotion::kGrasp && exec_.target_ring() >= 0) {
    out_of_reach_[static_cast<std::size_t>(exec_.target_ring())] = true;
    return Status::kOk;
  }
  // Released where it threads onto its peg: on its peg, until a percept of it says otherwise (the
  // hand over it may hide it from the camera until the arm moves on).
  if (!was_letting_go && exec_.letting_go() && exec_.release_confirmed())
    world_.assume_on_peg(exec_.target_ring());
  return a;
}

Status Controller::check_done() noexcept {
  // Done when a finish is back at the start location and every ring's place was seen, not only
  // assumed from where it was let go; a place still unseen a while later is a stop with the reason.
  task_done_ = false;
  if (!exec_.holding(ActionMotion::kFinish)) {
    end_wait_since_ = -1;
    return Status::kOk;
  }
  if (world_.placements_seen()) {
    task_done_ = true;
    return Status::kOk;
  }
  // The hand at the start may hide a peg: look from the side while the rules say so, then stop with the reason.
  return wait_then_look(end_wait_since_);
}

Status Controller::wait_then_look(int64_t& since) noexcept {
  if (since < 0) since = now_;
  if (now_ - since <= config_.settings.perception.ring_not_found_ns) return Status::kOk;
  const Decision d = after_wait(true);
  if (chooses_look(d)) {
    if (!look_aside()) return Status::kPlacementUnseen;
  } else if (!is_ok(d.status) || concluded(config_.rules, d.facts, kConcludePlacementUnseen)) {
    return Status::kPlacementUnseen;
  }
  since = -1;  // a look began, or the rules neither look nor give up: the wait starts again
  return Status::kOk;
}

Status Controller::check_stage() noexcept {
  // A stage before the last gives way to the next once the rules see every ring on its peg
  // (kConcludeNextStage), not only assumed there from its release: while the last place of a stage
  // is unseen after the release, wait, look aside while the rules choose it, then placement_unseen.
  if (world_.final_stage() || !world_.all_on_peg() || world_.placements_seen() || !(exec_.letting_go() || exec_.holding(ActionMotion::kPlace))) {
    stage_wait_since_ = -1;
    return Status::kOk;
  }
  return wait_then_look(stage_wait_since_);
}

Decision Controller::after_wait(bool placement) noexcept {
  TaskObservation o = obs_;
  o.current_action = exec_.action();
  o.target_ring = exec_.target_ring();
  o.look_attempts = looks_;
  o.wait_expired = true;
  o.awaits_placement = placement;
  TaskFacts f;
  const Status s = compute_facts(o, config_.thresholds, f);
  if (s != Status::kOk) {
    Decision d;
    d.status = s;
    return d;
  }
  return engine_.evaluate(f);
}

void Controller::observe_stage(TaskObservation& obs) const noexcept {
  obs.final_stage = world_.final_stage();
  for (int i = 0; i < config_.settings.task.ring_count; ++i) obs.ring_on_peg[static_cast<std::size_t>(i)] = world_.ring_on_peg(i);
  obs.placements_seen = world_.placements_seen();
  obs.sequence = world_.sequence();
  obs.grasp_attempts = grasp_attempts_;
  obs.push_attempts = push_attempts_;
  for (int i = 0; i < config_.settings.task.ring_count; ++i)
    obs.ring_out_of_reach[static_cast<std::size_t>(i)] = out_of_reach_[static_cast<std::size_t>(i)];
  observe_piles(obs);
}

void Controller::observe_piles(TaskObservation& obs) const noexcept {
  // Ring j lies on ring i: both seen lying off their pegs (not carried: j's centre no higher above
  // the table than a ring standing on its rim), overlapping in plan view (the centres nearer than
  // the two major radii and a tube), j's centre more than half a tube radius higher, and j last
  // seen whole (a fit of the part of a ring the arm leaves in view lands centimetres off).
  const TaskSettings& task = config_.settings.task;
  const double r = task.ring_minor_radius, table = config_.settings.limits.table_height;
  auto lying = [&](int i) {
    const double big = task.ring_major_radius[static_cast<std::size_t>(i)];
    return world_.ring_seen(i) && !world_.ring_on_peg(i) && world_.ring_centre(i).z() - table <= 2.0 * big + r;
  };
  for (int i = 0; i < task.ring_count; ++i) {
    if (!lying(i)) continue;
    const Vec3& ci = world_.ring_centre(i);
    double highest = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < task.ring_count; ++j) {
      if (j == i || !lying(j) || !world_.ring_seen_whole(j)) continue;
      const Vec3& cj = world_.ring_centre(j);
      const double reach = task.ring_major_radius[static_cast<std::size_t>(i)] + task.ring_major_radius[static_cast<std::size_t>(j)] + r;
      if (std::hypot(cj.x() - ci.x(), cj.y() - ci.y()) >= reach || cj.z() - ci.z() <= 0.5 * r || cj.z() <= highest) continue;
      highest = cj.z();
      obs.covered_by[static_cast<std::size_t>(i)] = static_cast<int8_t>(j);
    }
  }
}

bool Controller::look_aside() noexcept {
  const MotionSettings& m = config_.settings.motion;
  if (m.view_offset.squaredNorm() == 0) return false;
  // The far side first: away from where the tool is (and hides from the camera) now.
  if (looks_ == 0) look_side_ = exec_.desired().position.y() > m.start_position.y() ? -1.0 : 1.0;
  const double side = looks_ == 0 ? look_side_ : -look_side_;
  ++looks_;
  progress_ns_ = now_;
  const Vec3 p = m.start_position + Vec3(m.view_offset.x(), side * m.view_offset.y(), m.view_offset.z());
  if (exec_.look_from(p, world_, world_.pegs_calibrated() ? &field_ : nullptr) != Status::kOk) return false;
  aim_tool_points();
  return true;
}

Status Controller::filter(double dt) noexcept {
  const LimitSettings& l = config_.settings.limits;
  const Pose& d = exec_.desired();
  if (!all_finite(d.position) || !all_finite(d.orientation.coeffs())) return Status::kInvalidInput;
  const Vec3 margin(l.setpoint_margin, l.setpoint_margin, 0.0);
  if (!inside(d.position, l.workspace_min - margin, l.workspace_max + Vec3::Constant(l.setpoint_margin)))
    return Status::kOutOfWorkspace;
  // The set-point follows at most max_speed: a DMP running further ahead (a potential's push)
  // stops the motion rather than being followed late (checked before the set-point moves: the
  // stopping tick moves it once, by the brake).
  if (exec_.in_dmp() && (d.position - filter_.pose().position).norm() > l.max_lag) return Status::kVelocityLimit;
  filter_.track(d, dt);
  return Status::kOk;
}

void Controller::write(Status status, ControllerOutput& out) noexcept {
  const ActionId a = exec_.action();
  const int8_t ring = exec_.target_ring();
  out.time_ns = now_;
  out.status = status == Status::kOk ? (task_done_ ? Status::kTaskDone : Status::kOk) : status;
  out.action = a;
  out.target_ring = ring;
  out.target_peg = ring >= 0 ? peg_in(config_.rules, world_.stage(), ring) : -1;
  out.phase = exec_.phase();
  out.setpoint = filter_.pose();
  out.linear_velocity = filter_.velocity();
  out.angular_velocity = filter_.angular_velocity();
  // A hold opens nothing and closes nothing: the gripper keeps what it was last told.
  out.gripper = status == Status::kOk ? exec_.gripper() : sent_gripper_;
  out.gripper_event = out.gripper != sent_gripper_ ? out.gripper : GripperAction::kNone;
  if (out.gripper_event != GripperAction::kNone) sent_gripper_ = out.gripper;
  out.gripper_width = config_.settings.task.gripper_open_width;
  out.track_colour = exec_.motion() == ActionMotion::kPlace && ring >= 0
                         ? config_.settings.task.ring_colour[static_cast<std::size_t>(ring)]
                         : kColourNone;
  out.clamped_mask = exec_.take_clamped_mask();
}

Status Controller::step(const ControllerInput& in, ControllerOutput& out) noexcept {
  out = ControllerOutput{};
  if (!configured_) {
    out.status = Status::kNotConfigured;
    return out.status;
  }
  // 1. Validate; the clock: the first tick is time 0 and starts at the measured pose.
  const Status valid = validate(in);
  int64_t dt_ns = 0;
  if (valid == Status::kOk) {
    if (!started_) {
      const Pose measured{in.robot.tcp_position, in.robot.tcp_orientation.normalized()};
      filter_.reset(measured);
      exec_.reset(measured);
      now_ = 0;
    } else {
      dt_ns = in.period_ns;
      now_ += dt_ns;
    }
  } else {
    if (latched_ == Status::kOk) latched_ = valid;
    dt_ns = started_ ? config_.settings.control_period_ns : 0;  // brake on the nominal clock
    now_ += dt_ns;
  }
  Status hold = latched_;
  // 2. World model.
  if (hold == Status::kOk) {
    const Status s = world_.ingest(in.percept, now_, exec_.target_ring());
    if (s != Status::kOk) {
      hold = latched_ = s;
    } else if (world_.pegs_calibrated_now()) {
      const Status o = world_.peg_obstacles(field_);
      if (o != Status::kOk) hold = latched_ = o;
      field_.set_action(static_cast<int>(exec_.action()));
    }
  }
  if (hold == Status::kOk && !world_.fresh(now_)) hold = Status::kStalePercept;  // not latched
  // 3. Decide, 4. execute, 5. filter; a failure at any stage is a safe stop with its reason.
  if (hold == Status::kOk) {
    Status s = decide(in, out);
    if (s == Status::kOk) s = execute(in);
    if (s == Status::kOk) s = check_done();
    if (s == Status::kOk) s = check_stage();
    // No action and no look aside began for stall_timeout_ns: a stop, not an endless wait.
    if (s == Status::kOk && !task_done_ && now_ - progress_ns_ > config_.settings.task.stall_timeout_ns) s = Status::kNoProgress;
    // Last, and only when nothing stops: a stopping tick moves the set-point once, by the brake.
    if (s == Status::kOk) s = filter(started_ ? seconds(dt_ns) : 0.0);
    if (s != Status::kOk) hold = latched_ = s;
  }
  // The one exit for holds: the set-point brakes to rest within the limits.
  if (hold != Status::kOk) filter_.brake(seconds(dt_ns));
  started_ = started_ || valid == Status::kOk;
  write(hold, out);
  return out.status;
}

}  // namespace surgauto::core
