// Exhaustive: every combination of the observed inputs (end effector at start, gripper open /
// holding / empty, fingers moving, tracking, each ring on its peg, each ring's grasp attempts
// exhausted or not, perceived order, current action, current target) goes through the facts and
// the rules of each task; the safety invariants hold.
// The space, per task of n rings (k.table.ring_count):
// - n <= 3 (peg_and_ring, ring_rotation): everything: all n! perceived orders, every current
//   action with every target (-1 .. n-1; Move and Grasp and Carry and Leave only with a target),
//   3 gripper states, and every combination of the 2n + 3 boolean inputs (each ring on its peg,
//   each ring exhausted, at start, moving, tracking): 6 * (4*4 + 2*3) * 3 * 2^9 = 202,752 cases
//   for three rings.
// - n > 3 (fls_peg_transfer, six rings): all 6! orders times the rest (over 10^10 cases) is too
//   big, so only the perceived orders are reduced, to four fixed ones: identity, reversed, rotated
//   by one (1 2 3 4 5 0) and evens then odds (0 2 4 1 3 5, not monotone); with every on-peg subset
//   each ring is the next ring in each of them. Everything else is in full (every action, target,
//   gripper state and every combination of the 15 boolean inputs):
//   4 * (4*7 + 2*6) * 3 * 2^15 = 15,728,640 cases for six rings (about 11 s in a Release build,
//   six decisions a case on average).
// Each case is decided four times: with no wait run out (the invariants below), and with a wait run
// out (the facts the controller observes when it asks the rules at a wait's end): with a look left
// (awaiting a ring: LookAside, by rule-7, whatever else holds), with the looks used up (awaiting a
// placement: then the rules also conclude PlacementUnseen) and with nowhere to look from: then
// exactly the decision of no wait run out. And with perception lacking (no ring seen recently; the
// pegs not known): the rules await a sighting exactly when ready for a ring, and a Move and Grasp
// they chose becomes that wait; and in a stage before the last (every place seen, or not): the
// next stage exactly when every ring is on its peg and every place was seen, and never End.
// The current action is never LookAside (a look runs beside the current action). No ring is out of
// reach here (the push's facts are all false); PushInvariantsHoldForEveryInput below covers them.
#include <algorithm>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;
using surgauto::testing::TaskAction;

class ExhaustiveTask : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Tasks, ExhaustiveTask, ::testing::ValuesIn(st::kTasks));

TEST_P(ExhaustiveTask, SafetyInvariantsHoldForEveryInput) {
  const auto e = st::task_engine(GetParam());
  const auto& k = st::task_knowledge(GetParam());
  ASSERT_TRUE(st::has_shipped_actions(k)) << "TaskAction indexes peg-and-ring's actions";
  const int max_attempts = k.thresholds.max_grasp_attempts;
  const int max_looks = k.thresholds.max_look_attempts;
  ASSERT_GE(max_looks, 1);
  const int n = k.table.ring_count;
  ASSERT_TRUE(n >= 1 && n <= core::kMaxRings) << n;
  ASSERT_EQ(static_cast<int>(k.ring_names.size()), n);
  // The perceived orders: all of them up to three rings, four fixed ones beyond (the header).
  std::vector<st::RingOrder> orders;
  st::RingOrder identity{};
  for (int i = 0; i < n; ++i) identity[static_cast<std::size_t>(i)] = static_cast<int8_t>(i);
  const auto first = identity.begin(), last = identity.begin() + n;
  if (n <= 3) {
    st::RingOrder seq = identity;
    do orders.push_back(seq);
    while (std::next_permutation(seq.begin(), seq.begin() + n));
  } else {
    orders.push_back(identity);
    st::RingOrder reversed = identity;
    std::reverse(reversed.begin(), reversed.begin() + n);
    orders.push_back(reversed);
    st::RingOrder rotated = identity;
    std::rotate(rotated.begin(), rotated.begin() + 1, rotated.begin() + n);
    orders.push_back(rotated);
    st::RingOrder evens_then_odds{};  // 0 2 4 1 3 5 for six rings
    const int evens = (n + 1) / 2;
    for (int i = 0; i < n; ++i) evens_then_odds[static_cast<std::size_t>(i)] = static_cast<int8_t>(i < evens ? 2 * i : 2 * (i - evens) + 1);
    orders.push_back(evens_then_odds);
  }
  for (const auto& seq : orders) ASSERT_TRUE(std::is_permutation(seq.begin(), seq.begin() + n, first, last));
  int cases = 0, decided = 0, stops = 0, looks = 0, awaited = 0, stages = 0;
  std::array<int, st::kTaskActionCount> chosen{}, chosen_by_a_rule{};
  // bits: ring r on its peg (bit r), at start (bit n), moving (n + 1), tracking (n + 2), ring r
  // exhausted (bit n + 3 + r); for three rings the 9 bits in the order the test always had.
  for (const auto& seq : orders) {
    for (int c = 0; c < st::kCurrentActionCount; ++c)
      for (int target = -1; target < n; ++target)
        for (int grip = 0; grip < 3; ++grip)
          for (int bits = 0; bits < (1 << (2 * n + 3)); ++bits) {
            const auto current = static_cast<TaskAction>(c);
            if ((current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave) && target < 0) continue;
            st::RingFlags on_peg{}, exhausted{};
            bool all_placed = true;
            for (int r = 0; r < n; ++r) {
              on_peg[static_cast<std::size_t>(r)] = (bits >> r) & 1;
              exhausted[static_cast<std::size_t>(r)] = (bits >> (n + 3 + r)) & 1;
              all_placed = all_placed && on_peg[static_cast<std::size_t>(r)];
            }
            const bool at_start = (bits >> n) & 1, moving = (bits >> (n + 1)) & 1, tracking = (bits >> (n + 2)) & 1;
            auto o = st::task_observation(k, current, target, static_cast<st::Grip>(grip), tracking, on_peg, at_start, moving, seq);
            // Attempts on either side of the maximum: exactly the maximum, or one short of it.
            for (int r = 0; r < n; ++r)
              o.grasp_attempts[static_cast<std::size_t>(r)] = exhausted[static_cast<std::size_t>(r)] ? max_attempts : max_attempts - 1;
            const auto d = st::decide(k, e, o);
            ++cases;
            // A wait run out: a look while one is left, else exactly the decision without it.
            {
              auto w = o;
              w.wait_expired = true;
              w.look_attempts = max_looks - 1;
              const auto look = st::decide(k, e, w);
              ASSERT_EQ(look.status, core::Status::kOk) << st::to_text(k, look);
              ASSERT_EQ(look.action, TaskAction::kLookAside) << st::to_text(k, look);
              ASSERT_EQ(look.target_ring, target) << st::to_text(k, look);  // rule-7 names no ring
              ++looks;
              ++chosen_by_a_rule[static_cast<std::size_t>(look.action)];
              ++chosen[static_cast<std::size_t>(look.action)];
              ASSERT_FALSE(core::concluded(k.table, look.facts, core::kConcludePlacementUnseen)) << st::to_text(k, look);
              if (st::Grip(grip) == st::Grip::kOpen) {  // (the placement's waits are with the gripper open)
                w.awaits_placement = true;  // a look is left: a look, not the placement's stop
                const auto look_at_place = st::decide(k, e, w);
                ASSERT_EQ(look_at_place.action, TaskAction::kLookAside) << st::to_text(k, look_at_place);
                ASSERT_FALSE(core::concluded(k.table, look_at_place.facts, core::kConcludePlacementUnseen)) << st::to_text(k, look_at_place);
              }
              for (int variant = 0; variant < 2; ++variant) {
                w.look_attempts = variant == 0 ? max_looks : 0;
                w.can_look = variant == 0;
                w.awaits_placement = variant == 0;
                const auto none = st::decide(k, e, w);
                // The same decision; awaiting a place with no look left, the rules also conclude
                // PlacementUnseen (a rule that chooses no action: the only one more that fires).
                const bool unseen = core::concluded(k.table, none.facts, core::kConcludePlacementUnseen);
                ASSERT_EQ(unseen, variant == 0) << st::to_text(k, none);
                std::array<uint8_t, core::kMaxRules> kept{};  // the fired rules but those that conclude it
                int n_kept = 0;
                for (int i = 0; i < none.fired_count; ++i) {
                  const auto& r = k.table.rules[none.fired[static_cast<std::size_t>(i)]];
                  const bool concludes = r.derive.test(k.table.conclusion_fact[core::kConcludePlacementUnseen]);
                  ASSERT_TRUE(!concludes || r.action < 0) << st::to_text(k, none);
                  if (!concludes) kept[static_cast<std::size_t>(n_kept++)] = none.fired[static_cast<std::size_t>(i)];
                }
                ASSERT_TRUE(none.status == d.status && none.action == d.action && none.target_ring == d.target_ring &&
                            none.decided_by == d.decided_by && n_kept == d.fired_count &&
                            std::equal(kept.begin(), kept.begin() + n_kept, d.fired.begin()))
                    << st::to_text(k, none) << " against " << st::to_text(k, d);
              }
            }
            // What failed, made only when an assertion fails (15.7 million cases for six rings).
            const auto where = [&] {
              std::string order_text;
              for (int i = 0; i < n; ++i) order_text += std::to_string(seq[static_cast<std::size_t>(i)]);
              return st::to_text(k, d) + " from current " + knowledge::action_name(k, current) + " target " + std::to_string(target) +
                     " grip " + std::to_string(grip) + " bits " + std::to_string(bits) + " order " + order_text;
            };
            // Exactly one action: a valid action and no tie between different decisions.
            ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept) << where();
            ASSERT_TRUE(d.action >= 0 && d.action < k.table.action_count) << where();
            int top = -100000;
            for (int i = 0; i < d.fired_count; ++i) {
              const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
              if (r.action >= 0) top = std::max(top, static_cast<int>(r.priority));
            }
            for (int i = 0; i < d.fired_count; ++i) {
              const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
              if (r.action >= 0 && r.priority == top) {
                ASSERT_TRUE(r.action == static_cast<int8_t>(d.action) && (r.target_ring < 0 || r.target_ring == d.target_ring)) << where();
              }
            }
            const bool fresh = d.decided_by >= 0;
            const bool open = st::Grip(grip) == st::Grip::kOpen;
            // No look aside while no wait ran out.
            ASSERT_NE(d.action, TaskAction::kLookAside) << where();
            const int next = core::next_ring(o);
            // Never CarryAndLeave unless the gripper holds a ring.
            if (d.action == TaskAction::kCarryAndLeave) {
              ASSERT_TRUE(st::Grip(grip) == st::Grip::kHolding) << where();
            }
            // Never End while a ring is off its peg.
            if (d.action == TaskAction::kEnd) {
              ASSERT_TRUE(all_placed) << where();
            }
            // Drop and Stop always open the gripper.
            if (d.action == TaskAction::kDrop || d.action == TaskAction::kStop) {
              ASSERT_TRUE(d.open_gripper) << where();
            }
            // A new Move and Grasp aims at the first ring of the sequence that is off its peg, and
            // never at a ring whose grasp attempts are used up.
            if (fresh && d.action == TaskAction::kMoveAndGrasp) {
              ASSERT_EQ(d.target_ring, next) << where();
              ASSERT_FALSE(on_peg[static_cast<std::size_t>(d.target_ring)]) << where();
              ASSERT_FALSE(exhausted[static_cast<std::size_t>(d.target_ring)]) << where();
            }
            // Stop is chosen exactly when the task is ready for a ring (at the start pose with the
            // gripper open, after Drop with the gripper open, or after CarryAndLeave left its ring
            // on its peg with rings remaining) and the next ring is exhausted; it aims at that ring.
            const bool ready = open && ((current == TaskAction::kMoveToStart && at_start) || current == TaskAction::kDrop ||
                                        (current == TaskAction::kCarryAndLeave && on_peg[static_cast<std::size_t>(target)] && !all_placed));
            const bool must_stop = ready && next >= 0 && exhausted[static_cast<std::size_t>(next)];
            ASSERT_EQ(fresh && d.action == TaskAction::kStop, must_stop) << where();
            if (must_stop) {
              ASSERT_EQ(d.target_ring, next) << where();
              ++stops;
            }
            // Perception's waits: the same case with no ring seen recently, and with the pegs not
            // known. The rules await a sighting exactly when the task is ready for a ring and one
            // is left; a Move and Grasp they chose becomes that wait (no rule decides, the current
            // action and target stay); every other decision stays as it was.
            ASSERT_FALSE(core::concluded(k.table, d.facts, core::kConcludeAwaitsSighting)) << where();
            // (Ready needs the gripper open: with it closed, lacking perception changes nothing the
            // rules test but the two facts, which no rule reads without an open gripper.)
            for (int variant = 0; variant < (open ? 2 : 0); ++variant) {
              auto u = o;
              if (variant == 0) u.ring_sighting_age_ns.fill(-1);
              else u.pegs_known = false;
              const auto waiting = st::decide(k, e, u);
              ASSERT_EQ(core::concluded(k.table, waiting.facts, core::kConcludeAwaitsSighting), ready && next >= 0) << where();
              if (fresh && d.action == TaskAction::kMoveAndGrasp) {
                ASSERT_TRUE(waiting.status == core::Status::kActionKept && waiting.action == current && waiting.target_ring == target)
                    << st::to_text(k, waiting) << " against " << where();
                ++awaited;
              } else {
                ASSERT_TRUE(waiting.status == d.status && waiting.action == d.action && waiting.target_ring == d.target_ring &&
                            waiting.decided_by == d.decided_by)
                    << st::to_text(k, waiting) << " against " << where();
              }
            }
            // Stages: the next one begins (NextStage) exactly when, in a stage before the last,
            // every ring is on its peg and every place was seen; only the last stage ends the task.
            ASSERT_FALSE(core::concluded(k.table, d.facts, core::kConcludeNextStage)) << where();
            // (With a ring off its peg only the stage's facts change; one variant shows it.)
            for (int seen = all_placed ? 0 : 1; seen < 2; ++seen) {
              auto u = o;
              u.final_stage = false;
              u.placements_seen = seen == 1;
              const auto staged = st::decide(k, e, u);
              ASSERT_EQ(core::concluded(k.table, staged.facts, core::kConcludeNextStage), all_placed && seen == 1) << where();
              ASSERT_FALSE(staged.decided_by >= 0 && staged.action == TaskAction::kEnd) << st::to_text(k, staged) << " against " << where();
              stages += all_placed && seen == 1;
            }
            if (all_placed) {
              auto u = o;  // the last stage, every place seen: the task ends, no next stage
              u.placements_seen = true;
              ASSERT_FALSE(core::concluded(k.table, st::decide(k, e, u).facts, core::kConcludeNextStage)) << where();
            }
            // Stop, once current, is kept: no action rule fires away from it.
            if (current == TaskAction::kStop) {
              ASSERT_EQ(d.action, TaskAction::kStop) << where();
              ASSERT_EQ(d.status, core::Status::kActionKept) << where();
              ASSERT_EQ(d.target_ring, target) << where();
              for (int i = 0; i < d.fired_count; ++i) {
                ASSERT_LT(k.table.rules[d.fired[static_cast<std::size_t>(i)]].action, 0) << where();
              }
            }
            if (d.target_ring >= 0) {
              ASSERT_EQ(d.target_peg, k.table.ring_peg[static_cast<std::size_t>(d.target_ring)]) << where();
            }
            if (fresh) {
              ++decided;
              ++chosen_by_a_rule[static_cast<std::size_t>(d.action)];
            }
            ++chosen[static_cast<std::size_t>(d.action)];
          }
  }
  // The enumeration really covered the space (the orders; 4 actions with any target or none and 2
  // with a target; 3 gripper states; 2n + 3 boolean inputs), and every action, Stop included, was
  // chosen somewhere by a rule, not only kept.
  const int space = static_cast<int>(orders.size()) * (4 * (n + 1) + 2 * n) * 3 * (1 << (2 * n + 3));
  EXPECT_EQ(cases, space);
  if (n == 3) {
    EXPECT_EQ(cases, 6 * (4 * 4 + 2 * 3) * 3 * 512);  // every input: 202,752
  }
  if (n == 6) {
    EXPECT_EQ(cases, 4 * (4 * 7 + 2 * 6) * 3 * 32768);  // four orders, the rest in full: 15,728,640
  }
  std::printf("%s: %d rings, %d cases (%d perceived orders, %d boolean inputs), %d decided by a rule, %d stops; each with a wait "
              "run out: %d looks aside, and with none left the same decision; %d grasps awaiting a sighting, %d stages ending\n", GetParam(), n,
              cases, static_cast<int>(orders.size()), 2 * n + 3, decided, stops, looks, awaited, stages);
  EXPECT_EQ(looks, cases);
  EXPECT_GT(decided, 0);
  EXPECT_GT(stops, 0);
  EXPECT_GT(awaited, 0);
  EXPECT_GT(stages, 0);
  for (int a = 0; a < st::kTaskActionCount; ++a) {
    if (a == TaskAction::kPushAway) continue;  // only for a ring out of reach (the test below)
    EXPECT_GT(chosen[static_cast<std::size_t>(a)], 0) << a;
    EXPECT_GT(chosen_by_a_rule[static_cast<std::size_t>(a)], 0) << knowledge::action_name(k, static_cast<core::ActionId>(a));
  }
}

// The push: every current action (PushAway included) with every target, every gripper state, each
// ring out of reach or not and with its pushes used up or not, the motion done or not, at start
// or not, fingers moving or not, the grasp attempts used up or not (every ring alike), in the
// identity order. Up to three rings every on-peg subset and every ring's push facts; beyond, the
// on-peg sets are the order's prefixes (each ring is the next one in one of them) and the push
// facts one code for the next ring, one for the target ring and one for all the others.
// The invariants: one decision; a push or the stop of a ring out of reach is chosen exactly when
// the ontology's rules say (ready for the next ring, or above the target with the gripper open,
// that ring out of reach: a push while pushes are left, else the stop, the grasp attempts' stop
// first), aimed at that ring; a push, once current, runs until its motion is done and the gripper
// open; the push commands closed fingers.
TEST_P(ExhaustiveTask, PushInvariantsHoldForEveryInput) {
  const auto e = st::task_engine(GetParam());
  const auto& k = st::task_knowledge(GetParam());
  ASSERT_TRUE(st::has_shipped_actions(k)) << "TaskAction indexes peg-and-ring's actions";
  ASSERT_FALSE(k.table.actions[TaskAction::kPushAway].opens_gripper);
  ASSERT_EQ(k.table.actions[TaskAction::kPushAway].motion, core::ActionMotion::kPush);
  const int n = k.table.ring_count;
  const int max_attempts = k.thresholds.max_grasp_attempts, max_pushes = k.thresholds.max_push_attempts;
  ASSERT_GE(max_pushes, 1);
  st::RingOrder seq{};
  for (int i = 0; i < n; ++i) seq[static_cast<std::size_t>(i)] = static_cast<int8_t>(i);
  const bool full = n <= 3;
  const int peg_sets = full ? (1 << n) : n + 1;
  const int codes = full ? (1 << (2 * n)) : 64;
  long cases = 0;
  int pushes = 0, pushes_on_arrival = 0, unreachable_stops = 0, exhausted_stops = 0, pushes_kept = 0, pushes_ended = 0;
  for (const TaskAction current : st::kCurrentActions)
    for (int target = -1; target < n; ++target) {
      const bool targeted = current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave || current == TaskAction::kPushAway;
      if (targeted && target < 0) continue;
      for (int grip = 0; grip < 3; ++grip)
        for (int pegs = 0; pegs < peg_sets; ++pegs)
          for (int code = 0; code < codes; ++code)
            for (int rest = 0; rest < 16; ++rest) {
              st::RingFlags on_peg{};
              for (int r = 0; r < n; ++r) on_peg[static_cast<std::size_t>(r)] = full ? ((pegs >> r) & 1) != 0 : r < pegs;
              const bool at_start = rest & 1, moving = (rest >> 1) & 1, done = (rest >> 2) & 1, grasps_used = (rest >> 3) & 1;
              auto o = st::task_observation(k, current, target, static_cast<st::Grip>(grip), false, on_peg, at_start, moving, seq);
              const int next = core::next_ring(o);
              std::array<bool, core::kMaxRings> unreachable{}, used_up{};
              for (int r = 0; r < n; ++r) {
                int c = 0;
                if (full) c = (code >> (2 * r)) & 3;
                else c = r == next ? code & 3 : r == target ? (code >> 2) & 3 : (code >> 4) & 3;
                unreachable[static_cast<std::size_t>(r)] = (c & 1) != 0;
                used_up[static_cast<std::size_t>(r)] = (c & 2) != 0;
                o.ring_out_of_reach[static_cast<std::size_t>(r)] = unreachable[static_cast<std::size_t>(r)];
                o.push_attempts[static_cast<std::size_t>(r)] = used_up[static_cast<std::size_t>(r)] ? max_pushes : max_pushes - 1;
                o.grasp_attempts[static_cast<std::size_t>(r)] = grasps_used ? max_attempts : max_attempts - 1;
              }
              o.motion_done = done;
              const auto d = st::decide(k, e, o);
              ++cases;
              const auto where = [&] {
                return st::to_text(k, d) + " from current " + knowledge::action_name(k, current) + " target " + std::to_string(target) +
                       " grip " + std::to_string(grip) + " pegs " + std::to_string(pegs) + " code " + std::to_string(code) + " rest " +
                       std::to_string(rest);
              };
              ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept) << where();
              const bool fresh = d.decided_by >= 0;
              const bool open = st::Grip(grip) == st::Grip::kOpen;
              bool all_placed = true;
              for (int r = 0; r < n; ++r) all_placed = all_placed && on_peg[static_cast<std::size_t>(r)];
              const auto oor = [&](int r) { return r >= 0 && unreachable[static_cast<std::size_t>(r)]; };
              const auto left = [&](int r) { return r >= 0 && !used_up[static_cast<std::size_t>(r)]; };
              const bool ready = open && ((current == TaskAction::kMoveToStart && at_start) || current == TaskAction::kDrop ||
                                          (current == TaskAction::kCarryAndLeave && on_peg[static_cast<std::size_t>(target)] && !all_placed) ||
                                          (current == TaskAction::kPushAway && done));
              const bool above = current == TaskAction::kMoveAndGrasp && open && oor(target);
              const bool ready_unreachable = ready && next >= 0 && oor(next);
              const bool must_stop_exhausted = ready && next >= 0 && grasps_used;
              const bool must_stop_unreachable = (ready_unreachable && !left(next)) || (above && !left(target));
              const bool must_push = !must_stop_exhausted && !must_stop_unreachable &&
                                     ((ready_unreachable && left(next)) || (above && left(target)));
              ASSERT_EQ(fresh && d.action == TaskAction::kPushAway, must_push) << where();
              ASSERT_EQ(fresh && d.action == TaskAction::kStop, must_stop_exhausted || must_stop_unreachable) << where();
              if (must_push || must_stop_unreachable || must_stop_exhausted) {
                ASSERT_EQ(d.target_ring, ready ? next : target) << where();
              }
              pushes += must_push;
              pushes_on_arrival += must_push && above;
              unreachable_stops += must_stop_unreachable && !must_stop_exhausted;
              exhausted_stops += must_stop_exhausted;
              // A push runs until its motion is done and the gripper open: nothing else is chosen.
              if (current == TaskAction::kPushAway && !(done && open)) {
                ASSERT_TRUE(d.status == core::Status::kActionKept && d.action == TaskAction::kPushAway && d.target_ring == target) << where();
                ++pushes_kept;
              }
              // ... and once it is, the task is ready for a ring (a new decision, or the wait for a sighting).
              if (current == TaskAction::kPushAway && done && open) {
                ASSERT_TRUE(fresh || all_placed || core::concluded(k.table, d.facts, core::kConcludeAwaitsSighting) || next < 0) << where();
                ++pushes_ended;
              }
            }
    }
  std::printf("%s: %ld push cases; pushes chosen %d (%d above the ring), stops for a ring out of reach %d, for the grasp attempts %d; "
              "pushes running %d, ended %d\n", GetParam(), cases, pushes, pushes_on_arrival, unreachable_stops, exhausted_stops,
              pushes_kept, pushes_ended);
  EXPECT_GT(pushes, 0);
  EXPECT_GT(pushes_on_arrival, 0);
  EXPECT_GT(pushes - pushes_on_arrival, 0);
  EXPECT_GT(unreachable_stops, 0);
  EXPECT_GT(pushes_kept, 0);
  EXPECT_GT(pushes_ended, 0);
}
