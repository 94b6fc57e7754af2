// Exhaustive: every combination of the observed inputs (end effector at start, gripper open /
// holding / empty, fingers moving, tracking, each ring on its peg, perceived order, current
// action, current target) goes through the facts and the rules; the safety invariants hold.
#include <algorithm>

#include <gtest/gtest.h>

#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;
using core::TaskAction;

TEST(KnowledgeExhaustive, SafetyInvariantsHoldForEveryInput) {
  const auto e = st::shipped_engine();
  const auto& k = st::shipped();
  std::array<int8_t, 3> seq = {0, 1, 2};
  int cases = 0, decided = 0;
  std::array<int, core::kTaskActionCount> chosen{};
  do {
    for (int c = 0; c < core::kTaskActionCount; ++c)
      for (int target = -1; target < 3; ++target)
        for (int grip = 0; grip < 3; ++grip)
          for (int bits = 0; bits < (1 << 6); ++bits) {
            const auto current = static_cast<TaskAction>(c);
            if ((current == TaskAction::kMoveAndGrasp || current == TaskAction::kCarryAndLeave) && target < 0) continue;
            const std::array<bool, 3> on_peg = {bool(bits & 1), bool(bits & 2), bool(bits & 4)};
            const bool at_start = bits & 8, moving = bits & 16, tracking = bits & 32;
            const auto o = st::observation(current, target, static_cast<st::Grip>(grip), tracking, on_peg, at_start, moving, seq);
            const auto d = st::decide(e, o);
            ++cases;
            const std::string where = st::to_text(d) + " from current " + core::action_name(current) + " target " +
                                      std::to_string(target) + " grip " + std::to_string(grip) + " bits " + std::to_string(bits);
            // Exactly one action: a valid action and no tie between different decisions.
            ASSERT_TRUE(d.status == core::Status::kOk || d.status == core::Status::kActionKept) << where;
            ASSERT_TRUE(core::is_valid(d.action)) << where;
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
            // Never CarryAndLeave unless the gripper holds a ring.
            if (d.action == TaskAction::kCarryAndLeave) {
              ASSERT_TRUE(st::Grip(grip) == st::Grip::kHolding) << where;
            }
            // Never End while a ring is off its peg.
            if (d.action == TaskAction::kEnd) {
              ASSERT_TRUE(on_peg[0] && on_peg[1] && on_peg[2]) << where;
            }
            // Drop always opens the gripper.
            if (d.action == TaskAction::kDrop) {
              ASSERT_TRUE(d.open_gripper) << where;
            }
            // A new Move and Grasp aims at the first ring of the sequence that is off its peg.
            if (d.decided_by >= 0 && d.action == TaskAction::kMoveAndGrasp) {
              ASSERT_EQ(d.target_ring, core::next_ring(o)) << where;
              ASSERT_FALSE(on_peg[static_cast<std::size_t>(d.target_ring)]) << where;
            }
            if (d.target_ring >= 0) {
              ASSERT_EQ(d.target_peg, k.table.ring_peg[static_cast<std::size_t>(d.target_ring)]) << where;
            }
            if (d.decided_by >= 0) ++decided;
            ++chosen[static_cast<std::size_t>(d.action)];
          }
  } while (std::next_permutation(seq.begin(), seq.end()));
  // The enumeration really covered the space, and every action was chosen somewhere.
  EXPECT_EQ(cases, 6 * (3 * 4 + 2 * 3) * 3 * 64);
  EXPECT_GT(decided, 0);
  for (int a = 0; a < core::kTaskActionCount; ++a) EXPECT_GT(chosen[static_cast<std::size_t>(a)], 0) << a;
}
