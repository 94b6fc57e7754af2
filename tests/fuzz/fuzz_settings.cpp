// Fuzz target: arbitrary bytes as the controller settings blob of a session (io::parse_settings).
// Settings that parse format to text that parses to the same settings, byte for byte; a bad blob
// is an InputError naming the blob and the line.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/io/settings_text.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_settings", "settings", fuzz::Place::kLine, [&] {
    const std::string once = io::format_settings(io::parse_settings(text, "settings"));
    if (io::format_settings(io::parse_settings(once, "settings")) != once)
      fuzz::violated("fuzz_settings", "format_settings() does not read back to itself");
  });
  return 0;
}
