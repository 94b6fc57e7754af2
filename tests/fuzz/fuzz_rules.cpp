// Fuzz target: arbitrary byte strings become sequences of observations fed tick by tick through
// the fact predicates and the rule engine of the shipped ontology, closing the loop (the decision
// becomes the next current action) unless the input overrides it. Every tick checks the
// invariants; a violation traps.
//   byte 0: perceived ring order (a permutation index), byte 1: start action;
//   then 5 bytes per tick: flags, rings on pegs, override, raw gripper width, push. Flag 64 overrides
//   the grasp attempts of ring (override & 3) with (pegs >> 3) - 1 (which may be negative);
//   otherwise the attempts are counted as the controller counts them: one per Move and Grasp the
//   rules choose for a ring. Flag 128: perception lacks something: bit 5 of the rings byte, the
//   pegs are not known; bit 6, no ring was seen recently (otherwise every ring was just seen and
//   the pegs are known). The push byte: bit r (0-2), ring r is out of reach; bit 3 + r, its pushes
//   are used up (otherwise counted as the controller counts them: one per push the rules choose);
//   bit 6, the current action's motion is done.
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

using namespace surgauto;

namespace {

const knowledge::CompiledKnowledge& compiled() {
  static const knowledge::CompiledKnowledge k =
      knowledge::load_knowledge(SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx");
  return k;
}
int32_t th_max_pushes() { return compiled().thresholds.max_push_attempts; }

// The shipped task's actions by index (the order of its ontology's hasMotion assertions; checked
// against the compiled names on the first input).
enum Act : int8_t { kMoveToStart = 0, kMoveAndGrasp = 1, kCarryAndLeave = 2, kDrop = 3, kEnd = 4, kStop = 5, kLookAside = 6, kPushAway = 7 };
constexpr int kActionCount = 8;
constexpr int kCurrentActions = 7;  // all but LookAside, which is never current (drawn 0 .. 6, 6 standing for PushAway)

[[noreturn]] void violated(const char* what, int tick) {
  std::fprintf(stderr, "fuzz_rules: invariant violated at tick %d: %s\n", tick, what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const core::RuleEngine engine = [] {
    core::RuleEngine e;
    if (e.configure(compiled().table) != core::Status::kOk) std::abort();
    const char* names[kActionCount] = {"MoveToStart", "MoveAndGrasp", "CarryAndLeave", "Drop", "End", "Stop", "LookAside", "PushAway"};
    if (compiled().table.action_count != kActionCount) std::abort();
    for (int a = 0; a < kActionCount; ++a)
      if (knowledge::action_index(compiled(), names[a]) != a) std::abort();
    return e;
  }();
  const auto& k = compiled();
  if (size < 2) return 0;
  static const int8_t kPerms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  core::TaskObservation o;
  o.ring_count = 3;
  o.targeted_actions = core::targeted_actions(k.table);
  for (int i = 0; i < 3; ++i) o.sequence[static_cast<std::size_t>(i)] = kPerms[data[0] % 6][i];
  o.current_action = static_cast<core::ActionId>(data[1] % kCurrentActions);
  if (o.current_action == Act::kLookAside) o.current_action = Act::kPushAway;
  if (o.current_action == Act::kPushAway) o.target_ring = 0;  // a push has its ring
  std::array<int32_t, 3> pushes_counted{};
  o.start_position = core::Vec3(0.4, 0.0, 0.3);
  const core::FactThresholds th = k.thresholds;
  int tick = 0;
  for (size_t at = 2; at + 5 <= size && tick < 4096; at += 5, ++tick) {
    const uint8_t flags = data[at], pegs = data[at + 1], over = data[at + 2], width = data[at + 3], push = data[at + 4];
    for (int r = 0; r < 3; ++r) {
      o.ring_out_of_reach[static_cast<std::size_t>(r)] = push & (1u << r);
      o.push_attempts[static_cast<std::size_t>(r)] = push & (8u << r) ? th_max_pushes() : pushes_counted[static_cast<std::size_t>(r)];
    }
    o.motion_done = push & 64;
    o.ee_position = (flags & 1) ? o.start_position : core::Vec3(0.5, 0.1, 0.05);
    o.gripper_moving = flags & 2;
    o.tracking_valid = flags & 4;
    o.gripper_width = 0.1 * width / 255.0;
    for (int r = 0; r < 3; ++r) o.ring_on_peg[static_cast<std::size_t>(r)] = pegs & (1u << r);
    const bool lacking = flags & 128;
    o.pegs_known = !(lacking && (pegs & 32));
    for (int r = 0; r < 3; ++r) o.ring_sighting_age_ns[static_cast<std::size_t>(r)] = lacking && (pegs & 64) ? -1 : 0;
    if (flags & 8) o.current_action = static_cast<core::ActionId>(over % 8);  // may be invalid
    if (flags & 16) o.target_ring = static_cast<int8_t>(static_cast<int>(over >> 4) % 5 - 1);  // may be out of range
    if (flags & 32) o.ring_count = 1 + (over & 7);  // may not match the table
    if (flags & 64) o.grasp_attempts[static_cast<std::size_t>(over & 3)] = (pegs >> 3) - 1;  // may be negative

    core::TaskFacts f;
    const core::Status fs = core::compute_facts(o, th, f);
    if (!core::is_ok(fs)) {
      if (fs != core::Status::kInvalidInput) violated("compute_facts returned an unexpected status", tick);
      if (core::validate(o) == core::Status::kOk) violated("facts failed for a valid observation", tick);
      o.current_action = Act::kMoveToStart;  // the controller's safe fallback
      o.target_ring = -1;
      for (auto& a : o.grasp_attempts) a = a < 0 ? 0 : a;
      o.ring_count = 3;
      continue;
    }
    const core::Decision d = engine.evaluate(f);
    if (d.status == core::Status::kFactsOutOfTable) {
      // Only a ring count or a current action the table does not have (the core's range is wider:
      // kMaxActions) takes the facts out of it.
      if (f.ring_count == k.table.ring_count && f.current_action < k.table.action_count)
        violated("facts out of table with a matching ring count and action", tick);
      o.ring_count = 3;
      o.current_action = Act::kMoveToStart;  // the controller's safe fallback
      continue;
    }
    if (d.status != core::Status::kOk && d.status != core::Status::kActionKept) violated("unexpected status", tick);
    if (d.action < 0 || d.action >= k.table.action_count) violated("invalid action", tick);
    if (d.fired_count < 0 || d.fired_count > k.table.rule_count) violated("fired count out of range", tick);
    const bool holds = core::gripper_holds_ring(o, th);
    bool all = true;
    for (int r = 0; r < 3; ++r) all = all && o.ring_on_peg[static_cast<std::size_t>(r)];
    // A Carry and Leave that left its ring is kept only while the rules await a sighting of the
    // next ring (the controller waits for perception; the executor holds).
    const bool awaits = core::concluded(k.table, d.facts, core::kConcludeAwaitsSighting);
    if (d.action == Act::kCarryAndLeave && !holds && !(awaits && d.decided_by < 0))
      violated("CarryAndLeave without a ring in the gripper", tick);
    if (d.action == Act::kEnd && !all) violated("End with a ring off its peg", tick);
    if (d.action == Act::kDrop && !d.open_gripper) violated("Drop without opening the gripper", tick);
    if (d.target_ring < -1 || d.target_ring >= 3) violated("target ring out of range", tick);
    // Bounded retries: a Move and Grasp the rules choose never aims at an exhausted ring; Stop is
    // chosen exactly when the task is ready for a ring and the next ring is exhausted, aims at that
    // ring and opens the gripper; once current, Stop is kept.
    const bool fresh = d.decided_by >= 0;
    const int next = core::next_ring(o);
    if (fresh && d.action == Act::kMoveAndGrasp && core::ring_attempts_exhausted(o, th, d.target_ring))
      violated("MoveAndGrasp aimed at a ring whose grasp attempts are used up", tick);
    const bool open = core::gripper_open(o, th);
    const bool ready = open && ((o.current_action == Act::kMoveToStart && core::ee_at_start(o, th)) ||
                                o.current_action == Act::kDrop ||
                                (o.current_action == Act::kCarryAndLeave && o.target_ring >= 0 &&
                                 o.ring_on_peg[static_cast<std::size_t>(o.target_ring)] && !all) ||
                                (o.current_action == Act::kPushAway && o.motion_done));
    // The push: a ring out of reach (ready for it, or the hand above it with the gripper open) is
    // pushed while its pushes last, then the task stops naming it (the grasp attempts' stop first).
    const auto oor = [&](int r) { return r >= 0 && r < 3 && o.ring_out_of_reach[static_cast<std::size_t>(r)]; };
    const bool above = o.current_action == Act::kMoveAndGrasp && open && oor(o.target_ring);
    const int pushed = above ? o.target_ring : next;
    const bool unreachable = (ready && oor(next)) || above;
    const bool pushes_left = unreachable && !core::ring_pushes_exhausted(o, th, pushed);
    const bool perceived = next >= 0 && core::ring_seen_recently(o, th, next) && o.pegs_known;
    const bool exhausted_stop = ready && next >= 0 && core::ring_attempts_exhausted(o, th, next);
    const bool must_stop = exhausted_stop || (unreachable && !pushes_left);
    if ((fresh && d.action == Act::kStop) != must_stop)
      violated("Stop chosen other than exactly when ready and the next ring is exhausted, or a ring out of reach has no push left", tick);
    if (must_stop && d.target_ring != (exhausted_stop ? next : pushed)) violated("Stop not aimed at the ring it stops for", tick);
    const bool must_push = !must_stop && pushes_left && (above || perceived);
    if ((fresh && d.action == Act::kPushAway) != must_push)
      violated("PushAway chosen other than exactly for a ring out of reach with pushes left", tick);
    if (must_push && d.target_ring != pushed) violated("PushAway not aimed at the ring out of reach", tick);
    if (o.current_action == Act::kPushAway && !(o.motion_done && open) && (fresh || d.action != Act::kPushAway))
      violated("a push interrupted before its motion was done and the gripper open", tick);
    // The rules await a sighting exactly when they are ready for a ring that perception has not
    // seen recently, or the pegs are not known; then no Move and Grasp is chosen.
    if (awaits != (ready && next >= 0 && !perceived)) violated("AwaitsSighting other than exactly when ready and not perceived", tick);
    if (awaits && fresh && d.action == Act::kMoveAndGrasp) violated("MoveAndGrasp while awaiting a sighting", tick);
    if (d.action == Act::kStop && !d.open_gripper) violated("Stop without opening the gripper", tick);
    // No wait ran out in these ticks (the controller asks the rules with wait_expired only then).
    if (fresh && d.action == Act::kLookAside) violated("LookAside without a wait that ran out", tick);
    if (o.current_action == Act::kStop && (d.action != Act::kStop || fresh))
      violated("a rule left Stop", tick);
    if (fresh && d.action == Act::kMoveAndGrasp && d.target_ring >= 0) {
      int32_t& a = o.grasp_attempts[static_cast<std::size_t>(d.target_ring)];
      if (a < 1000000) ++a;  // the controller counts every start of Move and Grasp for a ring
    }
    if (fresh && d.action == Act::kPushAway && d.target_ring >= 0 && d.target_ring < 3) {
      int32_t& p = pushes_counted[static_cast<std::size_t>(d.target_ring)];
      if (p < 1000000) ++p;  // ... and of the push
    }
    o.current_action = d.action;
    o.target_ring = d.target_ring;
  }
  return 0;
}
