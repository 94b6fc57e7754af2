// The motion of each action, phase by phase (action_executor.hpp): the phase table and its
// dispatcher, and the moves. Set-up is in controller_setup.cpp.
#include "surgauto/core/action_executor.hpp"

#include <algorithm>
#include <cmath>

namespace surgauto::core {
namespace {

/// m/s^2: straight moves slow down into their goal at this deceleration, so that the filtered
/// set-point does not overshoot it (by v / (e sqrt(Kv Kp)) after an abrupt stop).
constexpr double kStraightDeceleration = 0.5;
/// m: a DMP that reaches its step limit this close to its goal (held off by a potential) hands
/// over to the straight approach; further away it is a stop (kStepLimit).
constexpr double kStepLimitReach = 0.05;
/// Phase stopping: the DMP's clock runs at full speed while the set-point lags it by less than
/// kLagSlow of limits.max_lag, slows linearly above that and stops at kLagStop.
constexpr double kLagSlow = 0.4;
constexpr double kLagStop = 0.8;
/// rad: the same for the orientation (the set-point's, held to the filter's turn rate, or the
/// measured tool's, trailing the DMP's).
constexpr double kTurnLagSlow = 0.15;
constexpr double kTurnLagStop = 0.4;

constexpr uint8_t kGraspBit = motion_bit(ActionMotion::kGrasp);
constexpr uint8_t kPlaceBit = motion_bit(ActionMotion::kPlace);
constexpr uint8_t kReleaseBit = motion_bit(ActionMotion::kRelease);
constexpr uint8_t kAbortBit = motion_bit(ActionMotion::kAbort);
constexpr uint8_t kPushBit = motion_bit(ActionMotion::kPush);
constexpr uint8_t kOtherBits = static_cast<uint8_t>(kAllMotions & ~(kGraspBit | kPlaceBit | kLookBit | kPushBit));

using P = MotionPhase;
using E = PhaseEvent;
using F = PhaseEffect;

}  // namespace

// from, any phase, event, motions, to, effect
const std::array<PhaseTransition, 30> kPhaseTable{{
    {P::kIdle, true, E::kReset, kAllMotions, P::kIdle, F::kNone},
    {P::kIdle, true, E::kClimb, kAllMotions, P::kLift, F::kNone},
    {P::kIdle, true, E::kDmpStarted, kAllMotions, P::kDmp, F::kFirstDmpStep},
    {P::kIdle, true, E::kDmpDone, kAllMotions, P::kApproach, F::kNone},
    {P::kIdle, true, E::kRetreat, kReleaseBit, P::kRetreat, F::kNone},
    {P::kIdle, true, E::kHalt, kAbortBit, P::kHold, F::kNone},
    {P::kLift, false, E::kArrived, kAllMotions, P::kLift, F::kBeginMove},
    {P::kApproach, false, E::kArrived, kLookBit, P::kHold, F::kNone},
    {P::kApproach, false, E::kArrived, kGraspBit, P::kDescend, F::kDescendToGrasp},
    {P::kApproach, false, E::kRefused, kGraspBit, P::kApproach, F::kNone},
    {P::kApproach, false, E::kLost, kGraspBit, P::kHold, F::kNone},
    {P::kApproach, false, E::kArrived, kPlaceBit, P::kDescend, F::kDescendToRelease},
    {P::kApproach, false, E::kArrived, kPushBit, P::kDescend, F::kDescendIntoRing},
    {P::kApproach, false, E::kArrived, kOtherBits, P::kHold, F::kNone},
    {P::kDescend, false, E::kArrived, kGraspBit, P::kClose, F::kCloseGripper},
    {P::kDescend, false, E::kBlocked, kGraspBit, P::kClose, F::kCloseWhereBlocked},
    {P::kClose, false, E::kCloseStalled, kGraspBit, P::kBackOff, F::kBackOffClosing},
    {P::kBackOff, false, E::kArrived, kGraspBit, P::kHold, F::kNone},
    {P::kDescend, false, E::kArrived, kPlaceBit, P::kSettle, F::kStartSettle},
    {P::kDescend, false, E::kArrived, kOtherBits | kLookBit, P::kHold, F::kNone},
    {P::kDescend, false, E::kArrived, kPushBit, P::kPush, F::kDrag},
    {P::kDescend, false, E::kBlocked, kPushBit, P::kRise, F::kRiseClosed},
    {P::kPush, false, E::kArrived, kPushBit, P::kRise, F::kRiseClosed},
    {P::kPush, false, E::kBlocked, kPushBit, P::kRise, F::kRiseClosed},
    {P::kRise, false, E::kArrived, kPushBit, P::kHold, F::kOpenAfterPush},
    {P::kSettle, false, E::kOffPeg, kPlaceBit, P::kCorrect, F::kCorrect},
    {P::kSettle, false, E::kSettled, kPlaceBit, P::kOpen, F::kLetGo},
    {P::kSettle, false, E::kTimeout, kPlaceBit, P::kOpen, F::kLetGo},
    {P::kCorrect, false, E::kArrived, kPlaceBit, P::kSettle, F::kRestartSettle},
    {P::kRetreat, false, E::kArrived, kAllMotions, P::kHold, F::kNone},
}};

const PhaseTransition* find_transition(MotionPhase from, PhaseEvent event, uint8_t motion) noexcept {
  for (const PhaseTransition& t : kPhaseTable)
    if ((t.any_phase || t.from == from) && t.event == event && (t.motions & motion) != 0) return &t;
  return nullptr;
}

const char* phase_name(MotionPhase p) noexcept {
  switch (p) {
    case P::kIdle: return "idle";
    case P::kDmp: return "dmp";
    case P::kApproach: return "approach";
    case P::kDescend: return "descend";
    case P::kClose: return "close";
    case P::kSettle: return "settle";
    case P::kCorrect: return "correct";
    case P::kOpen: return "open";
    case P::kHold: return "hold";
    case P::kRetreat: return "retreat";
    case P::kLift: return "lift";
    case P::kBackOff: return "back off";
    case P::kPush: return "push";
    case P::kRise: return "rise";
  }
  return "?";
}

const char* event_name(PhaseEvent e) noexcept {
  switch (e) {
    case E::kReset: return "reset";
    case E::kClimb: return "climb";
    case E::kDmpStarted: return "dmp_started";
    case E::kDmpDone: return "dmp_done";
    case E::kArrived: return "arrived";
    case E::kRefused: return "refused";
    case E::kLost: return "lost";
    case E::kOffPeg: return "off_peg";
    case E::kSettled: return "settled";
    case E::kTimeout: return "timeout";
    case E::kRetreat: return "retreat";
    case E::kHalt: return "halt";
    case E::kBlocked: return "blocked";
    case E::kCloseStalled: return "close stalled";
  }
  return "?";
}

const char* effect_name(PhaseEffect e) noexcept {
  switch (e) {
    case F::kNone: return "-";
    case F::kFirstDmpStep: return "the DMP's first step";
    case F::kDescendToGrasp: return "goal: the grasp target";
    case F::kDescendToRelease: return "goal: the release point";
    case F::kCloseGripper: return "close the gripper";
    case F::kCloseWhereBlocked: return "goal: the tool where it stopped, arrive_tolerance up; close the gripper";
    case F::kStartSettle: return "the settle judge starts";
    case F::kRestartSettle: return "the settle judge starts again";
    case F::kCorrect: return "goal: moved by the judge's correction";
    case F::kLetGo: return "open the gripper, goal: retreat_height up (once the fingers read open), note the release";
    case F::kBeginMove: return "the move the climb was for begins";
    case F::kBackOffClosing: return "goal: retreat_height up; the fingers keep closing";
    case F::kDescendIntoRing: return "goal: the push's start, in the ring's hole";
    case F::kDrag: return "goal: the push's end";
    case F::kRiseClosed: return "goal: the tool where it is, retreat_height up; the fingers stay closed";
    case F::kOpenAfterPush: return "open the gripper, note the push's end";
  }
  return "?";
}

// --- the dispatcher ----------------------------------------------------------------------------

uint8_t ActionExecutor::route() const noexcept {
  if (looking_) return kLookBit;
  // A grasp has a ring (enter() refuses one without); without one its moves end like the others'.
  if (motion_ == ActionMotion::kGrasp && ring_ < 0) return motion_bit(ActionMotion::kToStart);
  return motion_bit(motion_);
}

Status ActionExecutor::fire(PhaseEvent e) noexcept {
  const PhaseTransition* t = find_transition(phase_, e, route());
  if (t == nullptr) return Status::kNoTransition;
  phase_ = t->to;
  blocked_since_ns_ = -1;
  if (phase_ == MotionPhase::kHold && !looking_) motion_done_ = true;
  return apply(t->effect);
}

Status ActionExecutor::apply(PhaseEffect effect) noexcept {
  switch (effect) {
    case F::kNone:
      return Status::kOk;
    case F::kFirstDmpStep: {
      const Status st = active_->step(field_);
      clamped_mask_ |= active_->clamped_mask();
      if (!is_ok(st)) return st;
      dmp_next_ = active_->position();
      dmp_next_q_ = active_->orientation();
      dmp_done_ = active_->converged();
      return Status::kOk;
    }
    case F::kDescendToGrasp:
      // Onto the point the pre-grasp was set over: the hand above the ring hides part of it, and
      // no later fit moves the descent.
      goal_ = target_.target();
      return Status::kOk;
    case F::kDescendToRelease:
      goal_ = release_;
      return Status::kOk;
    case F::kCloseGripper:
      gripper_ = GripperAction::kClose;
      close_since_ns_ = now_ns_;
      return Status::kOk;
    case F::kCloseWhereBlocked:
      // The set-point stops pressing the fingers onto what blocked them, then they close.
      goal_ = measured_ + Vec3(0.0, 0.0, config_->settings.motion.arrive_tolerance);
      desired_.position = goal_;
      gripper_ = GripperAction::kClose;
      close_since_ns_ = now_ns_;
      return Status::kOk;
    case F::kBackOffClosing:
      // Off what the pads stand on: in the air they close on nothing, which the rules judge.
      goal_ = desired_.position + Vec3(0, 0, config_->settings.motion.retreat_height);
      return Status::kOk;
    case F::kStartSettle:
      settle_.start(now_ns_);
      return Status::kOk;
    case F::kRestartSettle:
      settle_.restart(now_ns_);
      return Status::kOk;
    case F::kCorrect:
      goal_ -= settle_.correction();
      return Status::kOk;
    case F::kLetGo:
      gripper_ = GripperAction::kOpen;
      goal_ = desired_.position + Vec3(0, 0, config_->settings.motion.retreat_height);  // up once the fingers opened
      release_ns_ = now_ns_;
      open_since_ns_ = now_ns_;
      released_ring_ = ring_;
      released_lifted_ = true;
      release_confirmed_ = settle_.release_confirmed();
      return Status::kOk;
    case F::kDescendIntoRing:
      goal_ = push_.start;
      return Status::kOk;
    case F::kDrag:
      goal_ = push_.end;
      return Status::kOk;
    case F::kRiseClosed:
      // From where the tool is (a blocked descent or drag stops short of its goal), straight up.
      desired_.position = measured_;
      goal_ = measured_ + Vec3(0, 0, config_->settings.motion.retreat_height);
      return Status::kOk;
    case F::kOpenAfterPush:
      // Up and clear of the ring: the fingers open (inside the hole they would have lifted it). Where
      // it came to rest is what the next grasp rests on: a sighting from now on (released_ring).
      gripper_ = GripperAction::kOpen;
      release_ns_ = now_ns_;
      open_since_ns_ = now_ns_;
      released_ring_ = ring_;
      released_lifted_ = false;
      release_confirmed_ = false;
      return Status::kOk;
    case F::kBeginMove: {
      if (pending_ == nullptr) return begin_carry();
      DmpRollout* const r = pending_;
      pending_ = nullptr;
      return begin_dmp(r, pending_goal_, pending_tau_);
    }
  }
  return Status::kNoTransition;
}

// --- set-up and the actions' starts ------------------------------------------------------------

void ActionExecutor::reset(const Pose& start) noexcept {
  if (config_ != nullptr) {
    plan_.configure(config_->settings);
    target_.configure(plan_, config_->settings.perception, config_->settings.motion.max_reaims);
    settle_.configure(config_->settings.placement, config_->settings.perception.on_peg_radius);
  }
  action_ = config_ ? config_->rules.initial_action : ActionId{0};
  motion_ = ActionMotion::kToStart;
  ring_ = -1;
  looking_ = false;
  motion_done_ = false;
  fire(PhaseEvent::kReset);
  gripper_ = GripperAction::kOpen;
  desired_ = start;
  heading_ = finger_heading(start.orientation);
  goal_ = motion_start_ = start.position;
  active_ = nullptr;
  pending_ = nullptr;
  dmp_time_ns_ = 0;
  dmp_prev_ = dmp_next_ = start.position;
  setpoint_q_ = dmp_prev_q_ = dmp_next_q_ = dmp_target_q_ = dmp_final_q_ = dmp_start_q_ = start.orientation;
  dmp_done_ = false;
  release_ = Vec3::Zero();
  target_.reset();
  settle_.reset();
  release_ns_ = 0;
  released_ring_ = -1;
  released_lifted_ = false;
  release_confirmed_ = false;
  now_ns_ = 0;
  clamped_mask_ = 0;
  world_ = nullptr;
  field_ = nullptr;
}

Status ActionExecutor::begin_dmp(DmpRollout* rollout, const Vec3& goal, double tau) noexcept {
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
  dmp_target_q_ = plan_.wrist_way(desired_.position, setpoint_q_, goal, dmp_final_q_);
  dmp_prev_q_ = dmp_next_q_ = setpoint_q_;
  const Status s = rollout->start(Pose{desired_.position, setpoint_q_}, Pose{goal, dmp_target_q_}, tau);
  if (s == Status::kConverged) {
    dmp_done_ = true;
    return fire(PhaseEvent::kDmpDone);
  }
  if (!is_ok(s)) return s;
  return fire(PhaseEvent::kDmpStarted);
}

Status ActionExecutor::begin_carry() noexcept {
  // The DMP ends above the peg, clear of every potential; the ring then goes straight down.
  const ControllerSettings& s = config_->settings;
  const double tau = s.motion.carry_tau > 0 ? s.motion.carry_tau : gesture_duration();
  return begin_dmp(gesture_rollout(), release_ + Vec3(0, 0, s.motion.prerelease_height), tau);
}

Status ActionExecutor::begin_move(DmpRollout* rollout, const Vec3& goal, double tau) noexcept {
  pending_ = nullptr;
  double h = 0.0;
  if (plan_.needs_climb(*world_, desired_.position, goal, h)) {
    pending_ = rollout;
    pending_goal_ = goal;
    pending_tau_ = tau;
    active_ = nullptr;
    goal_ = Vec3(desired_.position.x(), desired_.position.y(), h);
    return fire(PhaseEvent::kClimb);
  }
  return begin_dmp(rollout, goal, tau);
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
  world_ = &w;
  field_ = field;
  looking_ = true;
  return begin_move(&straight_, position, config_->settings.motion.start_tau);
}

void ActionExecutor::take_grasp(const Vec3& grasp) noexcept {
  if (target_.aim(*world_, ring_, heading_, heading_)) desired_.orientation = tool_down(heading_);
  target_.take(*world_, ring_, grasp);
}

Status ActionExecutor::enter(ActionId action, int8_t ring, const WorldModel& w, const ObstacleField* field,
                             int32_t grasp_failures) noexcept {
  const ControllerSettings& s = config_->settings;
  if (action < 0 || action >= config_->rules.action_count) return Status::kNoAction;
  // A look aside is no action of its own: look_from() runs it beside the current one.
  if (config_->rules.actions[static_cast<std::size_t>(action)].motion == ActionMotion::kLookAside) return Status::kNoAction;
  const ActionMotion next = config_->rules.actions[static_cast<std::size_t>(action)].motion;
  if (next == ActionMotion::kPush) {
    // Planned before anything changes: a push that cannot begin leaves the executor as it was.
    if (ring < 0 || !w.ring_seen(ring) || !w.pegs_calibrated()) return Status::kNoAction;
    if (!plan_.plan_push(w, ring, push_)) return Status::kRingOutOfReach;
  }
  world_ = &w;
  field_ = field;
  looking_ = false;
  motion_done_ = false;
  const ActionMotion was = motion_;
  action_ = action;
  pending_ = nullptr;
  motion_ = next;
  ring_ = ring;
  switch (motion_) {
    case ActionMotion::kToStart:
      gripper_ = GripperAction::kOpen;
      heading_ = plan_.choose_heading(s.motion.start_heading, s.motion.start_position, heading_);
      desired_.orientation = tool_down(heading_);
      return begin_move(&straight_, s.motion.start_position, s.motion.start_tau);
    case ActionMotion::kGrasp: {
      gripper_ = GripperAction::kOpen;
      if (ring < 0 || !w.ring_seen(ring)) return Status::kNoAction;
      if (const Status c = target_.choose(w, ring, grasp_failures); c != Status::kOk) return c;
      const Vec3 g = plan_.grasp_goal(target_.point(w, ring));
      if (!plan_.inside_workspace(g)) return Status::kOutOfWorkspace;
      take_grasp(g);
      const double tau = s.motion.grasp_tau > 0 ? s.motion.grasp_tau : gesture_duration();
      return begin_move(gesture_rollout(), plan_.pregrasp_goal(w, g), tau);
    }
    case ActionMotion::kPlace: {
      gripper_ = GripperAction::kClose;
      if (ring < 0 || !w.pegs_calibrated()) return Status::kNoAction;
      const Vec3 g = plan_.release_goal(w, ring, target_.offset());
      if (!plan_.inside_workspace(g)) return Status::kOutOfWorkspace;
      release_ = g;
      settle_.reset();
      if (s.motion.lift_height > 0) {
        // First straight up off the table (centred on a peg the ring was taken from around), then the gesture.
        active_ = nullptr;
        goal_ = plan_.lift_goal(w, ring, desired_.position);
        return fire(PhaseEvent::kClimb);
      }
      return begin_carry();
    }
    case ActionMotion::kRelease:
      // The fingers open on the ring they held (carrying) or missed (grasping); the tool then
      // backs straight up, out of the camera's way and clear of the ring.
      if (ring >= 0) {
        released_lifted_ = was == ActionMotion::kPlace;
        release_ns_ = now_ns_;
        released_ring_ = ring;
      }
      open_since_ns_ = now_ns_;
      gripper_ = GripperAction::kOpen;
      active_ = nullptr;
      goal_ = desired_.position + Vec3(0, 0, s.motion.retreat_height);
      return fire(PhaseEvent::kRetreat);
    case ActionMotion::kFinish:
      // Back to the start location: out of the camera's way, so that it sees the last ring placed.
      gripper_ = GripperAction::kOpen;
      return begin_move(&straight_, s.motion.start_position, s.motion.start_tau);
    case ActionMotion::kAbort:
      gripper_ = GripperAction::kOpen;
      active_ = nullptr;
      return fire(PhaseEvent::kHalt);
    case ActionMotion::kPush: {
      // The closed fingers, the hand's long axis across the drag (its narrow side toward what the
      // ring is pushed from), by the grasp's gesture to above the push's start.
      gripper_ = GripperAction::kClose;
      heading_ = plan_.choose_heading(push_.axis_heading, push_.start, heading_);
      desired_.orientation = tool_down(heading_);
      const double tau = s.motion.grasp_tau > 0 ? s.motion.grasp_tau : gesture_duration();
      return begin_move(gesture_rollout(), plan_.pregrasp_goal(w, push_.start), tau);
    }
    case ActionMotion::kLookAside:
      break;  // refused above
  }
  return Status::kNoAction;
}

// --- following a moved ring, arriving ----------------------------------------------------------

Status ActionExecutor::follow_target(const WorldModel& w) noexcept {
  if (motion_ != ActionMotion::kGrasp || ring_ < 0) return Status::kOk;
  if (phase_ != MotionPhase::kDmp && phase_ != MotionPhase::kApproach) return Status::kOk;
  world_ = &w;
  Vec3 grasp, pre;
  const GraspTarget::Update u = target_.follow(w, ring_, desired_.position, goal_, grasp, pre);
  if (u.answer == GraspTarget::Answer::kOutOfWorkspace) return Status::kOutOfWorkspace;
  if (u.answer != GraspTarget::Answer::kRetarget) return Status::kOk;
  goal_ = pre;
  take_grasp(grasp);
  if (phase_ == MotionPhase::kDmp) {
    active_->set_goal(pre);
    dmp_final_q_ = desired_.orientation;  // the fingers' new heading (take_grasp)
    dmp_target_q_ = plan_.wrist_way(motion_start_, dmp_start_q_, pre, dmp_final_q_);
    active_->set_goal_orientation(dmp_target_q_);
    dmp_done_ = active_->converged();
  }
  return Status::kOk;
}

Status ActionExecutor::arrive() noexcept {
  if (phase_ == MotionPhase::kApproach && route() == kGraspBit) {
    Vec3 grasp, pre;
    const GraspTarget::Update u = target_.on_arrival(*world_, ring_, grasp, pre);
    if (u.answer == GraspTarget::Answer::kOutOfReach || u.answer == GraspTarget::Answer::kUnsteady) {
      const Status s = fire(PhaseEvent::kLost);
      if (!is_ok(s)) return s;
      return u.answer == GraspTarget::Answer::kOutOfReach ? Status::kRingOutOfReach : Status::kGraspTargetUnsteady;
    }
    if (u.answer == GraspTarget::Answer::kReaim) {
      // Over at this height, turning to the new heading; then down.
      goal_ = Vec3(pre.x(), pre.y(), std::fmax(pre.z(), desired_.position.z()));
      take_grasp(grasp);
      return fire(PhaseEvent::kRefused);
    }
  }
  return fire(PhaseEvent::kArrived);
}

void ActionExecutor::settle() noexcept {
  switch (settle_.judge(now_ns_, *world_, ring_)) {
    case SettleAnswer::kWait: return;
    case SettleAnswer::kCorrect: fire(PhaseEvent::kOffPeg); return;
    case SettleAnswer::kSettled: fire(PhaseEvent::kSettled); return;
    case SettleAnswer::kTimeout: fire(PhaseEvent::kTimeout); return;
  }
}

// --- advancing ---------------------------------------------------------------------------------

Status ActionExecutor::step_dmp(int64_t& left_ns) noexcept {
  dmp_time_ns_ += left_ns;
  left_ns = 0;
  while (dmp_time_ns_ >= kDmpStepNs) {
    if (dmp_done_) {  // the last sample is reached: the rest of the tick is the straight approach
      left_ns = dmp_time_ns_ - kDmpStepNs;
      dmp_time_ns_ = 0;
      desired_.position = dmp_next_;
      desired_.orientation = dmp_final_q_;  // within the DMP's tolerance of dmp_target_q_: the filter turns the rest
      return fire(PhaseEvent::kDmpDone);
    }
    dmp_time_ns_ -= kDmpStepNs;
    dmp_prev_ = dmp_next_;
    dmp_prev_q_ = dmp_next_q_;
    const Status s = active_->step(field_);
    clamped_mask_ |= active_->clamped_mask();
    if (s == Status::kStepLimit && (active_->position() - goal_).norm() <= kStepLimitReach) {
      // Held short of its goal by the potentials: close enough for the straight approach.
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
  desired_.position = plan_.keep_in_bounds(dmp_prev_ + (dmp_next_ - dmp_prev_) * f, before, motion_start_, goal_, tick_s_);
  desired_.orientation = dmp_prev_q_.slerp(f, dmp_next_q_);
  return Status::kOk;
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

bool ActionExecutor::fingers_let_go() const noexcept {
  return gripper_width_ >= config_->thresholds.open_width || now_ns_ - open_since_ns_ >= config_->settings.motion.open_timeout_ns;
}

bool ActionExecutor::arrived(const Vec3& measured) const noexcept {
  return (measured - goal_).norm() <= config_->settings.motion.arrive_tolerance;
}

double ActionExecutor::dmp_slowdown(const Pose& setpoint, const Pose& measured) const noexcept {
  // Phase stopping (Ijspeert et al. 2013): the DMP's clock slows while the set-point, held to the
  // limits, lags behind it, and while the measured tool trails the set-point (in position or
  // orientation); it stops at the upper thresholds.
  const LimitSettings& l = config_->settings.limits;
  const double lag = (desired_.position - setpoint.position).norm(), max_lag = l.max_lag;
  const double trail = (measured.position - setpoint.position).norm();
  const double turn = std::fmax(angle_between(desired_.orientation, setpoint.orientation),
                                angle_between(measured.orientation, setpoint.orientation));
  return std::fmin(std::fmin(std::clamp((kLagStop * max_lag - lag) / ((kLagStop - kLagSlow) * max_lag), 0.0, 1.0),
                             std::clamp((l.robot_lag_stop - trail) / (l.robot_lag_stop - l.robot_lag_slow), 0.0, 1.0)),
                   std::clamp((kTurnLagStop - turn) / (kTurnLagStop - kTurnLagSlow), 0.0, 1.0));
}

Status ActionExecutor::advance(int64_t dt_ns, int64_t now_ns, const Pose& setpoint, const Pose& measured_pose, double gripper_width,
                               const WorldModel& w, const ObstacleField* field) noexcept {
  world_ = &w;
  field_ = field;
  now_ns_ = now_ns;
  tick_s_ = seconds(dt_ns);
  setpoint_q_ = setpoint.orientation;
  gripper_width_ = gripper_width;
  int64_t left = dt_ns;
  if (phase_ == MotionPhase::kDmp) {
    left = static_cast<int64_t>(std::llround(static_cast<double>(left) * dmp_slowdown(setpoint, measured_pose)));
    const Status s = step_dmp(left);
    if (!is_ok(s)) return s;
  }
  const Vec3& measured = measured_pose.position;
  measured_ = measured;
  switch (phase_) {
    case MotionPhase::kApproach:
    case MotionPhase::kDescend:
    case MotionPhase::kCorrect:
    case MotionPhase::kPush: {
      const bool there = straight(seconds(left)) && aimed(setpoint);
      if (there && arrived(measured)) return arrive();
      // A grasp's descent the tool cannot finish (a finger on the tube, on a neighbour): the
      // fingers close where the tool is; what they close on is the rules' to judge (a grasp that
      // closed on nothing is tried again, at most maxGraspAttempts times). A push's descent or drag
      // that stops short (the fingers on the tube, the ring against something): straight up.
      const bool may_block = (phase_ == MotionPhase::kDescend && (route() == kGraspBit || route() == kPushBit)) ||
                             (phase_ == MotionPhase::kPush && route() == kPushBit);
      if (may_block && there) {
        if (blocked_since_ns_ < 0) blocked_since_ns_ = now_ns_;
        if (now_ns_ - blocked_since_ns_ >= config_->settings.motion.blocked_timeout_ns) return fire(PhaseEvent::kBlocked);
      } else {
        blocked_since_ns_ = -1;
      }
      break;
    }
    case MotionPhase::kRetreat:
      // Straight up once the fingers have let go (below).
      if (fingers_let_go() && straight(seconds(left))) return fire(PhaseEvent::kArrived);
      break;
    case MotionPhase::kLift:
    case MotionPhase::kRise:
      if (straight(seconds(left)) && arrived(measured)) return fire(PhaseEvent::kArrived);
      break;
    case MotionPhase::kClose:
      // A close that never leaves the open width: the pads stand on something instead.
      if (route() == kGraspBit && gripper_width_ >= config_->thresholds.open_width &&
          now_ns_ - close_since_ns_ >= config_->settings.motion.close_timeout_ns)
        return fire(PhaseEvent::kCloseStalled);
      break;
    case MotionPhase::kBackOff:
      if (straight(seconds(left))) return fire(PhaseEvent::kArrived);
      break;
    case MotionPhase::kOpen:
      // The fingers open, then the tool backs straight up; the next action starts from wherever this got to.
      // Backing up while they still pinch the tube (a real gripper opens in about half a second)
      // carries the ring up off its peg and then drops it beside the hand.
      if (fingers_let_go()) straight(seconds(left));
      break;
    case MotionPhase::kSettle:
      settle();
      break;
    default:
      break;
  }
  return Status::kOk;
}

}  // namespace surgauto::core
