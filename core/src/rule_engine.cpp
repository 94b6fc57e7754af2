// The rule engine (rule_engine.hpp).
#include "surgauto/core/rule_engine.hpp"

namespace surgauto::core {

Status RuleEngine::configure(const RuleTable& table) noexcept {
  configured_ = false;
  const Status s = validate(table);
  if (!is_ok(s)) return s;
  table_ = table;
  configured_ = true;
  return Status::kOk;
}

Decision RuleEngine::evaluate(const TaskFacts& facts) const noexcept {
  Decision d;
  const bool action_ok = facts.current_action >= 0 && facts.current_action < table_.action_count;
  d.action = action_ok ? facts.current_action : table_.initial_action;
  d.target_ring = facts.target_ring;
  d.facts = facts.bits;
  const auto keep = [&](Status s) noexcept {
    d.decided_by = -1;
    d.target_peg = (d.target_ring >= 0 && d.target_ring < table_.ring_count)
                       ? table_.ring_peg[static_cast<std::size_t>(d.target_ring)] : int8_t{-1};
    d.open_gripper = table_.actions[static_cast<std::size_t>(d.action)].opens_gripper;
    d.status = s;
    return d;
  };
  if (!configured_) return keep(Status::kNotConfigured);
  if (!action_ok || facts.ring_count != table_.ring_count ||
      facts.target_ring < -1 || facts.target_ring >= table_.ring_count) {
    d.target_ring = -1;
    return keep(Status::kFactsOutOfTable);
  }

  FactSet f = facts.bits;
  int best = -1;
  bool tie = false;
  for (int i = 0; i < table_.rule_count; ++i) {
    const CompiledRule& r = table_.rules[static_cast<std::size_t>(i)];
    if (!f.contains_all(r.require) || !f.disjoint(r.forbid)) continue;
    f |= r.derive;
    d.fired[static_cast<std::size_t>(d.fired_count++)] = static_cast<uint8_t>(i);
    if (r.action < 0) continue;
    if (best < 0 || r.priority > table_.rules[static_cast<std::size_t>(best)].priority) {
      best = i;
      tie = false;
    } else if (r.priority == table_.rules[static_cast<std::size_t>(best)].priority) {
      const CompiledRule& b = table_.rules[static_cast<std::size_t>(best)];
      if (b.action != r.action || b.target_ring != r.target_ring) tie = true;
    }
  }
  d.facts = f;
  if (tie) return keep(Status::kRuleConflict);
  if (best < 0) return keep(Status::kActionKept);
  const CompiledRule& b = table_.rules[static_cast<std::size_t>(best)];
  d.action = b.action;
  if (b.target_ring >= 0) d.target_ring = b.target_ring;
  const Decision kept = keep(Status::kOk);
  Decision out = kept;
  out.decided_by = static_cast<int16_t>(best);
  return out;
}

}  // namespace surgauto::core
