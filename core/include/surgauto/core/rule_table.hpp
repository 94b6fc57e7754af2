#pragma once
// The compiled rule table: plain data that the knowledge adapter builds from an ontology and the
// engine evaluates. Nothing here is specific to peg-and-ring beyond the fact vocabulary of
// task_facts.hpp: another task needs another table (another .owx file), not new code.
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/fact_set.hpp"
#include "surgauto/core/capacity.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/core/task_action.hpp"

namespace surgauto::core {

/// One ground rule: fires when every `require` fact holds and no `forbid` fact holds; then adds
/// `derive` to the tick's facts and, when it has an action, proposes (action, target ring).
struct CompiledRule {
  FactSet require;          ///< facts that must hold (positive atoms)
  FactSet forbid;           ///< facts that must not hold (atoms with the value false)
  FactSet derive;           ///< facts the rule derives (available to later rules)
  int8_t action = -1;       ///< TaskAction index, or -1 for a rule that only derives facts
  int8_t target_ring = -1;  ///< ring the action is aimed at, or -1 to keep the current target
  int16_t priority = 0;     ///< higher wins when several action rules fire
  int16_t source = -1;      ///< index of the SWRL rule it was ground from (for names)
};

/// A task's rules in evaluation order (a rule comes after every rule that derives a fact it
/// needs), and the per-ring and per-action data the decision needs.
struct RuleTable {
  std::array<CompiledRule, kMaxRules> rules{};
  int32_t rule_count = 0;
  int32_t fact_count = 0;  ///< facts in use (observed vocabulary + derived), <= kMaxFacts
  int32_t ring_count = 0;
  std::array<int8_t, kMaxRings> ring_peg{};                  ///< peg index of each ring
  std::array<bool, kTaskActionCount> opens_gripper{};        ///< action commands an open gripper
};

/// Checks a table: counts in range, actions and rings valid, every rule's derived facts after
/// kFirstDerivedFact, and the order (no rule needs a derived fact that only a later rule makes).
Status validate(const RuleTable& table) noexcept;

}  // namespace surgauto::core
