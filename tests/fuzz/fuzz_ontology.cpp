// Fuzz target: arbitrary bytes as an OWL/XML ontology. The loader must either compile it or
// throw surgauto::io::InputError; any other exception, crash or sanitizer report is a failure.
// A table that compiles must pass core's validate() and configure an engine.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "surgauto/core/rule_engine.hpp"
#include "surgauto/io/input_error.hpp"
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
    if (!core::is_valid(d.action)) std::abort();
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
