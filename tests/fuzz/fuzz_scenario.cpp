// Fuzz target: arbitrary bytes as a scenario YAML file (harness::parse_scenario). A scenario that
// parses formats to YAML that parses to the same scenario (format_scenario is a fixed point); a
// bad file is an InputError naming the file and the line.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "scenario.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_scenario", "scenario.yaml", fuzz::Place::kLine, [&] {
    const std::string once = harness::format_scenario(harness::parse_scenario(text, "scenario.yaml"));
    if (harness::format_scenario(harness::parse_scenario(once, "scenario.yaml")) != once)
      fuzz::violated("fuzz_scenario", "format_scenario() does not read back to itself");
  });
  return 0;
}
