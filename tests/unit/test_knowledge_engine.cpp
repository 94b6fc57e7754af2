// Unit tests of each rule of the shipped ontology, the Rule 4 / Rule 5 conflict, the state
// machine that follows from the rules, zero allocation per tick, and determinism.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "surgauto/core/controller_config.hpp"

#include "alloc_guard.hpp"
#include "test_knowledge_support.hpp"

using namespace surgauto;
namespace st = surgauto::testing;
using surgauto::testing::TaskAction;
using st::Grip;
using st::observation;

namespace {

const std::array<bool, 3> kNone = {false, false, false};
const std::array<bool, 3> kAll = {true, true, true};

TEST(KnowledgeRules, ShippedOntologyCompiles) {
  const auto& k = st::shipped();
  EXPECT_EQ(k.table.ring_count, 3);
  EXPECT_EQ(k.ring_names, (std::vector<std::string>{"ring_red", "ring_green", "ring_blue"}));
  EXPECT_EQ(k.peg_names, (std::vector<std::string>{"peg_red", "peg_green", "peg_blue"}));
  // The expected counts come from the ontology's text at configure time (tests/ontology_counts.cmake):
  // its <DLSafeRule> elements; rules over ?r ground once per ring, the others once.
  EXPECT_EQ(k.metrics.rules, SURGAUTO_SHIPPED_SWRL_RULES);
  EXPECT_EQ(k.table.ring_count, SURGAUTO_SHIPPED_RINGS);
  EXPECT_EQ(k.table.rule_count, SURGAUTO_SHIPPED_GROUND_RULES);
  EXPECT_TRUE(k.table.actions[TaskAction::kDrop].opens_gripper);
  EXPECT_FALSE(k.table.actions[TaskAction::kCarryAndLeave].opens_gripper);
  EXPECT_TRUE(k.table.actions[TaskAction::kStop].opens_gripper);
  EXPECT_EQ(k.action_individuals[static_cast<int>(TaskAction::kStop)], "stop_task");
  // The table is in file order but where a rule tests a fact another derives: the deriving rule
  // comes first (the engine evaluates the table once, in order). Each rule of the file is there,
  // over each ring where it names one.
  ASSERT_EQ(k.table.rule_count, SURGAUTO_SHIPPED_GROUND_RULES);
  const auto index_of = [&](const std::string& name) {
    const auto it = std::find(k.rule_names.begin(), k.rule_names.end(), name);
    EXPECT_NE(it, k.rule_names.end()) << name;
    return static_cast<int>(it - k.rule_names.begin());
  };
  for (const char* ringed : {"rule-2-move-and-grasp", "rule-6-attempts-exhausted", "rule-2-await-ring", "rule-2-await-pegs",
                             "rule-9-push-away", "rule-9-push-on-arrival", "rule-9-out-of-reach", "rule-9-out-of-reach-on-arrival"})
    for (const char* ring : {"ring_red", "ring_green", "ring_blue"}) index_of(std::string(ringed) + "[" + ring + "]");
  for (const char* once : {"rule-7-look-aside", "rule-7-placement-unseen", "rule-8-next-stage", "rule-9-pushed"}) index_of(once);
  int ready_fact = -1;
  for (std::size_t f = 0; f < k.fact_names.size(); ++f)
    if (k.fact_names[f] == "ReadyForNextRing(task)") ready_fact = static_cast<int>(f);
  ASSERT_GE(ready_fact, 0);
  int last_deriving = -1, first_testing = k.table.rule_count;
  for (int i = 0; i < k.table.rule_count; ++i) {
    const auto& r = k.table.rules[static_cast<std::size_t>(i)];
    if (r.derive.test(ready_fact)) last_deriving = std::max(last_deriving, i);
    if (r.require.test(ready_fact)) first_testing = std::min(first_testing, i);
  }
  EXPECT_LT(last_deriving, first_testing) << "every rule deriving ReadyForNextRing before every rule testing it";
  EXPECT_EQ(last_deriving, index_of("rule-9-pushed"));
  // The conclusions the controller reads, each a fact of the task.
  EXPECT_EQ(k.fact_names[static_cast<std::size_t>(k.table.conclusion_fact[core::kConcludeAwaitsSighting])], "AwaitsSighting(task)");
  EXPECT_EQ(k.fact_names[static_cast<std::size_t>(k.table.conclusion_fact[core::kConcludeNextStage])], "NextStage(task)");
  EXPECT_EQ(k.fact_names[static_cast<std::size_t>(k.table.conclusion_fact[core::kConcludePlacementUnseen])], "PlacementUnseen(task)");
  EXPECT_EQ(k.table.actions[TaskAction::kLookAside].motion, core::ActionMotion::kLookAside);
  EXPECT_EQ(k.table.actions[TaskAction::kPushAway].motion, core::ActionMotion::kPush);
  EXPECT_EQ(k.thresholds.max_push_attempts, 2);  // the ontology's maxPushAttempts
  core::RuleEngine e;
  EXPECT_EQ(e.configure(k.table), core::Status::kOk);
}

TEST(KnowledgeRules, Rule1And2StartThenGraspFirstRingOfSequence) {
  const auto e = st::shipped_engine();
  const auto d = st::decide(e, observation(TaskAction::kMoveToStart, -1, Grip::kOpen, false, kNone, true));
  EXPECT_EQ(d.status, core::Status::kOk);
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
  EXPECT_EQ(d.target_ring, 1);  // green is first in the perceived sequence
  EXPECT_EQ(d.target_peg, 1);
  EXPECT_TRUE(st::fired(d, "rule-1-start"));
  EXPECT_EQ(st::decided_by(d), "rule-2-move-and-grasp[ring_green]");
}

TEST(KnowledgeRules, Rule1NeedsStartPoseAndOpenGripper) {
  const auto e = st::shipped_engine();
  auto d = st::decide(e, observation(TaskAction::kMoveToStart, -1, Grip::kOpen, false, kNone, false));
  EXPECT_EQ(d.status, core::Status::kActionKept);
  EXPECT_EQ(d.action, TaskAction::kMoveToStart);
  EXPECT_EQ(d.fired_count, 0);
  d = st::decide(e, observation(TaskAction::kMoveToStart, -1, Grip::kEmpty, false, kNone, true));
  EXPECT_EQ(d.status, core::Status::kActionKept);
  EXPECT_TRUE(d.open_gripper);  // MoveToStart opens the gripper
}

TEST(KnowledgeRules, Rule3CarryOnceClosedOnTheRing) {
  const auto e = st::shipped_engine();
  auto d = st::decide(e, observation(TaskAction::kMoveAndGrasp, 1, Grip::kHolding, true, kNone));
  EXPECT_EQ(d.action, TaskAction::kCarryAndLeave);
  EXPECT_EQ(d.target_ring, 1);  // kept from the current target
  EXPECT_FALSE(d.open_gripper);
  EXPECT_EQ(st::decided_by(d), "rule-3-carry-and-leave");
  // Fingers still closing: not yet.
  d = st::decide(e, observation(TaskAction::kMoveAndGrasp, 1, Grip::kHolding, true, kNone, false, true));
  EXPECT_EQ(d.status, core::Status::kActionKept);
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
}

TEST(KnowledgeRules, FailedGraspNoticedWhereCarryWouldStart) {
  const auto e = st::shipped_engine();
  auto d = st::decide(e, observation(TaskAction::kMoveAndGrasp, 0, Grip::kEmpty, false, kNone));
  EXPECT_EQ(d.action, TaskAction::kDrop);
  EXPECT_TRUE(d.open_gripper);
  EXPECT_EQ(st::decided_by(d), "rule-3-grasp-failed");
  // Once open, the same ring (red, first of this sequence off its peg) is grasped again.
  d = st::decide(e, observation(TaskAction::kDrop, 0, Grip::kOpen, false, kNone, false, false, {0, 1, 2}));
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
  EXPECT_EQ(d.target_ring, 0);
  EXPECT_TRUE(st::fired(d, "rule-5-replan"));
}

TEST(KnowledgeRules, Rule4EndOnceTheLastRingIsOnItsPeg) {
  const auto e = st::shipped_engine();
  const auto d = st::decide(e, observation(TaskAction::kCarryAndLeave, 2, Grip::kOpen, false, kAll));
  EXPECT_EQ(d.action, TaskAction::kEnd);
  EXPECT_EQ(st::decided_by(d), "rule-4-end-of-task");
  EXPECT_FALSE(st::fired(d, "rule-5-replan-at-failure[ring_blue]"));
}

TEST(KnowledgeRules, Rule4RingLeftMovesOnToTheNextRing) {
  const auto e = st::shipped_engine();
  // Green (first) left on its peg; red is next.
  const auto d = st::decide(e, observation(TaskAction::kCarryAndLeave, 1, Grip::kOpen, false, {false, true, false}));
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
  EXPECT_EQ(d.target_ring, 0);
  EXPECT_TRUE(st::fired(d, "rule-4-ring-left[ring_green]"));
  EXPECT_EQ(st::decided_by(d), "rule-2-move-and-grasp[ring_red]");
}

TEST(KnowledgeRules, Rule5DropWhenReleasedOffThePeg) {
  const auto e = st::shipped_engine();
  const auto d = st::decide(e, observation(TaskAction::kCarryAndLeave, 0, Grip::kOpen, false, {false, true, false}));
  EXPECT_EQ(d.action, TaskAction::kDrop);
  EXPECT_EQ(d.target_ring, 0);  // the ring that fell stays the target
  EXPECT_EQ(st::decided_by(d), "rule-5-replan-at-failure[ring_red]");
}

TEST(KnowledgeRules, Rule5RingSlippedWhileCarrying) {
  const auto e = st::shipped_engine();
  const auto d = st::decide(e, observation(TaskAction::kCarryAndLeave, 0, Grip::kEmpty, false, kNone));
  EXPECT_EQ(d.action, TaskAction::kDrop);
  EXPECT_EQ(st::decided_by(d), "rule-5-ring-slipped");
}

TEST(KnowledgeRules, ConflictOfRules4And5ResolvedByRingOnPeg) {
  // The paper's Rules 4 and 5 both hold when the last ring has just been released (gripper
  // open, tracking lost). Whether that ring sits on its peg tells them apart.
  const auto e = st::shipped_engine();
  const auto placed = st::decide(e, observation(TaskAction::kCarryAndLeave, 2, Grip::kOpen, false, kAll));
  EXPECT_EQ(placed.action, TaskAction::kEnd);
  const auto fell = st::decide(e, observation(TaskAction::kCarryAndLeave, 2, Grip::kOpen, false, {true, true, false}));
  EXPECT_EQ(fell.action, TaskAction::kDrop);
  EXPECT_FALSE(st::fired(fell, "rule-4-end-of-task"));
  // And the priorities alone would also choose Drop: Rule 5 outranks Rule 4.
  const auto& k = st::shipped();
  int p4 = -1, p5 = -1;
  for (int i = 0; i < k.table.rule_count; ++i) {
    if (k.rule_names[static_cast<std::size_t>(i)] == "rule-4-end-of-task") p4 = k.table.rules[static_cast<std::size_t>(i)].priority;
    if (k.rule_names[static_cast<std::size_t>(i)] == "rule-5-replan-at-failure[ring_blue]") p5 = k.table.rules[static_cast<std::size_t>(i)].priority;
  }
  EXPECT_GT(p5, p4);
}

TEST(KnowledgeRules, PriorityBreaksATieAndEqualPriorityIsAConflict) {
  // A hand-made table: two action rules on the same fact.
  core::RuleTable t = st::table_with_shipped_actions();
  t.ring_count = 1;
  t.fact_count = core::kFirstDerivedFact;
  t.rule_count = 2;
  t.rules[0].require.set(core::kFactGripperOpen);
  t.rules[0].action = static_cast<int8_t>(TaskAction::kDrop);
  t.rules[0].priority = 1;
  t.rules[1].require.set(core::kFactGripperOpen);
  t.rules[1].action = static_cast<int8_t>(TaskAction::kEnd);
  t.rules[1].priority = 2;
  core::RuleEngine e;
  ASSERT_EQ(e.configure(t), core::Status::kOk);
  core::TaskFacts f;
  f.ring_count = 1;
  f.bits.set(core::kFactGripperOpen);
  auto d = e.evaluate(f);
  EXPECT_EQ(d.status, core::Status::kOk);
  EXPECT_EQ(d.action, TaskAction::kEnd);
  EXPECT_EQ(d.fired_count, 2);
  t.rules[1].priority = 1;
  ASSERT_EQ(e.configure(t), core::Status::kOk);
  d = e.evaluate(f);
  EXPECT_EQ(d.status, core::Status::kRuleConflict);
  EXPECT_EQ(d.action, TaskAction::kMoveToStart);  // the current action is kept
}

TEST(KnowledgeRules, InvalidTablesAndInputsAreRejected) {
  core::RuleEngine e;
  core::TaskFacts f;
  EXPECT_EQ(e.evaluate(f).status, core::Status::kNotConfigured);
  core::RuleTable t = st::shipped().table;
  t.rule_count = core::kMaxRules + 1;
  EXPECT_EQ(e.configure(t), core::Status::kRuleTableInvalid);
  t = st::shipped().table;
  std::swap(t.rules[0], t.rules[t.rule_count - 1]);  // rule-1-start after the rules that need it
  EXPECT_EQ(e.configure(t), core::Status::kRuleTableInvalid);
  t = st::shipped().table;
  t.rules[0].derive.set(core::kFactGripperOpen);  // a rule may not overwrite an observation
  EXPECT_EQ(e.configure(t), core::Status::kRuleTableInvalid);

  const auto good = st::shipped_engine();
  auto o = observation(TaskAction::kCarryAndLeave, -1, Grip::kHolding, true, kNone);
  EXPECT_EQ(st::decide(good, o).status, core::Status::kInvalidInput);  // carrying needs a target
  o = observation(TaskAction::kCarryAndLeave, 0, Grip::kHolding, true, kNone);
  o.gripper_width = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(st::decide(good, o).status, core::Status::kInvalidInput);
  o = observation(TaskAction::kCarryAndLeave, 0, Grip::kHolding, true, kNone, false, false, {0, 0, 2});
  EXPECT_EQ(st::decide(good, o).status, core::Status::kInvalidInput);  // not a permutation
  core::TaskFacts wrong;
  wrong.ring_count = 2;  // the table has three rings
  EXPECT_EQ(good.evaluate(wrong).status, core::Status::kFactsOutOfTable);
}

// A small world: scripted observations that respond to the chosen action, so that the state
// machine of the paper is seen to follow from the rules alone.
struct World {
  std::array<bool, 3> on_peg{};
  Grip grip = Grip::kOpen;
  bool at_start = false;
  bool tracking = false;
  TaskAction current = TaskAction::kMoveToStart;
  int target = -1;
  std::array<int32_t, core::kMaxRings> attempts{};  ///< Move and Grasp starts per ring, as the controller counts them
};

// fail_grasp_of: the ring whose grasps close on nothing, `failures` times; drop_ring: the ring that
// falls once while carried.
std::vector<std::string> run_world(World w, int fail_grasp_of, int drop_ring, int failures = 1) {
  const auto e = st::shipped_engine();
  std::vector<std::string> trace;
  for (int tick = 0; tick < 200; ++tick) {
    auto o = observation(w.current, w.target, w.grip, w.tracking, w.on_peg, w.at_start);
    o.grasp_attempts = w.attempts;
    const auto d = st::decide(e, o);
    EXPECT_TRUE(core::is_ok(d.status)) << core::status_name(d.status);
    if (d.decided_by >= 0 && d.action == TaskAction::kMoveAndGrasp) ++w.attempts[static_cast<std::size_t>(d.target_ring)];
    if (d.action != w.current || d.target_ring != w.target)
      trace.push_back(std::string(st::action_name(d.action)) +
                      (d.target_ring >= 0 ? ":" + st::shipped().ring_names[static_cast<std::size_t>(d.target_ring)] : ""));
    w.current = static_cast<TaskAction>(d.action);
    w.target = d.target_ring;
    // The world's response to the action (what the controller and the scene would do).
    switch (d.action) {
      case TaskAction::kMoveToStart: w.at_start = true; w.grip = Grip::kOpen; break;
      case TaskAction::kMoveAndGrasp:
        w.at_start = false;
        if (w.grip != Grip::kOpen) { w.grip = Grip::kOpen; break; }
        if (fail_grasp_of == w.target) {
          w.grip = Grip::kEmpty;
          if (--failures == 0) fail_grasp_of = -1;
        }
        else { w.grip = Grip::kHolding; w.tracking = true; }
        break;
      case TaskAction::kCarryAndLeave:
        if (drop_ring == w.target) { w.grip = Grip::kEmpty; w.tracking = false; drop_ring = -1; break; }
        w.on_peg[static_cast<std::size_t>(w.target)] = true;
        w.grip = Grip::kOpen;
        w.tracking = false;
        break;
      case TaskAction::kDrop: w.grip = Grip::kOpen; w.tracking = false; break;
      case TaskAction::kEnd:
      case TaskAction::kStop: return trace;
    }
  }
  return trace;
}

TEST(KnowledgeRules, StateMachineFollowsFromTheRules) {
  const auto trace = run_world(World{}, -1, -1);
  const std::vector<std::string> expected = {
      "MoveAndGrasp:ring_green", "CarryAndLeave:ring_green", "MoveAndGrasp:ring_red", "CarryAndLeave:ring_red",
      "MoveAndGrasp:ring_blue", "CarryAndLeave:ring_blue", "End:ring_blue"};
  EXPECT_EQ(trace, expected);
}

TEST(KnowledgeRules, FailedGraspAndDropReplanFromTheSameRing) {
  const auto trace = run_world(World{}, /*fail_grasp_of=*/0, /*drop_ring=*/2);
  const std::vector<std::string> expected = {
      "MoveAndGrasp:ring_green", "CarryAndLeave:ring_green", "MoveAndGrasp:ring_red",
      "Drop:ring_red", "MoveAndGrasp:ring_red",  // grasp closed on nothing: again
      "CarryAndLeave:ring_red", "MoveAndGrasp:ring_blue", "CarryAndLeave:ring_blue",
      "Drop:ring_blue", "MoveAndGrasp:ring_blue",  // ring fell while carrying: again
      "CarryAndLeave:ring_blue", "End:ring_blue"};
  EXPECT_EQ(trace, expected);
}

TEST(KnowledgeRules, GraspsThatAlwaysFailEndInAStopAfterTheMaximumOfAttempts) {
  // Red never closes on anything. Before Stop existed this looped until the time limit; now the
  // ontology's maximum (4 starts of Move and Grasp) ends it with Stop aimed at red.
  ASSERT_EQ(st::shipped().thresholds.max_grasp_attempts, 4);
  const auto trace = run_world(World{}, /*fail_grasp_of=*/0, /*drop_ring=*/-1, /*failures=*/1000);
  const std::vector<std::string> expected = {
      "MoveAndGrasp:ring_green", "CarryAndLeave:ring_green",
      "MoveAndGrasp:ring_red", "Drop:ring_red", "MoveAndGrasp:ring_red", "Drop:ring_red",
      "MoveAndGrasp:ring_red", "Drop:ring_red", "MoveAndGrasp:ring_red", "Drop:ring_red",
      "Stop:ring_red"};
  EXPECT_EQ(trace, expected);
  // Three failures leave the fourth attempt, which succeeds: the task ends normally.
  const auto recovered = run_world(World{}, 0, -1, 3);
  ASSERT_FALSE(recovered.empty());
  EXPECT_EQ(recovered.back(), "End:ring_blue");
  EXPECT_EQ(std::count(recovered.begin(), recovered.end(), "MoveAndGrasp:ring_red"), 4);
}

TEST(KnowledgeRules, FailedGraspAfterThreeEarlierAttemptsDropsThenStops) {
  const auto e = st::shipped_engine();
  // The fourth Move and Grasp of red (three earlier ones) closed on nothing: Drop, as before.
  auto o = observation(TaskAction::kMoveAndGrasp, 0, Grip::kEmpty, false, kNone, false, false, {0, 1, 2});
  o.grasp_attempts = {4, 0, 0, 0};
  auto d = st::decide(e, o);
  EXPECT_EQ(d.action, TaskAction::kDrop);
  EXPECT_EQ(st::decided_by(d), "rule-3-grasp-failed");
  // Gripper open after the drop: red is next but exhausted, so Stop aimed at red, not MoveAndGrasp.
  o = observation(TaskAction::kDrop, 0, Grip::kOpen, false, kNone, false, false, {0, 1, 2});
  o.grasp_attempts = {4, 0, 0, 0};
  d = st::decide(e, o);
  EXPECT_EQ(d.status, core::Status::kOk);
  EXPECT_EQ(d.action, TaskAction::kStop);
  EXPECT_EQ(d.target_ring, 0);
  EXPECT_EQ(d.target_peg, 0);
  EXPECT_TRUE(d.open_gripper);
  EXPECT_EQ(st::decided_by(d), "rule-6-attempts-exhausted[ring_red]");
  EXPECT_TRUE(st::fired(d, "rule-5-replan"));
  EXPECT_TRUE(st::fired(d, "rule-2-move-and-grasp[ring_red]"));  // outranked: 25 against 20
  // One attempt fewer: grasp red again.
  o.grasp_attempts = {3, 0, 0, 0};
  d = st::decide(e, o);
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
  EXPECT_EQ(d.target_ring, 0);
  // Another ring's attempts do not matter: only the next ring's do.
  o.grasp_attempts = {3, 9, 9, 0};
  EXPECT_EQ(st::decide(e, o).action, TaskAction::kMoveAndGrasp);
}

TEST(KnowledgeRules, StopAlsoWhenTheNextRingAfterALeftRingIsExhausted) {
  const auto e = st::shipped_engine();
  // Green (first) left on its peg; red is next and exhausted.
  auto o = observation(TaskAction::kCarryAndLeave, 1, Grip::kOpen, false, {false, true, false});
  o.grasp_attempts = {5, 1, 0, 0};
  const auto d = st::decide(e, o);
  EXPECT_EQ(d.action, TaskAction::kStop);
  EXPECT_EQ(d.target_ring, 0);
  EXPECT_TRUE(st::fired(d, "rule-4-ring-left[ring_green]"));
  EXPECT_EQ(st::decided_by(d), "rule-6-attempts-exhausted[ring_red]");
}

TEST(KnowledgeRules, StopIsTerminal) {
  const auto e = st::shipped_engine();
  for (int g = 0; g < 3; ++g)
    for (int pegs = 0; pegs < 8; ++pegs) {
      auto o = observation(TaskAction::kStop, 0, static_cast<Grip>(g), pegs & 1, {bool(pegs & 1), bool(pegs & 2), bool(pegs & 4)},
                           g == 0);
      o.grasp_attempts = {4, 4, 4, 0};
      const auto d = st::decide(e, o);
      EXPECT_EQ(d.status, core::Status::kActionKept);
      EXPECT_EQ(d.action, TaskAction::kStop);
      EXPECT_EQ(d.target_ring, 0);
      EXPECT_EQ(d.fired_count, 0);
      EXPECT_TRUE(d.open_gripper);
    }
}

TEST(KnowledgeRules, AttemptsExhaustedIsAPredicateOfTheCountAndTheMaximum) {
  core::FactThresholds t;
  EXPECT_EQ(t.max_grasp_attempts, 4);  // core's default agrees with the shipped ontology
  auto o = observation(TaskAction::kDrop, -1, Grip::kOpen, false, kNone);
  o.grasp_attempts = {3, 4, 7, 0};
  EXPECT_FALSE(core::ring_attempts_exhausted(o, t, 0));
  EXPECT_TRUE(core::ring_attempts_exhausted(o, t, 1));
  EXPECT_TRUE(core::ring_attempts_exhausted(o, t, 2));
  EXPECT_FALSE(core::ring_attempts_exhausted(o, t, 3));   // not a ring of this task
  EXPECT_FALSE(core::ring_attempts_exhausted(o, t, -1));
  core::TaskFacts f;
  ASSERT_EQ(core::compute_facts(o, t, f), core::Status::kOk);
  EXPECT_FALSE(f.bits.test(core::kFactRingExhausted + 0));
  EXPECT_TRUE(f.bits.test(core::kFactRingExhausted + 1));
  EXPECT_TRUE(f.bits.test(core::kFactRingExhausted + 2));
  t.max_grasp_attempts = 8;
  ASSERT_EQ(core::compute_facts(o, t, f), core::Status::kOk);
  EXPECT_FALSE(f.bits.test(core::kFactRingExhausted + 2));
  // A negative count is an invalid observation; an unused ring's entry is not looked at.
  o.grasp_attempts = {0, -1, 0, 0};
  EXPECT_EQ(core::validate(o), core::Status::kInvalidInput);
  EXPECT_EQ(core::compute_facts(o, t, f), core::Status::kInvalidInput);
  o.grasp_attempts = {0, 0, 0, -1};
  EXPECT_EQ(core::validate(o), core::Status::kOk);
  // The blocks follow each other in order (per ring: kMaxRings = 8 indices; per action: kMaxActions = 8).
  static_assert(core::kFactRingOnPeg == 8 && core::kFactNextRing == 16 && core::kFactTargetRing == 24);
  static_assert(core::kFactCurrentAction == 32 && core::kFactRingExhausted == 40 && core::kFactRingSeenRecently == 48);
  static_assert(core::kFactPegsKnown == 56 && core::kFactWaitExpired == 57 && core::kFactLooksExhausted == 58 &&
                core::kFactAwaitsPlacement == 59 && core::kFactStageRingsPlaced == 60 && core::kFactFinalStage == 61 &&
                core::kFactPlacementsSeen == 62 && core::kFactRingOutOfReach == 63 && core::kFactPushesExhausted == 71 &&
                core::kFactMotionDone == 79 && core::kFirstDerivedFact == 80);
  // The pushes: at the ontology's maximum a ring's are used up, below it not; negative is invalid.
  o.grasp_attempts = {0, 0, 0, 0};
  o.push_attempts = {0, 2, 1, 0};
  ASSERT_EQ(core::compute_facts(o, t, f), core::Status::kOk);
  EXPECT_FALSE(f.bits.test(core::kFactPushesExhausted + 0));
  EXPECT_TRUE(f.bits.test(core::kFactPushesExhausted + 1));
  EXPECT_FALSE(f.bits.test(core::kFactPushesExhausted + 2));
  o.push_attempts = {0, 0, -1, 0};
  EXPECT_EQ(core::compute_facts(o, t, f), core::Status::kInvalidInput);
}

TEST(KnowledgeRules, ARingUnderAnotherIsTakenAfterTheOneOnTop) {
  // Found on physics (seed 24122030, episode 64): the red ring, dropped, came to rest on the green
  // one, the first of the sequence; no grasp of the green ring keeps a finger off the red one, and
  // the task stopped. The next ring is the one on top, then the one beneath.
  const auto e = st::shipped_engine();
  auto o = observation(TaskAction::kMoveToStart, -1, Grip::kOpen, false, kNone, true);  // sequence green, red, blue
  ASSERT_EQ(core::next_ring(o), 1);
  o.covered_by[1] = 0;  // red lies on green
  EXPECT_EQ(core::next_ring(o), 0);
  const auto d = st::decide(e, o);
  EXPECT_EQ(d.action, TaskAction::kMoveAndGrasp);
  EXPECT_EQ(d.target_ring, 0);
  EXPECT_EQ(st::decided_by(d), "rule-2-move-and-grasp[ring_red]");
  // Up the pile: blue on red on green.
  o.covered_by[0] = 2;
  EXPECT_EQ(core::next_ring(o), 2);
  // A ring on top that sits on its peg is not taken off it.
  o.ring_on_peg[2] = true;
  EXPECT_EQ(core::next_ring(o), 0);
  o.ring_on_peg[2] = false;
  // A cycle (no pile has one) ends after ring_count steps; an index outside the task, or the ring
  // itself, is invalid input.
  o.covered_by = {2, 0, 1, -1, -1, -1, -1, -1};
  EXPECT_GE(core::next_ring(o), 0);
  core::TaskFacts f;
  core::FactThresholds t;
  o.covered_by = {-1, 3, -1, -1, -1, -1, -1, -1};
  EXPECT_EQ(core::compute_facts(o, t, f), core::Status::kInvalidInput);
  o.covered_by = {-1, 1, -1, -1, -1, -1, -1, -1};
  EXPECT_EQ(core::validate(o), core::Status::kInvalidInput);
}

TEST(KnowledgeRules, ARingIsSeenRecentlyUpToTheThresholdAndOnlyWhenSeenSinceItsRelease) {
  auto o = st::observation(TaskAction::kDrop, 0, st::Grip::kOpen, false, {false, false, false});
  core::FactThresholds t;
  t.ring_recent_ns = 500;
  o.ring_sighting_age_ns = {0, 500, 501, -1, 0, 0, 0, 0};
  core::TaskFacts f;
  ASSERT_EQ(core::compute_facts(o, t, f), core::Status::kOk);
  EXPECT_TRUE(f.bits.test(core::kFactRingSeenRecently + 0));   // just seen
  EXPECT_TRUE(f.bits.test(core::kFactRingSeenRecently + 1));   // exactly the threshold old
  EXPECT_FALSE(f.bits.test(core::kFactRingSeenRecently + 2));  // one ns older
  EXPECT_FALSE(f.bits.test(core::kFactRingSeenRecently + 3));  // no ring 3 in this task (and no sighting)
  EXPECT_FALSE(core::ring_seen_recently(o, t, 3));
  EXPECT_FALSE(core::ring_seen_recently(o, t, -1));
  o.ring_sighting_age_ns[0] = -1;  // not seen whole since its release
  EXPECT_FALSE(core::ring_seen_recently(o, t, 0));
  t.ring_recent_ns = 501;
  EXPECT_TRUE(core::ring_seen_recently(o, t, 2));
  // The controller's default is the setting's default (perception.ring_not_found_ns, 1 s).
  EXPECT_EQ(core::FactThresholds{}.ring_recent_ns, core::ControllerSettings{}.perception.ring_not_found_ns);
}

TEST(KnowledgeRules, LooksAreExhaustedAtTheMaximumOrWithNowhereToLookFrom) {
  auto o = st::observation(TaskAction::kMoveToStart, -1, st::Grip::kOpen, false, {false, false, false});
  core::FactThresholds t;
  EXPECT_EQ(t.max_look_attempts, 2);
  EXPECT_EQ(st::shipped().thresholds.max_look_attempts, 2);  // the shipped ontology's maxLookAttempts
  o.look_attempts = 1;
  EXPECT_FALSE(core::looks_exhausted(o, t));
  o.look_attempts = 2;
  EXPECT_TRUE(core::looks_exhausted(o, t));
  t.max_look_attempts = 3;
  EXPECT_FALSE(core::looks_exhausted(o, t));
  o.can_look = false;
  EXPECT_TRUE(core::looks_exhausted(o, t));
  o.can_look = true;
  o.look_attempts = -1;
  EXPECT_EQ(core::validate(o), core::Status::kInvalidInput);
  o.look_attempts = 0;
  o.pegs_known = true;
  o.wait_expired = true;
  o.awaits_placement = true;
  core::TaskFacts f;
  ASSERT_EQ(core::compute_facts(o, t, f), core::Status::kOk);
  EXPECT_TRUE(f.bits.test(core::kFactPegsKnown) && f.bits.test(core::kFactWaitExpired) && f.bits.test(core::kFactAwaitsPlacement));
  EXPECT_FALSE(f.bits.test(core::kFactLooksExhausted));
}

TEST(KnowledgeRules, AWaitThatRanOutLooksAsideWhileLooksAreLeftThenTheRulesChooseNothingNew) {
  const auto& k = st::shipped();
  const auto e = st::shipped_engine();
  // Ready for the green ring (at the start, gripper open): Rule 2 chooses it.
  auto o = st::observation(TaskAction::kMoveToStart, -1, st::Grip::kOpen, false, {false, false, false}, true);
  const auto plain = st::decide(k, e, o);
  ASSERT_EQ(plain.action, TaskAction::kMoveAndGrasp);
  // The wait for it ran out with a look left: LookAside outranks Rule 2 and keeps the target.
  o.wait_expired = true;
  o.look_attempts = k.thresholds.max_look_attempts - 1;
  const auto look = st::decide(k, e, o);
  EXPECT_EQ(look.status, core::Status::kOk);
  EXPECT_EQ(look.action, TaskAction::kLookAside);
  EXPECT_EQ(look.target_ring, -1);
  EXPECT_EQ(k.rule_names[static_cast<std::size_t>(look.decided_by)], "rule-7-look-aside");
  EXPECT_EQ(core::motion_of(k.table, look.action), core::ActionMotion::kLookAside);
  // The looks used up (the ontology's maxLookAttempts): the decision without the wait, rule for rule.
  o.look_attempts = k.thresholds.max_look_attempts;
  const auto none = st::decide(k, e, o);
  EXPECT_EQ(none.action, plain.action);
  EXPECT_EQ(none.decided_by, plain.decided_by);
  EXPECT_EQ(none.fired_count, plain.fired_count);
  // Nowhere to look from counts as none left.
  o.look_attempts = 0;
  o.can_look = false;
  EXPECT_EQ(st::decide(k, e, o).action, plain.action);
  // A placement awaited looks aside the same (the rule does not ask what is awaited).
  o.can_look = true;
  o.awaits_placement = true;
  EXPECT_EQ(st::decide(k, e, o).action, TaskAction::kLookAside);
}

TEST(KnowledgeRules, AHandMadeTableWithStopEvaluates) {
  core::RuleTable t = st::table_with_shipped_actions();
  t.ring_count = 2;
  t.ring_peg = {1, 0, 0, 0};
  t.fact_count = core::kFirstDerivedFact;
  t.rule_count = 1;
  t.rules[0].require.set(core::kFactRingExhausted + 1);
  t.rules[0].action = static_cast<int8_t>(TaskAction::kStop);
  t.rules[0].target_ring = 1;
  core::RuleEngine e;
  ASSERT_EQ(e.configure(t), core::Status::kOk);
  core::TaskFacts f;
  f.ring_count = 2;
  f.bits.set(core::kFactRingExhausted + 1);
  const auto d = e.evaluate(f);
  EXPECT_EQ(d.status, core::Status::kOk);
  EXPECT_EQ(d.action, TaskAction::kStop);
  EXPECT_EQ(d.target_ring, 1);
  EXPECT_EQ(d.target_peg, 0);
  EXPECT_TRUE(d.open_gripper);
  t.rules[0].action = static_cast<int8_t>(st::kTaskActionCount);  // no such action
  EXPECT_EQ(e.configure(t), core::Status::kRuleTableInvalid);
}

TEST(KnowledgeRules, ZeroAllocationsPerEvaluation) {
  if (!st::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const auto e = st::shipped_engine();
  const auto o = observation(TaskAction::kCarryAndLeave, 1, Grip::kOpen, false, {false, true, false});
  const core::FactThresholds th = st::shipped().thresholds;
  core::TaskFacts f;
  int kept = 0;
  st::AllocGuard guard;
  for (int i = 0; i < 1000; ++i) {
    (void)core::compute_facts(o, th, f);
    const core::Decision d = e.evaluate(f);
    kept += d.fired_count;
  }
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_GT(kept, 0);
}

TEST(KnowledgeRules, TwoRunsGiveIdenticalDecisions) {
  const auto a = st::shipped_engine();
  const auto b = st::shipped_engine();
  for (int c = 0; c < st::kTaskActionCount; ++c)
    for (int g = 0; g < 3; ++g)
      for (int peg = 0; peg < 8; ++peg) {
        const auto o = observation(static_cast<TaskAction>(c), 1, static_cast<Grip>(g), peg & 1,
                                   {bool(peg & 1), bool(peg & 2), bool(peg & 4)}, g == 0);
        EXPECT_EQ(st::to_text(st::decide(a, o)), st::to_text(st::decide(b, o)));
        EXPECT_EQ(st::to_text(st::decide(a, o)), st::to_text(st::decide(a, o)));
      }
}

}  // namespace

namespace {

TEST(KnowledgeRules, ThresholdsComeFromTheOntologysDatatypeRestrictions) {
  // The shipped file states 5 mm, 40 mm and 4 mm; core's defaults agree with it.
  const core::FactThresholds& t = st::shipped().thresholds;
  EXPECT_EQ(t.start_tolerance, 0.005);
  EXPECT_EQ(t.open_width, 0.04);
  EXPECT_EQ(t.ring_width_min, 0.004);
  // Boundaries as the predicates compute them (the Konclude test checks the same intervals).
  auto o = observation(TaskAction::kMoveAndGrasp, 0, Grip::kOpen, false, kNone);
  o.gripper_width = 0.04;
  EXPECT_TRUE(core::gripper_open(o, t));
  EXPECT_FALSE(core::gripper_holds_ring(o, t));
  o.gripper_width = std::nextafter(0.04, 0.0);
  EXPECT_FALSE(core::gripper_open(o, t));
  EXPECT_TRUE(core::gripper_holds_ring(o, t));
  o.gripper_width = 0.004;
  EXPECT_TRUE(core::gripper_holds_ring(o, t));
  o.gripper_width = std::nextafter(0.004, 0.0);
  EXPECT_FALSE(core::gripper_holds_ring(o, t));
  o.start_position = core::Vec3::Zero();
  o.ee_position = core::Vec3(0.005, 0.0, 0.0);
  EXPECT_TRUE(core::ee_at_start(o, t));
  o.ee_position = core::Vec3(std::nextafter(0.005, 1.0), 0.0, 0.0);
  EXPECT_FALSE(core::ee_at_start(o, t));
}

}  // namespace
