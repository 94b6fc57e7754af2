#pragma once
// The task-rule engine: every tick it evaluates the compiled rule table on the tick's facts and
// returns the action to perform, its target ring and peg, and which rules fired (by index into
// the table; names are resolved outside the tick). When no action rule fires the current action
// continues; that is how the paper's state machine follows from Rules 1-5 (docs/knowledge.md).
#include <array>
#include <cstdint>

#include "surgauto/core/capacity.hpp"
#include "surgauto/core/rule_table.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/core/action_spec.hpp"
#include "surgauto/core/task_facts.hpp"

namespace surgauto::core {

/// What the rules decided at one tick.
struct Decision {
  ActionId action = 0;       ///< index into the table's actions
  int8_t target_ring = -1;   ///< ring index the action is aimed at, -1 for none
  int8_t target_peg = -1;    ///< that ring's peg, -1 for none
  bool open_gripper = true;  ///< the action commands an open gripper (its ActionSpec)
  int16_t decided_by = -1;   ///< table index of the rule that chose the action, -1 if kept
  int8_t fired_count = 0;
  std::array<uint8_t, kMaxRules> fired{};  ///< table indices of the rules that fired, in order
  FactSet facts;             ///< the tick's facts after the rules (observed + derived)
  Status status = Status::kNotConfigured;
};

class RuleEngine {
 public:
  /// Set-up: copies and validates the table. Returns kOk or the table's error.
  Status configure(const RuleTable& table) noexcept;

  /// One tick. Real-time safe: no allocation, no I/O, no throw; bounded by kMaxRules.
  /// Status kOk when a rule chose the action, kActionKept when none did (the current action and
  /// target continue), an error (with a safe decision: keep the current action, target and its
  /// gripper command) for an unconfigured engine, facts outside the table, or a tie between
  /// different decisions of equal priority.
  Decision evaluate(const TaskFacts& facts) const noexcept;

  const RuleTable& table() const noexcept { return table_; }
  bool configured() const noexcept { return configured_; }

 private:
  RuleTable table_{};
  bool configured_ = false;
};

}  // namespace surgauto::core
