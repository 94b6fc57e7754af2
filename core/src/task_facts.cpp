// The fact predicates of one tick (task_facts.hpp). Pure functions, no allocation.
#include "surgauto/core/task_facts.hpp"

namespace surgauto::core {

bool ee_at_start(const TaskObservation& o, const FactThresholds& t) noexcept {
  return (o.ee_position - o.start_position).norm() <= t.start_tolerance;
}

bool gripper_open(const TaskObservation& o, const FactThresholds& t) noexcept {
  return o.gripper_width >= t.open_width;
}

bool gripper_holds_ring(const TaskObservation& o, const FactThresholds& t) noexcept {
  return o.gripper_width >= t.ring_width_min && o.gripper_width < t.open_width;
}

int next_ring(const TaskObservation& o) noexcept {
  int next = -1;
  for (int i = 0; i < o.ring_count && i < kMaxRings && next < 0; ++i) {
    const int r = o.sequence[static_cast<std::size_t>(i)];
    if (r >= 0 && r < o.ring_count && !o.ring_on_peg[static_cast<std::size_t>(r)]) next = r;
  }
  // Up the pile: the ring lying on it first (a cycle, which no pile has, ends after ring_count steps).
  for (int k = 0; k < o.ring_count && next >= 0; ++k) {
    const int top = o.covered_by[static_cast<std::size_t>(next)];
    if (top < 0 || top >= o.ring_count || top == next || o.ring_on_peg[static_cast<std::size_t>(top)]) break;
    next = top;
  }
  return next;
}

bool ring_attempts_exhausted(const TaskObservation& o, const FactThresholds& t, int ring) noexcept {
  if (ring < 0 || ring >= o.ring_count || ring >= kMaxRings) return false;
  return o.grasp_attempts[static_cast<std::size_t>(ring)] >= t.max_grasp_attempts;
}

bool ring_seen_recently(const TaskObservation& o, const FactThresholds& t, int ring) noexcept {
  if (ring < 0 || ring >= o.ring_count || ring >= kMaxRings) return false;
  const int64_t age = o.ring_sighting_age_ns[static_cast<std::size_t>(ring)];
  return age >= 0 && age <= t.ring_recent_ns;
}

bool looks_exhausted(const TaskObservation& o, const FactThresholds& t) noexcept {
  return !o.can_look || o.look_attempts >= t.max_look_attempts;
}

bool ring_pushes_exhausted(const TaskObservation& o, const FactThresholds& t, int ring) noexcept {
  if (ring < 0 || ring >= o.ring_count || ring >= kMaxRings) return false;
  return o.push_attempts[static_cast<std::size_t>(ring)] >= t.max_push_attempts;
}

Status validate(const TaskObservation& o) noexcept {
  if (!all_finite(o.ee_position) || !all_finite(o.start_position) || !is_finite(o.gripper_width))
    return Status::kInvalidInput;
  if (o.gripper_width < 0.0) return Status::kInvalidInput;
  if (o.ring_count < 1 || o.ring_count > kMaxRings) return Status::kInvalidInput;
  if (o.current_action < 0 || o.current_action >= kMaxActions) return Status::kInvalidInput;
  std::array<bool, kMaxRings> seen{};
  for (int i = 0; i < o.ring_count; ++i) {
    const int r = o.sequence[static_cast<std::size_t>(i)];
    if (r < 0 || r >= o.ring_count || seen[static_cast<std::size_t>(r)]) return Status::kInvalidInput;
    seen[static_cast<std::size_t>(r)] = true;
  }
  for (int r = 0; r < o.ring_count; ++r) {
    if (o.grasp_attempts[static_cast<std::size_t>(r)] < 0 || o.push_attempts[static_cast<std::size_t>(r)] < 0)
      return Status::kInvalidInput;
    const int top = o.covered_by[static_cast<std::size_t>(r)];
    if (top < -1 || top >= o.ring_count || top == r) return Status::kInvalidInput;
  }
  if (o.look_attempts < 0) return Status::kInvalidInput;
  if (o.target_ring < -1 || o.target_ring >= o.ring_count) return Status::kInvalidInput;
  const bool needs_target = ((o.targeted_actions >> o.current_action) & 1u) != 0;
  if (needs_target && o.target_ring < 0) return Status::kInvalidInput;
  return Status::kOk;
}

Status compute_facts(const TaskObservation& o, const FactThresholds& t, TaskFacts& out) noexcept {
  out = TaskFacts{};
  const Status s = validate(o);
  if (!is_ok(s)) return s;
  FactSet& f = out.bits;
  f.set(kFactEeAtStart, ee_at_start(o, t));
  f.set(kFactGripperOpen, gripper_open(o, t));
  f.set(kFactGripperHoldsRing, gripper_holds_ring(o, t));
  f.set(kFactGripperMoving, o.gripper_moving);
  f.set(kFactTrackingValid, o.tracking_valid);
  bool all_placed = true;
  for (int r = 0; r < o.ring_count; ++r) {
    const bool on = o.ring_on_peg[static_cast<std::size_t>(r)];
    f.set(kFactRingOnPeg + r, on);
    f.set(kFactRingExhausted + r, ring_attempts_exhausted(o, t, r));
    f.set(kFactRingSeenRecently + r, ring_seen_recently(o, t, r));
    f.set(kFactRingOutOfReach + r, o.ring_out_of_reach[static_cast<std::size_t>(r)]);
    f.set(kFactPushesExhausted + r, ring_pushes_exhausted(o, t, r));
    all_placed = all_placed && on;
  }
  f.set(kFactAllRingsPlaced, all_placed && o.final_stage);  // placed in a stage before the last: the next one starts
  f.set(kFactStageRingsPlaced, all_placed);
  f.set(kFactFinalStage, o.final_stage);
  f.set(kFactPlacementsSeen, o.placements_seen);
  f.set(kFactPegsKnown, o.pegs_known);
  f.set(kFactWaitExpired, o.wait_expired);
  f.set(kFactLooksExhausted, looks_exhausted(o, t));
  f.set(kFactAwaitsPlacement, o.awaits_placement);
  f.set(kFactMotionDone, o.motion_done);
  const int next = next_ring(o);
  if (next >= 0) f.set(kFactNextRing + next);
  if (o.target_ring >= 0) f.set(kFactTargetRing + o.target_ring);
  f.set(kFactCurrentAction + o.current_action);
  out.current_action = o.current_action;
  out.target_ring = o.target_ring;
  out.ring_count = static_cast<int8_t>(o.ring_count);
  return Status::kOk;
}

}  // namespace surgauto::core
