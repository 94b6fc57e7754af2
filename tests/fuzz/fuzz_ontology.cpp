// Fuzz target: arbitrary bytes as an OWL/XML ontology. The loader must either compile it or
// throw surgauto::io::InputError; any other exception, crash or sanitizer report is a failure.
// A table that compiles must pass core's validate() and configure an engine.
// Its ASP export keeps every ontology text inside comments and strings.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/asp_export.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const knowledge::CompiledKnowledge k = knowledge::compile_rules(knowledge::read_ontology_text(text, "fuzz.owx"));
    core::RuleEngine e;
    if (e.configure(k.table) != core::Status::kOk) {
      std::fprintf(stderr, "fuzz_ontology: a compiled table failed validation\n");
      std::abort();
    }
    if (k.rule_names.size() != static_cast<std::size_t>(k.table.rule_count)) std::abort();
    core::TaskFacts f;
    f.ring_count = static_cast<int8_t>(k.table.ring_count);
    const core::Decision d = e.evaluate(f);
    if (d.action < 0 || d.action >= k.table.action_count) std::abort();
    // The ASP export of any compiled table: every line of it outside a comment is a program
    // line (no ontology text can leak out of a comment), one rule head per ground rule.
    const std::string program = knowledge::asp_program(k, "fuzz.owx");
    static const char* const kStarts[] = {"ring(", "action(", "rule_name(", "fired(", "holds(", "chooses(", "#defined ",
                                          "#show ", "candidate(", "outranked(", "top(", "conflict(", "later_top(",
                                          "decided(", "has_decision(", "status(", "chosen(", "peg_of(", "gripper(",
                                          "rule_of(", "decision("};
    int heads = 0;
    for (std::size_t at = 0; at < program.size();) {
      const std::size_t end = std::min(program.find('\n', at), program.size());
      const std::string line = program.substr(at, end - at);
      at = end + 1;
      if (line.empty() || line[0] == '%') continue;
      bool known = false;
      for (const char* s : kStarts) known = known || line.rfind(s, 0) == 0;
      if (!known) {
        std::fprintf(stderr, "fuzz_ontology: ASP export line outside a comment: %s\n", line.c_str());
        std::abort();
      }
      heads += line.rfind("fired(S, ", 0) == 0;
    }
    if (heads != k.table.rule_count) std::abort();
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    if (what.compare(0, 9, "fuzz.owx:") != 0) {
      std::fprintf(stderr, "fuzz_ontology: error without the file name: %s\n", e.what());
      std::abort();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_ontology: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
