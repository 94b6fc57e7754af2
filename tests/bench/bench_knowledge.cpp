// Benchmarks of the knowledge layer (figures in docs/knowledge.md, from ./dev bench):
//   - loading the shipped ontology: read + parse (tinyxml2) + ground + compile;
//   - one control tick: facts from the observation + rule evaluation, and evaluation alone.
#include <array>

#include <benchmark/benchmark.h>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/core/task_facts.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

using namespace surgauto;

namespace {

const char* kOwx = SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx";

void BM_LoadGroundCompile(benchmark::State& state) {
  for (auto _ : state) {
    knowledge::CompiledKnowledge k = knowledge::load_knowledge(kOwx);
    benchmark::DoNotOptimize(k.table.rule_count);
  }
}
BENCHMARK(BM_LoadGroundCompile)->Unit(benchmark::kMicrosecond);

void BM_ParseOnly(benchmark::State& state) {
  for (auto _ : state) {
    knowledge::Ontology o = knowledge::read_ontology_file(kOwx);
    benchmark::DoNotOptimize(o.rules.size());
  }
}
BENCHMARK(BM_ParseOnly)->Unit(benchmark::kMicrosecond);

// A mix of observations covering every current action, so the branch predictor sees variety.
std::array<core::TaskObservation, 16> observations() {
  std::array<core::TaskObservation, 16> out{};
  for (int i = 0; i < 16; ++i) {
    core::TaskObservation& o = out[static_cast<std::size_t>(i)];
    o.start_position = core::Vec3(0.4, 0.0, 0.3);
    o.ee_position = (i % 3 == 0) ? o.start_position : core::Vec3(0.5, 0.1, 0.05);
    o.gripper_width = (i % 3 == 0) ? 0.08 : (i % 3 == 1 ? 0.008 : 0.0);
    o.tracking_valid = i & 1;
    o.ring_count = 3;
    o.sequence = {1, 0, 2, 0};
    for (int r = 0; r < 3; ++r) o.ring_on_peg[static_cast<std::size_t>(r)] = (i >> r) & 1;
    o.current_action = static_cast<core::ActionId>(i % 6)  /* the shipped task's six actions */;
    o.target_ring = static_cast<int8_t>(i % 3);
  }
  return out;
}

void BM_Tick(benchmark::State& state) {
  const knowledge::CompiledKnowledge k = knowledge::load_knowledge(kOwx);
  core::RuleEngine e;
  (void)e.configure(k.table);
  const auto obs = observations();
  const core::FactThresholds th = k.thresholds;
  std::size_t i = 0;
  for (auto _ : state) {
    core::TaskFacts f;
    (void)core::compute_facts(obs[i++ & 15], th, f);
    core::Decision d = e.evaluate(f);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_Tick);

void BM_EvaluateOnly(benchmark::State& state) {
  const knowledge::CompiledKnowledge k = knowledge::load_knowledge(kOwx);
  core::RuleEngine e;
  (void)e.configure(k.table);
  const auto obs = observations();
  std::array<core::TaskFacts, 16> facts{};
  for (std::size_t j = 0; j < 16; ++j) (void)core::compute_facts(obs[j], k.thresholds, facts[j]);
  std::size_t i = 0;
  for (auto _ : state) {
    core::Decision d = e.evaluate(facts[i++ & 15]);
    benchmark::DoNotOptimize(d);
  }
}
BENCHMARK(BM_EvaluateOnly);

}  // namespace
