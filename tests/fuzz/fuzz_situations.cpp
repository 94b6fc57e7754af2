// Fuzz target: arbitrary bytes as a situations file for `surgauto rules --situations`
// (knowledge::parse_situations against the shipped ontology). Situations that parse have facts the
// rule engine evaluates to a valid action or a documented status; a bad file is an InputError
// naming the file and the line (syntax) or the situation and field.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/core/rule_engine.hpp"
#include "surgauto/knowledge/situations.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const knowledge::CompiledKnowledge k = knowledge::load_knowledge(SURGAUTO_FIXTURES_DIR "/tasks/peg_and_ring/ontology.owx");
  static const core::RuleEngine engine = [] {
    core::RuleEngine e;
    if (e.configure(k.table) != core::Status::kOk) std::abort();
    return e;
  }();
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_situations", "fuzz.json", fuzz::Place::kLineOrField, [&] {
    for (const auto& s : knowledge::parse_situations(text, "fuzz.json", k)) {
      const core::Decision d = engine.evaluate(s.facts);
      if (core::is_ok(d.status) && (d.action < 0 || d.action >= k.table.action_count)) fuzz::violated("fuzz_situations", "an ok decision with an invalid action");
      if (d.fired_count < 0 || d.fired_count > k.table.rule_count) fuzz::violated("fuzz_situations", "fired count out of range");
    }
  });
  return 0;
}
