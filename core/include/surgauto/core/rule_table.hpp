#pragma once
// The compiled rule table: plain data that the knowledge adapter builds from an ontology and the
// engine evaluates: the rules, and the task's actions (what each one runs: action_spec.hpp).
// Another task needs another table (another .owx file), not new code.
#include <array>
#include <cstdint>

#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/capacity.hpp"
#include "surgauto/core/fact_set.hpp"
#include "surgauto/core/status.hpp"

namespace surgauto::core {

/// One ground rule: fires when every `require` fact holds and no `forbid` fact holds; then adds
/// `derive` to the tick's facts and, when it has an action, proposes (action, target ring).
struct CompiledRule {
  FactSet require;          ///< facts that must hold (positive atoms)
  FactSet forbid;           ///< facts that must not hold (atoms with the value false)
  FactSet derive;           ///< facts the rule derives (available to later rules)
  ActionId action = kNoActionId;  ///< action index, or -1 for a rule that only derives facts
  int8_t target_ring = -1;  ///< ring the action is aimed at, or -1 to keep the current target
  int16_t priority = 0;     ///< higher wins when several action rules fire
  int16_t source = -1;      ///< index of the SWRL rule it was ground from (for names)
};

/// What the controller reads from the rules besides the action: a derived fact of the task
/// (surgautoRole "conclude:<name>" on its class, docs/knowledge.md). The rules conclude
/// - kAwaitsSighting: a ring is wanted but not seen recently, or the pegs are not known: wait for
///   perception (the controller times the wait, then asks the rules for a look or a stop);
/// - kNextStage: every ring was seen on its peg of a stage before the last: latch the next stage;
/// - kPlacementUnseen: a wait for a ring's place ran out with no look left: stop and say so.
enum Conclusion : int {
  kConcludeAwaitsSighting = 0,
  kConcludeNextStage = 1,
  kConcludePlacementUnseen = 2,
  kConclusionCount = 3,
};

/// A task's rules in evaluation order (a rule comes after every rule that derives a fact it
/// needs), and the per-ring and per-action data the decision needs.
struct RuleTable {
  std::array<CompiledRule, kMaxRules> rules{};
  int32_t rule_count = 0;
  int32_t fact_count = 0;  ///< facts in use (observed vocabulary + derived), <= kMaxFacts
  int32_t ring_count = 0;
  std::array<int8_t, kMaxRings> ring_peg{};                  ///< peg index of each ring (its first stage's)
  /// Stages: the task places every ring on its stage-0 peg (ring_peg), then (a stage latched once
  /// every ring is seen on its peg) on its stage-1 peg (stage_ring_peg[1]), and so on
  /// (stage_ring_peg[0] is not read: see peg_in()).
  int32_t stage_count = 1;
  std::array<std::array<int8_t, kMaxRings>, kMaxStages> stage_ring_peg{};
  int32_t action_count = 0;                                  ///< actions of the task, 1 .. kMaxActions
  std::array<ActionSpec, kMaxActions> actions{};             ///< what each action runs
  /// The action a task starts in (and falls back to): the first whose motion is to_start.
  ActionId initial_action = 0;
  /// The derived fact of each Conclusion (kFirstDerivedFact .. fact_count - 1), -1 for one the
  /// table never concludes (a table built by hand; the loader requires all of them).
  std::array<int16_t, kConclusionCount> conclusion_fact{-1, -1, -1};
};

/// The peg index of ring `ring` in stage `stage` (both in range: see validate()).
constexpr int8_t peg_in(const RuleTable& t, int stage, int ring) noexcept {
  return stage <= 0 ? t.ring_peg[static_cast<std::size_t>(ring)]
                    : t.stage_ring_peg[static_cast<std::size_t>(stage)][static_cast<std::size_t>(ring)];
}

/// The rules concluded `c` in `facts` (a decision's facts, observed and derived).
constexpr bool concluded(const RuleTable& t, const FactSet& facts, Conclusion c) noexcept {
  const int f = t.conclusion_fact[static_cast<std::size_t>(c)];
  return f >= 0 && facts.test(f);
}

/// The motion action `a` runs; kAbort for an index outside the table (a safe reading: hold).
constexpr ActionMotion motion_of(const RuleTable& t, ActionId a) noexcept {
  return a >= 0 && a < t.action_count && a < kMaxActions ? t.actions[static_cast<std::size_t>(a)].motion : ActionMotion::kAbort;
}

/// Bit a set: action a is aimed at an object (a grasp or place motion: it needs a target).
uint32_t targeted_actions(const RuleTable& table) noexcept;

/// Checks a table: counts in range, actions (motion, gesture, radius) and rings valid, the initial
/// action a to_start one, every rule's derived facts after
/// kFirstDerivedFact, and the order (no rule needs a derived fact that only a later rule makes).
Status validate(const RuleTable& table) noexcept;

}  // namespace surgauto::core
