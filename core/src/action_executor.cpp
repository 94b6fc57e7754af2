// The motion of each action, phase by phase (action_executor.hpp). Set-up is in
// controller_setup.cpp.
#include "surgauto/core/action_executor.hpp"

#include <cmath>
#include <limits>

namespace surgauto::core {
namespace {

constexpr double kPi = 3.141592653589793;
/// A finger heading already chosen is kept while it stays this far past a quarter turn from the
/// reference (no flip of the wrist for a ring that moved a little).
constexpr double kHeadingHysteresis = 0.35;
/// Straight moves (approach, descent, corrections) slow down into their goal at this deceleration,
/// m/s^2, so that the filtered set-point does not overshoot it (it would, by v / (e sqrt(Kv Kp)),
/// after an abrupt stop: half a millimetre at 5 cm/s, which is a lot 3 mm above the table).
constexpr double kStraightDeceleration = 0.5;
/// Two fresh percepts of the ring over its peg agree when their errors are this close, m; a
/// correction needs two that agree, and after kSettleSamples percepts without agreement the ring
/// is released as it is.
constexpr double kSettleAgreement = 0.003;
constexpr int kSettleSamples = 3;
/// A DMP that reaches its step limit this close to its goal (held off by a potential) hands over to
/// the straight approach; further away it is a stop (kStepLimit), m.
constexpr double kStepLimitReach = 0.05;
// m: a candidate this close (in the plane) to the grasp target is a verdict on that point (the
// same candidate's fit moves by about a millimetre from frame to frame; neighbours are 2 cm apart).
constexpr double kSamePoint = 0.008;
// rad: ... and at an angle around its ring's fitted centre this close to the target's: a refusal is
// of a pose (the point, the closing axis across the tube, radial to that centre), and a part fit
// landed centimetres off can put one of its candidates on the target's point at a right angle
// (candidates are 45 degrees apart around a ring).
constexpr double kSameDirection = 0.35;
/// Phase stopping: the DMP's clock runs at full speed while the set-point lags it by less than
/// kLagSlow of limits.max_lag, slows linearly above that and stops at kLagStop.
constexpr double kLagSlow = 0.4;
constexpr double kLagStop = 0.8;
/// The same for the orientation: the clock slows while the set-point's orientation (held to the
/// filter's turn-rate limit) or the measured tool's trails the DMP's by more than kTurnLagSlow, rad,
/// and stops at kTurnLagStop; a large turn then happens where it began, not in a hurry low beside a
/// peg (the arm turned its wrist the other way round there and a finger hit the peg).
constexpr double kTurnLagSlow = 0.15;
constexpr double kTurnLagStop = 0.4;
/// rad: the most a DMP turns the fingers' heading. A longer turn (the two finger headings are half
/// a turn apart, and the wrist's room can leave only the longer way) is ambiguous or wrong for a
/// quaternion DMP, which always takes the shorter way round: it turns this far the way the wrist
/// has room for (wrist_way), and the straight approach turns the rest.
constexpr double kMaxDmpTurn = 2.6;

bool inside(const Vec3& x, const Vec3& lo, const Vec3& hi) noexcept {
  return (x.array() >= lo.array()).all() && (x.array() <= hi.array()).all();
}

double wrap(double a) noexcept {  // to (-pi, pi]
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

double planar_angle(const Vec3& v) noexcept { return std::atan2(v.y(), v.x()); }
}  // namespace

const char* phase_name(MotionPhase p) noexcept {
  switch (p) {
    case MotionPhase::kIdle: return "idle";
    case MotionPhase::kDmp: return "dmp";
    case MotionPhase::kApproach: return "approach";
    case MotionPhase::kDescend: return "descend";
    case MotionPhase::kClose: return "close";
    case MotionPhase::kSettle: return "settle";
    case MotionPhase::kCorrect: return "correct";
    case MotionPhase::kOpen: return "open";
    case MotionPhase::kHold: return "hold";
    case MotionPhase::kRetreat: return "retreat";
    case MotionPhase::kLift: return "lift";
  }
  return "?";
}

void ActionExecutor::reset(const Pose& start) noexcept {
  action_ = config_ ? config_->rules.initial_action : ActionId{0};
  motion_ = ActionMotion::kToStart;
  ring_ = -1;
  phase_ = MotionPhase::kIdle;
  gripper_ = GripperAction::kOpen;
  desired_ = start;
  heading_ = finger_heading(start.orientation);
  goal_ = motion_start_ = start.position;
  active_ = nullptr;
  dmp_time_ns_ = 0;
  dmp_prev_ = dmp_next_ = start.position;
  setpoint_q_ = dmp_prev_q_ = dmp_next_q_ = dmp_target_q_ = dmp_final_q_ = dmp_start_q_ = start.orientation;
  dmp_done_ = false;
  grasp_offset_ = release_ = grasp_target_ = Vec3::Zero();
  settle_start_ns_ = 0;
  release_ns_ = 0;
  released_ring_ = -1;
  released_lifted_ = false;
  release_confirmed_ = false;
  looking_ = false;
  pending_ = nullptr;
  now_ns_ = 0;
  corrections_ = 0;
  samples_ = 0;
  sample_time_ = -1;
  sample_error_ = Vec3::Zero();
  clamped_mask_ = 0;
}

Quat ActionExecutor::wrist_way(const Vec3& from, const Quat& from_q, const Vec3& to, const Quat& to_q) const noexcept {
  // The turn that keeps the wrist in its range: the heading relative to the wrist's middle (the
  // reference heading over each end) goes from one end's to the other's without crossing the
  // half turn away from the middle. Within kMaxDmpTurn (so also the shorter way) the DMP turns it
  // all, to to_q itself; else to kMaxDmpTurn along it.
  const double ref_offset = config_->settings.motion.heading_reference;
  const double h0 = finger_heading(from_q), h1 = finger_heading(to_q);
  const double ref0 = planar_angle(from) + ref_offset, ref1 = planar_angle(to) + ref_offset;
  const double turn = (wrap(h1 - ref1) - wrap(h0 - ref0)) + wrap(ref1 - ref0);
  if (!(std::abs(turn) > kMaxDmpTurn)) return to_q;
  return tool_down(h0 + std::copysign(kMaxDmpTurn, turn));
}

double ActionExecutor::choose_heading(double axis_heading, const Vec3& target) const noexcept {
  const double ref = std::atan2(target.y(), target.x()) + config_->settings.motion.heading_reference;
  const double a = wrap(axis_heading), b = wrap(axis_heading + kPi);
  const bool a_nearer = std::abs(wrap(a - heading_)) <= std::abs(wrap(b - heading_));
  const double near = a_nearer ? a : b, far = a_nearer ? b : a;
  return std::abs(wrap(near - ref)) <= 0.5 * kPi + kHeadingHysteresis ? near : far;
}



const GraspCandidate* ActionExecutor::matched_candidate(const WorldModel& w, int ring) const noexcept {
  if (!use_candidate_) return nullptr;
  const GraspCandidate* best = nullptr;
  double best_d = 1e9;
  for (int k = 0; k < w.candidate_count(ring); ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    const double d = std::abs(wrap(planar_angle(c.point - w.ring_centre(ring)) - candidate_angle_));
    if (d < best_d) {
      best_d = d;
      best = &c;
    }
  }
  return best;
}

Vec3 ActionExecutor::grasp_point(const WorldModel& w, int ring) const noexcept {
  const GraspCandidate* c = matched_candidate(w, ring);
  return c ? c->point : w.ring_grasp(ring);
}

Status ActionExecutor::select_candidate(const WorldModel& w, int ring, int32_t failures) noexcept {
  use_candidate_ = false;
  const int n = w.candidate_count(ring);
  if (n <= 0) return Status::kOk;  // no candidates offered: the percept's grasp point
  // Usable: not found unreachable by a robot-side check, and its grasp inside the workspace (a
  // ring pushed to the workspace's edge by a missed grasp has candidates on either side of it:
  // taking one beyond the edge stopped the task with others in reach). The (failures)-th usable,
  // in order.
  // When the check passed any, only those it passed: one it never looked at (it stops after
  // want_reachable passed) is no choice beside them (after a missed grasp, the next in order was
  // an unchecked one, taken with the radial heading, and the inner finger came down on the peg the
  // ring was around: Monte Carlo board seed 777000 episode 2).
  bool any_passed = false;
  for (int k = 0; k < n; ++k) any_passed = any_passed || (w.candidate(ring, k).checked && w.candidate(ring, k).reachable);
  auto usable = [&](const GraspCandidate& c) {
    return !(c.checked && !c.reachable) && (!any_passed || c.checked) && grasp_inside(c);
  };
  int count = 0, passed = 0;
  for (int k = 0; k < n; ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    passed += (c.checked && !c.reachable) ? 0 : 1;
    count += usable(c) ? 1 : 0;
  }
  if (count == 0) return passed > 0 ? Status::kOutOfWorkspace : Status::kRingOutOfReach;
  int want = failures % count;
  for (int k = 0; k < n; ++k) {
    const GraspCandidate& c = w.candidate(ring, k);
    if (!usable(c)) continue;
    if (want-- == 0) {
      use_candidate_ = true;
      candidate_angle_ = planar_angle(c.point - w.ring_centre(ring));
      return Status::kOk;
    }
  }
  return Status::kRingOutOfReach;
}


bool ActionExecutor::grasp_inside(const GraspCandidate& c) const noexcept {
  const ControllerSettings& s = config_->settings;
  Vec3 g = c.point;
  g.z() = std::fmax(g.z(), s.limits.table_height + s.motion.min_grasp_height);
  return inside(g, s.limits.workspace_min, s.limits.workspace_max);
}

Vec3 ActionExecutor::grasp_goal(const WorldModel& w, int ring) const noexcept {
  const ControllerSettings& s = config_->settings;
  Vec3 g = grasp_point(w, ring);
  g.z() = std::fmax(g.z(), s.limits.table_height + s.motion.min_grasp_height);
  return g;
}

Vec3 ActionExecutor::release_goal(const WorldModel& w, int ring) const noexcept {
  // Centre the ring over its peg: keep the grasp point's offset from the ring centre (seen before
  // the fingers came close and hid the ring), the ring's bottom release_clearance above the peg's
  // top; the fingers hold the tube at its centre height, one tube radius above the ring's bottom.
  const ControllerSettings& s = config_->settings;
  Vec3 g = w.peg_top(ring) + Vec3(grasp_offset_.x(), grasp_offset_.y(), 0.0);
  g.z() = w.peg_top(ring).z() + s.motion.release_clearance + s.task.ring_minor_radius;
  return g;
}

void ActionExecutor::aim_at_ring(const WorldModel& w, int ring) noexcept {
  // The fingers close across the tube: the closing axis along the ring's radius at the grasp point.
  // A candidate the robot-side check passed comes with the heading it passed with.
  const GraspCandidate* c = matched_candidate(w, ring);
  if (c && c->checked && c->reachable) {
    heading_ = c->heading;
  } else {
    const Vec3 point = grasp_point(w, ring);
    const Vec3 r = point - w.ring_centre(ring);
    if (std::hypot(r.x(), r.y()) < 1e-6) return;
    heading_ = choose_heading(std::atan2(-r.x(), r.y()), point);
  }
  desired_.orientation = tool_down(heading_);
}

Status ActionExecutor::start_dmp(DmpRollout* rollout, const Vec3& goal, double tau, const ObstacleField* field) noexcept {
  active_ = rollout;
  goal_ = goal;
  motion_start_ = desired_.position;
  dmp_prev_ = dmp_next_ = desired_.position;
  dmp_time_ns_ = 0;
  dmp_done_ = false;
  // The whole pose: from the orientation the robot was last sent to the one the caller set
  // (desired_.orientation: the fingers' heading for this motion), the wrist as the gesture learned.
  dmp_final_q_ = desired_.orientation;
  dmp_start_q_ = setpoint_q_;
  dmp_target_q_ = wrist_way(desired_.position, setpoint_q_, goal, dmp_final_q_);
  dmp_prev_q_ = dmp_next_q_ = setpoint_q_;
  const Status s = rollout->start(Pose{desired_.position, setpoint_q_}, Pose{goal, dmp_target_q_}, tau);
  if (s == Status::kConverged) {
    dmp_done_ = true;
    phase_ = MotionPhase::kApproach;
    return Status::kOk;
  }
  if (!is_ok(s)) return s;
  phase_ = MotionPhase::kDmp;
  const Status st = rollout->step(field);
  clamped_mask_ |= rollout->clamped_mask();
  if (!is_ok(st)) return st;
  dmp_next_ = rollout->position();
  dmp_next_q_ = rollout->orientation();
  dmp_done_ = rollout->converged();
  return Status::kOk;
}

Status ActionExecutor::start_carry(const ObstacleField* field) noexcept {
  // The DMP ends above the peg, clear of every potential (the target peg's too); the ring then
  // goes straight down over its peg.
  const ControllerSettings& s = config_->settings;
  const double tau = s.motion.carry_tau > 0 ? s.motion.carry_tau : gesture_duration();
  return start_dmp(gesture_rollout(), release_ + Vec3(0, 0, s.motion.prerelease_height), tau, field);
}

double ActionExecutor::hand_reach() const noexcept {
  const ObstacleSettings& o = config_->settings.obstacles;
  return o.hand_radius > 0 ? o.hand_half_span + o.hand_clearance : o.finger_radius;
}

double ActionExecutor::clear_height(const WorldModel& w, const Vec3& from, const Vec3& to) const noexcept {
  double h = -std::numeric_limits<double>::infinity();
  if (!w.pegs_calibrated()) return h;
  const ObstacleSettings& o = config_->settings.obstacles;
  const double reach = hand_reach();
  const double dx = to.x() - from.x(), dy = to.y() - from.y();
  const double len2 = dx * dx + dy * dy;
  for (int i = 0; i < w.place_count(); ++i) {
    const Vec3& top = w.place_top(i);
    // Distance in the plane from the peg's axis to the segment from -> to.
    double t = len2 > 0 ? ((top.x() - from.x()) * dx + (top.y() - from.y()) * dy) / len2 : 0.0;
    t = std::fmin(1.0, std::fmax(0.0, t));
    const double d = std::hypot(from.x() + t * dx - top.x(), from.y() + t * dy - top.y());
    if (d < reach) h = std::fmax(h, top.z() + o.top_margin);
  }
  return h;
}

Status ActionExecutor::start_clear(DmpRollout* rollout, const Vec3& goal, double tau, const WorldModel& w,
                                   const ObstacleField* field) noexcept {
  pending_ = nullptr;
  const ControllerSettings& s = config_->settings;
  const double h = std::fmin(clear_height(w, desired_.position, goal), s.limits.workspace_max.z());
  if (desired_.position.z() < h - s.motion.arrive_tolerance) {
    pending_ = rollout;
    pending_goal_ = goal;
    pending_tau_ = tau;
    active_ = nullptr;
    goal_ = Vec3(desired_.position.x(), desired_.position.y(), h);
    phase_ = MotionPhase::kLift;
    return Status::kOk;
  }
  return start_dmp(rollout, goal, tau, field);
}

DmpRollout* ActionExecutor::gesture_rollout() noexcept {
  const int g = config_->rules.actions[static_cast<std::size_t>(action_)].gesture;
  return g >= 0 && g < config_->gesture_count ? &gestures_[static_cast<std::size_t>(g)] : &straight_;
}

double ActionExecutor::gesture_duration() const noexcept {
  const int g = config_->rules.actions[static_cast<std::size_t>(action_)].gesture;
  return g >= 0 && g < config_->gesture_count ? config_->gestures[static_cast<std::size_t>(g)].mean_duration
                                              : config_->settings.motion.start_tau;
}

Status ActionExecutor::look_from(const Vec3& position, const WorldModel& w, const ObstacleField* field) noexcept {
  looking_ = true;
  return start_clear(&straight_, position, config_->settings.motion.start_tau, w, field);
}

Status ActionExecutor::enter(ActionId action, int8_t ring, const WorldModel& w, const ObstacleField* field,
                             int32_t grasp_failures) noexcept {
  const ControllerSettings& s = config_->settings;
  if (action < 0 || action >= config_->rules.action_count) return Status::kNoAction;
  looking_ = false;
  const ActionMotion was = motion_;
  action_ = action;
  pending_ = nullptr;
  motion_ = config_->rules.actions[static_cast<std::size_t>(action)].motion;
  ring_ = ring;
  switch (motion_) {
    case ActionMotion::kToStart:
      gripper_ = GripperAction::kOpen;
      heading_ = choose_heading(s.motion.start_heading, s.motion.start_position);
      desired_.orientation = tool_down(heading_);
      return start_clear(&straight_, s.motion.start_position, s.motion.start_tau, w, field);
    case ActionMotion::kGrasp: {
      gripper_ = GripperAction::kOpen;
      if (ring < 0 || !w.ring_seen(ring)) return Status::kNoAction;
      if (const Status c = select_candidate(w, ring, grasp_failures); c != Status::kOk) return c;
      const Vec3 g = grasp_goal(w, ring);
      if (!inside(g, s.limits.workspace_min, s.limits.workspace_max)) return Status::kOutOfWorkspace;
      take_grasp(w, g);
      const double tau = s.motion.grasp_tau > 0 ? s.motion.grasp_tau : gesture_duration();
      return start_clear(gesture_rollout(), pregrasp_goal(w, g), tau, w, field);
    }
    case ActionMotion::kPlace: {
      gripper_ = GripperAction::kClose;
      if (ring < 0 || !w.pegs_calibrated()) return Status::kNoAction;
      const Vec3 g = release_goal(w, ring);
      if (!inside(g, s.limits.workspace_min, s.limits.workspace_max)) return Status::kOutOfWorkspace;
      release_ = g;
      corrections_ = 0;
      if (s.motion.lift_height > 0) {
        // First straight up off the table, then the gesture. A ring taken from around a peg (its
        // centre within its radius of the peg's axis, below the top) comes up centred on that peg:
        // the lift also moves it over by its offset from the axis, so that a tube resting against
        // the peg draws away from it instead of dragging up along it (a ring dropped back around a
        // peg, its tube 1 mm from it: Monte Carlo episodes on the 12-peg board).
        active_ = nullptr;
        goal_ = desired_.position + Vec3(0, 0, s.motion.lift_height);
        const Vec3 c = w.ring_centre(ring);
        double nearest = s.task.ring_major_radius[static_cast<std::size_t>(ring)];
        for (int j = 0; j < w.place_count(); ++j) {
          const Vec3& top = w.place_top(j);
          const double d = std::hypot(top.x() - c.x(), top.y() - c.y());
          if (d < nearest && c.z() < top.z()) {
            nearest = d;
            goal_.x() = desired_.position.x() + (top.x() - c.x());
            goal_.y() = desired_.position.y() + (top.y() - c.y());
          }
        }
        phase_ = MotionPhase::kLift;
        return Status::kOk;
      }
      return start_carry(field);
    }
    case ActionMotion::kRelease:
      // The fingers open on the ring they held (carrying) or missed (grasping); the tool then
      // backs straight up, out of the camera's way and clear of the ring.
      if (ring >= 0) {
        released_lifted_ = was == ActionMotion::kPlace;
        release_ns_ = now_ns_;
        released_ring_ = ring;
      }
      gripper_ = GripperAction::kOpen;
      active_ = nullptr;
      goal_ = desired_.position + Vec3(0, 0, config_->settings.motion.retreat_height);
      phase_ = MotionPhase::kRetreat;
      return Status::kOk;
    case ActionMotion::kFinish:
      // Back to the start location: out of the camera's way, so that it sees the last ring placed.
      gripper_ = GripperAction::kOpen;
      return start_clear(&straight_, s.motion.start_position, s.motion.start_tau, w, field);
    case ActionMotion::kAbort:
      gripper_ = GripperAction::kOpen;
      phase_ = MotionPhase::kHold;
      active_ = nullptr;
      return Status::kOk;
  }
  return Status::kNoAction;
}

Vec3 ActionExecutor::pregrasp_goal(const WorldModel& w, const Vec3& grasp) const noexcept {
  // pregrasp_height above the grasp point; but above every peg the hand could touch on the way
  // down (a peg within the hand's reach of the grasp point: top_margin over its top): the DMP
  // then ends over the peg's top, and the straight descent goes down beside it, between two poses
  // the robot-side check found free, instead of the gesture sweeping the hand into it.
  const ControllerSettings& s = config_->settings;
  Vec3 g = grasp + Vec3(0, 0, s.motion.pregrasp_height);
  if (!w.pegs_calibrated()) return g;
  const ObstacleSettings& o = s.obstacles;
  const double reach = hand_reach();
  for (int i = 0; i < w.place_count(); ++i) {
    const Vec3& top = w.place_top(i);
    if (std::hypot(top.x() - grasp.x(), top.y() - grasp.y()) < reach) g.z() = std::fmax(g.z(), top.z() + o.top_margin);
  }
  return g;
}

Status ActionExecutor::follow_target(const WorldModel& w) noexcept {
  // Not once the fingers are close above the ring: there they hide it from the camera, and a fit
  // of what is left of it is no reason to move. Nor for jumps no pushed ring makes.
  const ControllerSettings& s = config_->settings;
  if (motion_ != ActionMotion::kGrasp || ring_ < 0) return Status::kOk;
  if (phase_ != MotionPhase::kDmp && phase_ != MotionPhase::kApproach) return Status::kOk;
  // Whatever the view, a refusal of the point the descent is set to go to is kept (arrive()).
  note_refusal(w);
  if ((desired_.position - grasp_point(w, ring_)).norm() < s.perception.freeze_distance) return Status::kOk;
  // Nor on a percept that saw a ring in part: the hand coming over a ring hides some of it, and
  // the fit of the rest landed 5 cm off (the grasp then went to the wrong side of the tube, and
  // the ring was let go beside its peg).
  if (!w.ring_seen_whole(ring_)) return Status::kOk;
  // A moved ring is followed to the candidate at the old one's angle around it; when the check
  // refused that one, or left it unchecked while it passed others, to the first it passed instead
  // (followed onto a refused point, and onto an unchecked one beside a peg, the hand went down
  // into the peg: the descent goes where the goal froze, and the hand hides the ring by then).
  const double angle_before = candidate_angle_;
  const GraspCandidate* m = matched_candidate(w, ring_);
  if (m && !(m->checked && m->reachable) && has_reachable(w, ring_)) {
    for (int k = 0; k < w.candidate_count(ring_); ++k) {
      const GraspCandidate& c = w.candidate(ring_, k);
      if (!(c.checked && c.reachable) || !grasp_inside(c)) continue;
      candidate_angle_ = planar_angle(c.point - w.ring_centre(ring_));
      break;
    }
  }
  const Vec3 grasp = grasp_goal(w, ring_);
  const Vec3 g = pregrasp_goal(w, grasp);
  const double jump = (g - goal_).norm();
  if (!(jump > s.perception.goal_update_distance && jump < s.perception.max_goal_jump)) {
    candidate_angle_ = angle_before;
    return Status::kOk;
  }
  if (!inside(grasp, s.limits.workspace_min, s.limits.workspace_max)) return Status::kOutOfWorkspace;
  goal_ = g;
  take_grasp(w, grasp);
  if (phase_ == MotionPhase::kDmp) {
    active_->set_goal(g);
    dmp_final_q_ = desired_.orientation;  // the fingers' new heading (take_grasp)
    dmp_target_q_ = wrist_way(motion_start_, dmp_start_q_, g, dmp_final_q_);
    active_->set_goal_orientation(dmp_target_q_);
    dmp_done_ = active_->converged();
  }
  return Status::kOk;
}

Status ActionExecutor::step_dmp(int64_t& left_ns, const ObstacleField* field) noexcept {
  dmp_time_ns_ += left_ns;
  left_ns = 0;
  while (dmp_time_ns_ >= kDmpStepNs) {
    if (dmp_done_) {  // the last sample is reached: the rest of the tick is the straight approach
      left_ns = dmp_time_ns_ - kDmpStepNs;
      dmp_time_ns_ = 0;
      desired_.position = dmp_next_;
      desired_.orientation = dmp_final_q_;  // the DMP is within its tolerance of dmp_target_q_: the filter turns the rest
      phase_ = MotionPhase::kApproach;
      return Status::kOk;
    }
    dmp_time_ns_ -= kDmpStepNs;
    dmp_prev_ = dmp_next_;
    dmp_prev_q_ = dmp_next_q_;
    const Status s = active_->step(field);
    clamped_mask_ |= active_->clamped_mask();
    if (s == Status::kStepLimit && (active_->position() - goal_).norm() <= kStepLimitReach) {
      // Held short of its goal by the potentials (a goal near an obstacle): close enough for the
      // straight approach to finish.
      dmp_next_ = active_->position();
      dmp_next_q_ = active_->orientation();
      dmp_done_ = true;
      continue;
    }
    if (!is_ok(s)) return s;
    dmp_next_ = active_->position();
    dmp_next_q_ = active_->orientation();
    dmp_done_ = active_->converged();
  }
  const double f = static_cast<double>(dmp_time_ns_) / static_cast<double>(kDmpStepNs);
  const Vec3 before = desired_.position;
  desired_.position = dmp_prev_ + (dmp_next_ - dmp_prev_) * f;
  desired_.orientation = dmp_prev_q_.slerp(f, dmp_next_q_);
  keep_in_bounds(before);
  return Status::kOk;
}

void ActionExecutor::keep_in_bounds(const Vec3& before) noexcept {
  // A DMP never dips below the lower of its two ends (a gesture scaled to a long move, or a
  // potential pushing down, would take the fingers into the table: the set-point, held to its
  // acceleration limits, then overshoots any floor), nor the fingertips lower than they grasp.
  const ControllerSettings& s = config_->settings;
  // A floor that rose under the tool (a goal raised over a peg mid-gesture) holds it where it is
  // rather than lifting it there in one tick (a 5 cm jump, then a velocity-limit stop): the DMP
  // climbs to its new goal by itself.
  const double ends = std::fmin(std::fmin(motion_start_.z(), goal_.z()), before.z());
  const double floor = std::fmax(ends, s.limits.table_height + s.motion.min_grasp_height);
  desired_.position.z() = std::fmax(desired_.position.z(), floor);
  // Nor does it leave the workspace: a gesture started from a look aside (high, near the robot)
  // overshot its top, and the filter's check stopped the task with out_of_workspace. Goals outside
  // it are refused when set; a gesture on its way between two inside runs along its boundary (one
  // that began outside, the robot started there, is not pulled in by more than it moves).
  const Vec3 lo = s.limits.workspace_min.cwiseMin(before), hi = s.limits.workspace_max.cwiseMax(before);
  desired_.position = desired_.position.cwiseMax(lo).cwiseMin(hi);
}

bool ActionExecutor::straight(double dt) noexcept {
  const Vec3 d = goal_ - desired_.position;
  const double dist = d.norm();
  const double speed = std::fmin(config_->settings.motion.approach_speed, std::sqrt(2.0 * kStraightDeceleration * dist));
  const double step = speed * dt;
  if (dist > step) {
    desired_.position += d * (step / dist);
    return false;
  }
  desired_.position = goal_;
  return true;
}

bool ActionExecutor::aimed(const Pose& setpoint) const noexcept {
  return angle_between(setpoint.orientation, desired_.orientation) <= config_->settings.motion.aim_tolerance;
}

bool ActionExecutor::arrived(const Vec3& measured) const noexcept {
  return (measured - goal_).norm() <= config_->settings.motion.arrive_tolerance;
}

void ActionExecutor::take_grasp(const WorldModel& w, const Vec3& grasp) noexcept {
  aim_at_ring(w, ring_);
  grasp_offset_ = grasp_point(w, ring_) - w.ring_centre(ring_);
  grasp_target_ = grasp;
  target_angle_ = planar_angle(grasp - w.ring_centre(ring_));
  target_refused_ = false;
  note_refusal(w);
}

bool ActionExecutor::at_target(const GraspCandidate& c) const noexcept {
  return std::hypot(c.point.x() - grasp_target_.x(), c.point.y() - grasp_target_.y()) < kSamePoint;
}

void ActionExecutor::note_refusal(const WorldModel& w) noexcept {
  for (int k = 0; k < w.candidate_count(ring_); ++k) {
    const GraspCandidate& c = w.candidate(ring_, k);
    if (c.checked && !c.reachable && at_target(c) &&
        std::abs(wrap(planar_angle(c.point - w.ring_centre(ring_)) - target_angle_)) < kSameDirection)
      target_refused_ = true;
  }
}

bool ActionExecutor::has_reachable(const WorldModel& w, int ring) noexcept {
  for (int k = 0; k < w.candidate_count(ring); ++k)
    if (w.candidate(ring, k).checked && w.candidate(ring, k).reachable) return true;
  return false;
}

bool ActionExecutor::reaim(const WorldModel& w) noexcept {
  for (int k = 0; k < w.candidate_count(ring_); ++k) {
    const GraspCandidate& c = w.candidate(ring_, k);
    if (!(c.checked && c.reachable) || !grasp_inside(c)) continue;
    if (target_refused_ && at_target(c)) continue;
    use_candidate_ = true;
    candidate_angle_ = planar_angle(c.point - w.ring_centre(ring_));
    const Vec3 grasp = grasp_goal(w, ring_);
    const Vec3 pre = pregrasp_goal(w, grasp);
    goal_ = Vec3(pre.x(), pre.y(), std::fmax(pre.z(), desired_.position.z()));
    take_grasp(w, grasp);
    phase_ = MotionPhase::kApproach;  // over at this height, turning to the new heading; then down
    return true;
  }
  return false;
}

Status ActionExecutor::arrive(int64_t now_ns, const WorldModel& w) noexcept {
  switch (phase_) {
    case MotionPhase::kApproach:
      if (looking_) {
        phase_ = MotionPhase::kHold;  // where it looks from: the action goes on from here
      } else if (motion_ == ActionMotion::kGrasp && ring_ >= 0) {
        // The robot-side check found the point the pre-grasp was set over unreachable since (its
        // ring moved, and the check of the new place came after the goal froze): not down onto it
        // (the hand went into a peg), but over to the first candidate that passed, at no lower
        // height, then down; none passed: out of reach.
        // Nor onto one the check did not pass while another passed: a ring moved during the approach
        // takes the candidate at the old one's angle around it, which the check may have left
        // unchecked (it stops after want_reachable passed), and the hand went down into a peg.
        // And whatever the view, not onto a point the check refused on any percept since the
        // pre-grasp was set over it (a candidate within kSamePoint of it): the hand over the ring
        // hides part of it, and waiting for a whole view sent it down where the check had said no
        // (a Monte Carlo episode: the palm against a peg). A refusal of another point, at the same
        // angle around a part fit landed centimetres off, is no verdict on this one (taken as one,
        // it stopped the task with the ring in reach), nor a refusal at this point of another
        // pose: a candidate of a part fit 6 cm off, at a right angle around that fit (with DMPs
        // learned from one demonstration, a Monte Carlo episode stopped so with the ring in reach).
        const GraspCandidate* c = matched_candidate(w, ring_);
        note_refusal(w);
        if (target_refused_ ||
            (c && !(c->checked && c->reachable) && w.ring_seen_whole(ring_) && (c->checked || has_reachable(w, ring_))))
          return reaim(w) ? Status::kOk : Status::kRingOutOfReach;
        phase_ = MotionPhase::kDescend;  // above the ring: now straight down onto the tube
        // Onto the point the pre-grasp was set over, not one recomputed here: the hand above the
        // ring hides part of it (the freeze distance), and a fit of the rest, or another candidate
        // matched to it, put the fingers on the far side of the tube (the ring, held where it was
        // not believed to be, was let go 5 cm beside its peg).
        goal_ = grasp_target_;
      } else if (motion_ == ActionMotion::kPlace) {
        phase_ = MotionPhase::kDescend;  // above the peg: now straight down to the release point
        goal_ = release_;
      } else {
        phase_ = MotionPhase::kHold;
      }
      break;
    case MotionPhase::kDescend:
      if (motion_ == ActionMotion::kGrasp) {
        phase_ = MotionPhase::kClose;
        gripper_ = GripperAction::kClose;
      } else if (motion_ == ActionMotion::kPlace) {
        phase_ = MotionPhase::kSettle;
        settle_start_ns_ = now_ns;
        samples_ = 0;
        sample_time_ = -1;
      } else {
        phase_ = MotionPhase::kHold;
      }
      break;
    case MotionPhase::kCorrect:
      phase_ = MotionPhase::kSettle;
      settle_start_ns_ = now_ns;
      break;
    default:
      break;
  }
  return Status::kOk;
}

Status ActionExecutor::advance(int64_t dt_ns, int64_t now_ns, const Pose& setpoint, const Pose& measured_pose,
                               const WorldModel& w, const ObstacleField* field) noexcept {
  const Vec3& measured = measured_pose.position;
  const Quat& measured_q = measured_pose.orientation;
  now_ns_ = now_ns;
  setpoint_q_ = setpoint.orientation;
  int64_t left = dt_ns;
  if (phase_ == MotionPhase::kDmp) {
    // Phase stopping (Ijspeert et al. 2013): the DMP's clock slows while the set-point, held to
    // the speed and acceleration limits, lags behind it (a long move, a potential's push), and
    // stops at kLagStop of max_lag; the motion then stays within the limits instead of
    // running ahead into a velocity-limit stop.
    // The same on the robot's side (Ijspeert's phase stopping proper, on the measured pose): an
    // arm trailing its set-point by centimetres takes a path of its own, joint-space straight
    // rather than the gesture's (a hand cut the corner into a peg 3 cm behind a fast descent).
    const LimitSettings& l = config_->settings.limits;
    const double lag = (desired_.position - setpoint.position).norm(), max_lag = l.max_lag;
    const double trail = (measured - setpoint.position).norm();
    const double turn = std::fmax(angle_between(desired_.orientation, setpoint.orientation),
                                  angle_between(measured_q, setpoint.orientation));
    const double slow = std::fmin(std::fmin(std::clamp((kLagStop * max_lag - lag) / ((kLagStop - kLagSlow) * max_lag), 0.0, 1.0),
                                            std::clamp((l.robot_lag_stop - trail) / (l.robot_lag_stop - l.robot_lag_slow), 0.0, 1.0)),
                                  std::clamp((kTurnLagStop - turn) / (kTurnLagStop - kTurnLagSlow), 0.0, 1.0));
    left = static_cast<int64_t>(std::llround(static_cast<double>(left) * slow));
    const Status s = step_dmp(left, field);
    if (!is_ok(s)) return s;
  }
  switch (phase_) {
    case MotionPhase::kApproach:
    case MotionPhase::kDescend:
    case MotionPhase::kCorrect:
      if (straight(seconds(left)) && aimed(setpoint) && arrived(measured)) {
        const Status a = arrive(now_ns, w);
        if (a != Status::kOk) {
          phase_ = MotionPhase::kHold;
          return a;
        }
      }
      break;
    case MotionPhase::kRetreat:
      if (straight(seconds(left))) phase_ = MotionPhase::kHold;
      break;
    case MotionPhase::kLift:
      if (straight(seconds(left)) && arrived(measured)) {
        if (pending_ == nullptr) return start_carry(field);
        DmpRollout* const r = pending_;
        pending_ = nullptr;
        return start_dmp(r, pending_goal_, pending_tau_, field);
      }
      break;
    case MotionPhase::kOpen:
      // The fingers open and the tool backs straight up, off the ring and out of the camera's way; the
      // next action starts from wherever this got to.
      straight(seconds(left));
      break;
    case MotionPhase::kSettle: {
      // Release when a percept taken after the arm settled shows the ring centred over its peg.
      // Otherwise move by the error seen (at most max_corrections times, at most max_correction):
      // but only when two fresh percepts agree on it (a held ring is half hidden by the fingers: one
      // fit may be off), else release as it is after kSettleSamples percepts or the timeout.
      const PlacementSettings& p = config_->settings.placement;
      const int64_t seen = ring_ >= 0 ? w.ring_time(ring_) : -1;
      bool release = now_ns - settle_start_ns_ > p.settle_timeout_ns;
      bool confirmed = false;  // a fresh percept showed the ring centred over its peg
      if (seen >= settle_start_ns_ + p.settle_ns && seen != sample_time_) {
        sample_time_ = seen;
        const Vec3 e = w.ring_peg_offset(ring_);
        ++samples_;
        if (e.norm() <= p.settle_tolerance || corrections_ >= p.max_corrections) {
          release = true;
          confirmed = e.norm() <= p.settle_tolerance;
          sample_error_ = e;
        } else if (samples_ > 1 && (e - sample_error_).norm() <= kSettleAgreement) {
          const Vec3 mean = 0.5 * (e + sample_error_);
          if (mean.norm() < p.max_correction) {
            goal_ -= mean;
            ++corrections_;
            samples_ = 0;
            phase_ = MotionPhase::kCorrect;
            break;
          }
          release = true;  // an error no slip in the fingers makes: perception, not placement
        } else {
          sample_error_ = e;
          release = release || samples_ >= kSettleSamples;
        }
      }
      if (release) {
        gripper_ = GripperAction::kOpen;
        phase_ = MotionPhase::kOpen;
        goal_ = desired_.position + Vec3(0, 0, config_->settings.motion.retreat_height);  // up while the fingers open
        release_ns_ = now_ns;
        released_ring_ = ring_;
        released_lifted_ = true;
        // Released where it should thread onto its peg; not so when the last percept showed it further
        // off the peg's axis than a threaded ring can be.
        release_confirmed_ = confirmed || samples_ == 0 || sample_error_.norm() <= config_->settings.perception.on_peg_radius;
      }
      break;
    }
    default:
      break;
  }
  return Status::kOk;
}

}  // namespace surgauto::core
