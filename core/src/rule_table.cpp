// The rule-table check (rule_table.hpp).
#include "surgauto/core/rule_table.hpp"

#include <cmath>

#include "surgauto/core/task_facts.hpp"

namespace surgauto::core {
namespace {

bool facts_in(const FactSet& s, int fact_count) noexcept {
  for (int i = fact_count; i < kMaxFacts; ++i)
    if (s.test(i)) return false;
  return true;
}

}  // namespace

uint32_t targeted_actions(const RuleTable& t) noexcept {
  uint32_t m = 0;
  for (int a = 0; a < t.action_count && a < kMaxActions; ++a)
    if (is_targeted(t.actions[static_cast<std::size_t>(a)].motion)) m |= 1u << a;
  return m;
}

Status validate(const RuleTable& t) noexcept {
  if (t.rule_count < 0 || t.rule_count > kMaxRules) return Status::kRuleTableInvalid;
  if (t.fact_count < kFirstDerivedFact || t.fact_count > kMaxFacts) return Status::kRuleTableInvalid;
  if (t.ring_count < 1 || t.ring_count > kMaxRings) return Status::kRuleTableInvalid;
  for (int r = 0; r < t.ring_count; ++r)
    if (t.ring_peg[static_cast<std::size_t>(r)] < 0 || t.ring_peg[static_cast<std::size_t>(r)] >= kMaxPegs)
      return Status::kRuleTableInvalid;
  if (t.stage_count < 1 || t.stage_count > kMaxStages) return Status::kRuleTableInvalid;
  for (int s = 1; s < t.stage_count; ++s)
    for (int r = 0; r < t.ring_count; ++r) {
      const int8_t p = t.stage_ring_peg[static_cast<std::size_t>(s)][static_cast<std::size_t>(r)];
      if (p < 0 || p >= kMaxPegs) return Status::kRuleTableInvalid;
    }
  if (t.action_count < 1 || t.action_count > kMaxActions) return Status::kRuleTableInvalid;
  for (int a = 0; a < t.action_count; ++a) {
    const ActionSpec& x = t.actions[static_cast<std::size_t>(a)];
    if (!is_valid(x.motion) || x.gesture < kNoGesture || x.gesture >= kMaxGestures) return Status::kRuleTableInvalid;
    if (!(std::isfinite(x.obstacle_radius) && x.obstacle_radius > 0.0)) return Status::kRuleTableInvalid;
  }
  if (t.initial_action < 0 || t.initial_action >= t.action_count ||
      t.actions[static_cast<std::size_t>(t.initial_action)].motion != ActionMotion::kToStart)
    return Status::kRuleTableInvalid;
  for (const int16_t f : t.conclusion_fact)
    if (f != -1 && (f < kFirstDerivedFact || f >= t.fact_count)) return Status::kRuleTableInvalid;
  FactSet consumed;  // derived facts that an earlier rule already tested
  for (int i = 0; i < t.rule_count; ++i) {
    const CompiledRule& r = t.rules[static_cast<std::size_t>(i)];
    if (r.action < -1 || r.action >= t.action_count) return Status::kRuleTableInvalid;
    if (r.target_ring < -1 || r.target_ring >= t.ring_count) return Status::kRuleTableInvalid;
    if (r.target_ring >= 0 && r.action < 0) return Status::kRuleTableInvalid;
    if (!facts_in(r.require, t.fact_count) || !facts_in(r.forbid, t.fact_count) ||
        !facts_in(r.derive, t.fact_count))
      return Status::kRuleTableInvalid;
    for (int f = 0; f < kFirstDerivedFact; ++f)
      if (r.derive.test(f)) return Status::kRuleTableInvalid;  // rules never overwrite observations
    // Order: every rule that derives a fact comes before every rule that tests it.
    if (!r.derive.disjoint(consumed)) return Status::kRuleTableInvalid;
    consumed |= r.require;
    consumed |= r.forbid;
  }
  return Status::kOk;
}

}  // namespace surgauto::core
