// Exhaustive: every combination of the observed inputs (end effector at start, gripper open /
// holding / empty, fingers moving, tracking, each ring on its peg, each ring's grasp attempts
// exhausted or not, perceived order, current action, current target) goes through the facts and
// the rules; the safety invariants hold.
#include <algorithm>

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
  const int max_attempts = k.thresholds.max_grasp_attempts;
  std::array<int8_t, 3> seq = {0, 1, 2};
  int cases = 0, decided = 0, stops = 0;
  std::array<int, st::kTaskActionCount> chosen{}, chosen_by_a_rule{};
  do {
    for (int c = 0; c < st::kTaskActionCount; ++c)
      for (int target = -1; target < 3; ++target)
        for (int grip = 0; grip < 3; ++grip)
          for (int bits = 0; bits < (1 << 9); ++bits) {
            const auto current = static_cast<TaskAction>(c);
            if ((current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave) && target < 0) continue;
            const std::array<bool, 3> on_peg = {bool(bits & 1), bool(bits & 2), bool(bits & 4)};
            const bool at_start = bits & 8, moving = bits & 16, tracking = bits & 32;
            const std::array<bool, 3> exhausted = {bool(bits & 64), bool(bits & 128), bool(bits & 256)};
            auto o = st::observation(current, target, static_cast<st::Grip>(grip), tracking, on_peg, at_start, moving, seq);
            // Attempts on either side of the maximum: exactly the maximum, or one short of it.
            for (int r = 0; r < 3; ++r)
              o.grasp_attempts[static_cast<std::size_t>(r)] = exhausted[static_cast<std::size_t>(r)] ? max_attempts : max_attempts - 1;
            const auto d = st::decide(e, o);
            ++cases;
            const std::string where = st::to_text(d) + " from current " + st::action_name(current) + " target " +
                                      std::to_string(target) + " grip " + std::to_string(grip) + " bits " + std::to_string(bits);
            // Exactly one action: a valid action and no tie between different decisions.
            ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept) << where;
            ASSERT_TRUE(d.action >= 0 && d.action < k.table.action_count) << where;
            int top = -100000;
            for (int i = 0; i < d.fired_count; ++i) {
              const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
              if (r.action >= 0) top = std::max(top, static_cast<int>(r.priority));
            }
            for (int i = 0; i < d.fired_count; ++i) {
              const auto& r = k.table.rules[d.fired[static_cast<std::size_t>(i)]];
              if (r.action >= 0 && r.priority == top) {
                ASSERT_TRUE(r.action == static_cast<int8_t>(d.action) && (r.target_ring < 0 || r.target_ring == d.target_ring)) << where;
              }
            }
            const bool fresh = d.decided_by >= 0;
            const bool open = st::Grip(grip) == st::Grip::kOpen;
            const bool all_placed = on_peg[0] && on_peg[1] && on_peg[2];
            const int next = core::next_ring(o);
            // Never CarryAndLeave unless the gripper holds a ring.
            if (d.action == TaskAction::kCarryAndLeave) {
              ASSERT_TRUE(st::Grip(grip) == st::Grip::kHolding) << where;
            }
            // Never End while a ring is off its peg.
            if (d.action == TaskAction::kEnd) {
              ASSERT_TRUE(all_placed) << where;
            }
            // Drop and Stop always open the gripper.
            if (d.action == TaskAction::kDrop || d.action == TaskAction::kStop) {
              ASSERT_TRUE(d.open_gripper) << where;
            }
            // A new Move and Grasp aims at the first ring of the sequence that is off its peg, and
            // never at a ring whose grasp attempts are used up.
            if (fresh && d.action == TaskAction::kMoveAndGrasp) {
              ASSERT_EQ(d.target_ring, next) << where;
              ASSERT_FALSE(on_peg[static_cast<std::size_t>(d.target_ring)]) << where;
              ASSERT_FALSE(exhausted[static_cast<std::size_t>(d.target_ring)]) << where;
            }
            // Stop is chosen exactly when the task is ready for a ring (at the start pose with the
            // gripper open, after Drop with the gripper open, or after CarryAndLeave left its ring
            // on its peg with rings remaining) and the next ring is exhausted; it aims at that ring.
            const bool ready = open && ((current == TaskAction::kMoveToStart && at_start) || current == TaskAction::kDrop ||
                                        (current == TaskAction::kCarryAndLeave && on_peg[static_cast<std::size_t>(target)] && !all_placed));
            const bool must_stop = ready && next >= 0 && exhausted[static_cast<std::size_t>(next)];
            ASSERT_EQ(fresh && d.action == TaskAction::kStop, must_stop) << where;
            if (must_stop) {
              ASSERT_EQ(d.target_ring, next) << where;
              ++stops;
            }
            // Stop, once current, is kept: no action rule fires away from it.
            if (current == TaskAction::kStop) {
              ASSERT_EQ(d.action, TaskAction::kStop) << where;
              ASSERT_EQ(d.status, core::Status::kActionKept) << where;
              ASSERT_EQ(d.target_ring, target) << where;
              for (int i = 0; i < d.fired_count; ++i) {
                ASSERT_LT(k.table.rules[d.fired[static_cast<std::size_t>(i)]].action, 0) << where;
              }
            }
            if (d.target_ring >= 0) {
              ASSERT_EQ(d.target_peg, k.table.ring_peg[static_cast<std::size_t>(d.target_ring)]) << where;
            }
            if (fresh) {
              ++decided;
              ++chosen_by_a_rule[static_cast<std::size_t>(d.action)];
            }
            ++chosen[static_cast<std::size_t>(d.action)];
          }
  } while (std::next_permutation(seq.begin(), seq.end()));
  // The enumeration really covered the space (6 orders; 4 actions with any target or none and 2
  // with a target; 3 gripper states; 9 boolean inputs), and every action, Stop included, was
  // chosen somewhere by a rule, not only kept.
  EXPECT_EQ(cases, 6 * (4 * 4 + 2 * 3) * 3 * 512);
  EXPECT_GT(decided, 0);
  EXPECT_GT(stops, 0);
  for (int a = 0; a < st::kTaskActionCount; ++a) {
    EXPECT_GT(chosen[static_cast<std::size_t>(a)], 0) << a;
    EXPECT_GT(chosen_by_a_rule[static_cast<std::size_t>(a)], 0) << st::action_name(static_cast<TaskAction>(a));
  }
}
