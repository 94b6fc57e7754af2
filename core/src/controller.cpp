#include "surgauto/core/controller.hpp"

#include <cmath>

namespace surgauto::core {
namespace {

bool percept_finite(const Percept& p) noexcept {
  for (const auto& r : p.rings)
    if (r.found && (!all_finite(r.centre) || !all_finite(r.axis) || !all_finite(r.grasp))) return false;
  for (const auto& g : p.pegs)
    if (g.found && !all_finite(g.top)) return false;
  return is_finite(p.tracking_distance_px);
}

bool inside(const Vec3& x, const Vec3& lo, const Vec3& hi) noexcept {
  return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
}

}  // namespace

Status Controller::configure(const ControllerConfig& config) {
  configured_ = false;
  if (config.ring_count < 1 || config.ring_count > kMaxRings) return Status::kCapacityExceeded;
  if (!(config.dmp_dt > 0) || config.dmp_period_ms < 1 || !(config.approach_speed > 0) ||
      !(config.max_speed > 0) || config.max_percept_age_ms < 1 || !all_finite(config.start_position) ||
      !(config.grasp_radius > 0) || !(config.carry_radius > 0) || !(config.peg_height > 0))
    return Status::kInvalidInput;
  for (int i = 0; i < config.ring_count; ++i) {
    if (config.ring_colour[i] < 0 || config.ring_colour[i] >= kColourCount) return Status::kInvalidInput;
    if (config.sequence[i] < 0 || config.sequence[i] >= config.ring_count) return Status::kInvalidInput;
  }
  config_ = config;
  Status s = engine_.configure(config.rules);
  if (s != Status::kOk) return s;
  if (config.rules.ring_count != config.ring_count) return Status::kFactsOutOfTable;
  RolloutConfig rc;
  rc.dt = config.dmp_dt;
  rc.max_duration_factor = 6.0;
  s = grasp_.configure(config.grasp_dmp, rc);
  if (s == Status::kOk) s = carry_.configure(config.carry_dmp, rc);
  if (s != Status::kOk) return s;
  DmpModel straight;
  DmpParams sp = config.grasp_dmp.params;
  sp.basis_count = 2;
  s = straight.configure(sp);  // zero forcing: a critically damped straight movement
  if (s == Status::kOk) s = straight_.configure(straight, rc);
  if (s != Status::kOk) return s;
  if (field_.set_params(config.potential) != Status::kOk) return Status::kInvalidInput;
  configured_ = true;
  reset();
  return Status::kOk;
}

void Controller::reset() noexcept {
  action_ = TaskAction::kMoveToStart;
  target_ring_ = -1;
  phase_ = MotionPhase::kIdle;
  active_ = nullptr;
  period_tick_ = 0;
  dmp_done_ = false;
  gripper_ = GripperAction::kOpen;
  yaw_ = yaw_target_ = 0.0;
  settle_start_ = 0;
  corrections_ = 0;
  unseen_since_ = -1;
  descending_ = false;
  clamped_mask_ = 0;
  latched_ = Status::kOk;
  started_ = false;
  have_percept_ = false;
  percept_time_ = 0;
  pegs_calibrated_ = false;
  field_.clear();
  sequence_known_ = !config_.sequence_from_percept;
  sequence_ = config_.sequence;
  ring_seen_.fill(false);
  ring_on_peg_.fill(false);
  tracking_valid_ = false;
  have_width_ = false;
  last_width_ = 0.0;
}

Status Controller::ingest_percept(const ControllerInput& in) noexcept {
  const Percept& p = in.percept;
  if (p.time_ms == percept_time_ && have_percept_) return Status::kOk;  // nothing new
  if (p.time_ms > in.tick) return Status::kInvalidInput;                // from the future
  if (!percept_finite(p)) return Status::kInvalidInput;
  have_percept_ = true;
  percept_time_ = p.time_ms;
  const int n = config_.ring_count;
  // Pegs are calibrated once, from the first percept that shows every peg of the task.
  if (!pegs_calibrated_) {
    bool all = true;
    for (int i = 0; i < n; ++i) all = all && p.pegs[config_.ring_colour[i]].found;
    if (all) {
      field_.clear();
      for (int i = 0; i < n; ++i) {
        peg_top_[i] = p.pegs[config_.ring_colour[i]].top;
        Obstacle o;
        const Vec3 base = peg_top_[i] - Vec3(0, 0, config_.peg_height);
        o.shape = peg_superquadric(base, config_.peg_height, config_.grasp_radius, config_.potential_top_margin);
        o.radius_by_action.fill(config_.grasp_radius);
        o.radius_by_action[static_cast<int>(TaskAction::kCarryAndLeave)] = config_.carry_radius;
        field_.add(o);
      }
      field_.set_action(static_cast<int>(action_));
      pegs_calibrated_ = true;
    }
  }
  for (int i = 0; i < n; ++i) {
    const RingPercept& r = p.rings[config_.ring_colour[i]];
    if (!r.found) continue;  // occluded or carried out of view: keep what we knew
    ring_seen_[i] = true;
    ring_time_[i] = p.time_ms;
    ring_centre_[i] = r.centre;
    ring_grasp_[i] = r.grasp;
    if (pegs_calibrated_) {
      const Vec3 d = r.centre - peg_top_[i];
      ring_on_peg_[i] = std::hypot(d.x(), d.y()) <= config_.on_peg_radius && r.centre.z() < peg_top_[i].z();
    }
  }
  if (!sequence_known_) {
    bool all = true;
    for (int i = 0; i < n; ++i) all = all && ring_seen_[i];
    if (all) {  // left to right as seen from the robot: larger y first; ties by index
      for (int i = 0; i < n; ++i) sequence_[i] = static_cast<int8_t>(i);
      for (int i = 1; i < n; ++i)
        for (int j = i; j > 0 && ring_centre_[sequence_[j]].y() > ring_centre_[sequence_[j - 1]].y(); --j) {
          const int8_t t = sequence_[j];
          sequence_[j] = sequence_[j - 1];
          sequence_[j - 1] = t;
        }
      sequence_known_ = true;
    }
  }
  const int32_t want = target_ring_ >= 0 ? config_.ring_colour[target_ring_] : kColourNone;
  tracking_valid_ = p.tracked_colour != kColourNone && p.tracked_colour == want && p.tracking_valid;
  return Status::kOk;
}

Vec3 Controller::grasp_goal(int ring) const noexcept {
  Vec3 g = ring_grasp_[ring];
  g.z() = std::fmax(g.z(), config_.table_height + config_.min_grasp_height);
  return g;
}

void Controller::aim_fingers(int ring) noexcept {
  // The fingers close across the tube: the closing axis along the ring's radius at the grasp
  // point. Either sign closes the same way; take the one nearer to the current heading.
  const Vec3 r = ring_grasp_[ring] - ring_centre_[ring];
  if (std::hypot(r.x(), r.y()) < 1e-6) return;
  double y = std::atan2(-r.x(), r.y());
  constexpr double kPi = 3.141592653589793;
  while (y - yaw_ > kPi / 2) y -= kPi;
  while (y - yaw_ < -kPi / 2) y += kPi;
  yaw_target_ = y;
}

Vec3 Controller::carry_goal(int ring) const noexcept {
  // Centre the ring over its peg: keep the grasp point's offset from the ring centre, and lift
  // the ring's bottom release_clearance above the peg's top.
  // The offset is the one seen before the fingers came close (they hide the ring); the fingers
  // hold the tube at its centre height, so the ring's bottom is one tube radius below the TCP.
  Vec3 g = peg_top_[ring] + Vec3(grasp_offset_.x(), grasp_offset_.y(), 0.0);
  g.z() = peg_top_[ring].z() + config_.release_clearance + config_.ring_minor_radius;
  return g;
}

Status Controller::start_motion(DmpRollout* rollout, const Vec3& from, const Vec3& goal, double tau) noexcept {
  active_ = rollout;
  goal_ = goal;
  motion_start_ = from;
  dmp_prev_ = from;
  dmp_next_ = from;
  period_tick_ = 0;
  dmp_done_ = false;
  const Status s = rollout->start(from, goal, tau);
  if (s == Status::kConverged) {
    dmp_done_ = true;
    phase_ = MotionPhase::kApproach;
    return Status::kOk;
  }
  if (!is_ok(s)) return s;
  phase_ = MotionPhase::kDmp;
  const Status st = rollout->step(pegs_calibrated_ ? &field_ : nullptr);
  if (!is_ok(st)) return st;
  clamped_mask_ |= rollout->clamped_mask();
  dmp_next_ = rollout->position();
  if (st == Status::kConverged) dmp_done_ = true;
  return Status::kOk;
}

void Controller::enter(TaskAction action, int8_t ring, const Vec3& from) noexcept {
  action_ = action;
  target_ring_ = ring;
  if (pegs_calibrated_) {
    field_.set_action(static_cast<int>(action));
  }
  Status s = Status::kOk;
  switch (action) {
    case TaskAction::kMoveToStart:
      gripper_ = GripperAction::kOpen;
      s = start_motion(&straight_, from, config_.start_position, config_.start_tau);
      break;
    case TaskAction::kMoveAndGrasp: {
      gripper_ = GripperAction::kOpen;
      if (ring < 0 || !ring_seen_[ring]) { s = Status::kNoAction; break; }
      const Vec3 g = grasp_goal(ring);
      if (!inside(g, config_.workspace_min, config_.workspace_max)) { s = Status::kOutOfWorkspace; break; }
      aim_fingers(ring);
      grasp_offset_ = ring_grasp_[ring] - ring_centre_[ring];
      const double tau = config_.grasp_tau > 0 ? config_.grasp_tau : config_.grasp_dmp.mean_duration;
      descending_ = false;
      s = start_motion(&grasp_, from, g + Vec3(0, 0, config_.pregrasp_height), tau);
      break;
    }
    case TaskAction::kCarryAndLeave: {
      gripper_ = GripperAction::kClose;
      if (ring < 0 || !pegs_calibrated_) { s = Status::kNoAction; break; }
      const Vec3 g = carry_goal(ring);
      if (!inside(g, config_.workspace_min, config_.workspace_max)) { s = Status::kOutOfWorkspace; break; }
      const double tau = config_.carry_tau > 0 ? config_.carry_tau : config_.carry_dmp.mean_duration;
      corrections_ = 0;
      descending_ = false;
      release_goal_ = g;
      // The DMP ends above the peg, clear of every potential (the target peg's too); the ring
      // then goes straight down over its peg.
      s = start_motion(&carry_, from, g + Vec3(0, 0, config_.prerelease_height), tau);
      break;
    }
    case TaskAction::kDrop:
      gripper_ = GripperAction::kOpen;
      phase_ = MotionPhase::kHold;
      active_ = nullptr;
      break;
    case TaskAction::kEnd:
      gripper_ = GripperAction::kOpen;
      phase_ = MotionPhase::kHold;
      active_ = nullptr;
      break;
  }
  if (!is_ok(s)) latched_ = s;
}

void Controller::advance_motion(int64_t tick, const Vec3& tcp) noexcept {
  const double dt_tick = 0.001;
  // The fingers turn toward their heading at a bounded rate.
  const double dy = yaw_target_ - yaw_, max_turn = config_.yaw_rate * dt_tick;
  yaw_ += dy > max_turn ? max_turn : (dy < -max_turn ? -max_turn : dy);
  const bool aimed = std::abs(yaw_target_ - yaw_) < 1e-9;
  switch (phase_) {
    case MotionPhase::kDmp: {
      ++period_tick_;
      setpoint_ = dmp_prev_ + (dmp_next_ - dmp_prev_) * (static_cast<double>(period_tick_) / config_.dmp_period_ms);
      if (period_tick_ >= config_.dmp_period_ms) {
        period_tick_ = 0;
        dmp_prev_ = dmp_next_;
        setpoint_ = dmp_prev_;
        if (dmp_done_) {
          phase_ = MotionPhase::kApproach;
        } else {
          const Status s = active_->step(pegs_calibrated_ ? &field_ : nullptr);
          clamped_mask_ |= active_->clamped_mask();
          if (!is_ok(s)) {
            latched_ = s;
            break;
          }
          dmp_next_ = active_->position();
          if (s == Status::kConverged) dmp_done_ = true;
        }
      }
      break;
    }
    case MotionPhase::kApproach: {
      const Vec3 d = goal_ - setpoint_;
      const double dist = d.norm(), stepd = config_.approach_speed * dt_tick;
      if (dist > stepd) {
        setpoint_ += d * (stepd / dist);
        break;
      }
      setpoint_ = goal_;
      if (!aimed) break;  // wait for the fingers to line up across the tube
      if ((tcp - goal_).norm() > config_.arrive_tolerance) break;  // and for the arm to get there
      if (action_ == TaskAction::kMoveAndGrasp && !descending_ && target_ring_ >= 0) {
        descending_ = true;  // above the ring: now straight down onto the tube
        goal_ = grasp_goal(target_ring_);
        break;
      }
      if (action_ == TaskAction::kCarryAndLeave && !descending_) {
        descending_ = true;  // above the peg: now straight down to the release point
        goal_ = release_goal_;
        break;
      }
      if (action_ == TaskAction::kMoveAndGrasp) {
        gripper_ = GripperAction::kClose;
        phase_ = MotionPhase::kGripper;
      } else if (action_ == TaskAction::kCarryAndLeave) {
        phase_ = MotionPhase::kSettle;
        settle_start_ = tick;
      } else {
        phase_ = MotionPhase::kHold;
      }
      break;
    }
    case MotionPhase::kSettle: {
      // Release only when a percept taken after the arm settled shows the ring centred over
      // its peg; otherwise nudge the goal by the error seen (at most max_corrections times).
      const int r = target_ring_;
      const bool fresh = r >= 0 && ring_time_[r] >= settle_start_ + static_cast<int64_t>(config_.settle_ms);
      if (fresh) {
        const Vec3 e = ring_centre_[r] - peg_top_[r];
        const double err = std::hypot(e.x(), e.y());
        if (err > config_.settle_tolerance && corrections_ < config_.max_corrections && err < 0.05) {
          goal_ -= Vec3(e.x(), e.y(), 0.0);
          ++corrections_;
          phase_ = MotionPhase::kApproach;
          break;
        }
      }
      if (fresh || tick - settle_start_ > config_.settle_timeout_ms) {
        gripper_ = GripperAction::kOpen;
        phase_ = MotionPhase::kGripper;
      }
      break;
    }
    case MotionPhase::kIdle:
    case MotionPhase::kGripper:
    case MotionPhase::kHold:
      break;
  }
}

void Controller::hold(ControllerOutput& out, Status why) noexcept {
  out.status = why;
  out.setpoint = setpoint_;
  out.yaw = yaw_;
  out.gripper = GripperAction::kNone;  // open nothing, close nothing
  out.gripper_width = config_.gripper_open_width;
  out.phase = MotionPhase::kHold;
  out.action = action_;
  out.target_ring = target_ring_;
}

Status Controller::step(const ControllerInput& in, ControllerOutput& out) noexcept {
  out = ControllerOutput{};
  out.tick = in.tick;
  out.setpoint = setpoint_;
  if (!configured_) {
    out.status = Status::kNotConfigured;
    return out.status;
  }
  // The controller reads the tool position, the gripper width and its grasp flag (not the joints:
  // inverse kinematics is the robot adapter's job), so those are what must be finite.
  if (!all_finite(in.robot.tcp_position) || !is_finite(in.robot.gripper_width) || in.robot.gripper_width < 0) {
    latched_ = Status::kInvalidInput;
  }
  if (latched_ != Status::kOk) {
    hold(out, latched_);
    return out.status;
  }
  if (!started_) {
    setpoint_ = in.robot.tcp_position;
    started_ = true;
  }
  const Status ps = ingest_percept(in);
  if (ps != Status::kOk) {
    latched_ = ps;
    hold(out, ps);
    return out.status;
  }
  if (!have_percept_ || in.tick - percept_time_ > config_.max_percept_age_ms) {
    hold(out, Status::kStalePercept);  // not latched: motion resumes with a fresh frame
    return out.status;
  }

  // 2. Facts.
  TaskObservation obs;
  obs.ee_position = in.robot.tcp_position;
  obs.start_position = config_.start_position;
  obs.gripper_width = in.robot.gripper_width;
  obs.gripper_moving = have_width_ && std::abs(in.robot.gripper_width - last_width_) > 1e-6;
  last_width_ = in.robot.gripper_width;
  have_width_ = true;
  obs.tracking_valid = tracking_valid_;
  obs.ring_count = config_.ring_count;
  for (int i = 0; i < config_.ring_count; ++i) obs.ring_on_peg[i] = ring_on_peg_[i];
  obs.sequence = sequence_;
  obs.current_action = action_;
  obs.target_ring = target_ring_;
  // Until every ring has been seen (and so the sequence is known) nothing can be aimed at.
  TaskFacts facts;
  Status s = compute_facts(obs, config_.thresholds, facts);
  Decision d;
  if (s == Status::kOk) d = engine_.evaluate(facts);
  if (s != Status::kOk || !is_ok(d.status)) {
    latched_ = s != Status::kOk ? s : d.status;
    hold(out, latched_);
    return out.status;
  }
  out.fired_count = d.fired_count;
  out.fired = d.fired;

  // 3. A new action (or a new target ring) starts its motion from the current set-point.
  if (d.status == Status::kOk && (d.action != action_ || d.target_ring != target_ring_)) {
    const bool needs_ring = d.action == TaskAction::kMoveAndGrasp;
    if (!needs_ring || (d.target_ring >= 0 && ring_seen_[d.target_ring])) {
      enter(d.action, d.target_ring, setpoint_);
      out.decided_by = d.decided_by;
      out.action_changed = true;
      unseen_since_ = -1;
    } else if (unseen_since_ < 0) {
      unseen_since_ = in.tick;  // wait for perception to find the ring
    } else if (in.tick - unseen_since_ > 1000) {
      latched_ = Status::kRingNotFound;
    }
  } else if (phase_ == MotionPhase::kIdle && action_ == TaskAction::kMoveToStart) {
    enter(TaskAction::kMoveToStart, -1, setpoint_);
  }
  if (latched_ != Status::kOk) {
    hold(out, latched_);
    return out.status;
  }

  // 4. The ring moved while we approach it: move the goal (the DMP continues toward it).
  // Not once the fingers are close above it: there they hide the ring from the camera, and a fit
  // of what is left of it is no reason to move. Nor for jumps no pushed ring makes.
  const bool near_ring = target_ring_ >= 0 && (setpoint_ - ring_grasp_[target_ring_]).norm() < config_.freeze_distance;
  if (action_ == TaskAction::kMoveAndGrasp && target_ring_ >= 0 && !descending_ && !near_ring &&
      (phase_ == MotionPhase::kDmp || phase_ == MotionPhase::kApproach)) {
    const Vec3 g = grasp_goal(target_ring_) + Vec3(0, 0, config_.pregrasp_height);
    const double jump = (g - goal_).norm();
    if (jump > config_.goal_update_distance && jump < config_.max_goal_jump) {
      if (!inside(g, config_.workspace_min, config_.workspace_max)) {
        latched_ = Status::kOutOfWorkspace;
        hold(out, latched_);
        return out.status;
      }
      goal_ = g;
      aim_fingers(target_ring_);
      grasp_offset_ = ring_grasp_[target_ring_] - ring_centre_[target_ring_];
      if (phase_ == MotionPhase::kDmp) {
        active_->set_goal(g);
        dmp_done_ = active_->converged();
      }
    }
  }

  const Vec3 before = setpoint_;
  advance_motion(in.tick, in.robot.tcp_position);
  if (latched_ != Status::kOk) {
    setpoint_ = before;
    hold(out, latched_);
    return out.status;
  }

  // 5. Safety.
  if (!all_finite(setpoint_)) {
    setpoint_ = before;
    latched_ = Status::kInvalidInput;
  } else if (!inside(setpoint_, config_.workspace_min - Vec3(config_.setpoint_margin, config_.setpoint_margin, 0.0),
                     config_.workspace_max + Vec3::Constant(config_.setpoint_margin))) {
    setpoint_ = before;
    latched_ = Status::kOutOfWorkspace;
  } else {
    // The set-point moves at most max_speed: a faster DMP sample (a potential's push) is
    // followed at that speed; falling more than max_lag behind the motion stops it.
    const Vec3 step_taken = setpoint_ - before;
    const double max_step = config_.max_speed * 0.001;
    if (step_taken.norm() > max_step) setpoint_ = before + step_taken * (max_step / step_taken.norm());
    const Vec3 wanted = phase_ == MotionPhase::kDmp ? dmp_next_ : goal_;
    if (phase_ == MotionPhase::kDmp && (wanted - setpoint_).norm() > config_.max_lag) latched_ = Status::kVelocityLimit;
  }
  if (latched_ != Status::kOk) {
    hold(out, latched_);
    return out.status;
  }

  out.status = action_ == TaskAction::kEnd ? Status::kTaskDone : Status::kOk;
  out.action = action_;
  out.target_ring = target_ring_;
  out.target_peg = target_ring_ >= 0 ? config_.rules.ring_peg[target_ring_] : -1;
  out.phase = phase_;
  out.setpoint = setpoint_;
  out.yaw = yaw_;
  out.gripper = gripper_;
  out.gripper_width = config_.gripper_open_width;
  out.track_colour = (action_ == TaskAction::kCarryAndLeave && target_ring_ >= 0) ? config_.ring_colour[target_ring_] : kColourNone;
  out.clamped_mask = clamped_mask_;
  clamped_mask_ = 0;
  return out.status;
}

}  // namespace surgauto::core
