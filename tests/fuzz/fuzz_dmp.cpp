// Fuzz target: arbitrary bytes as a DMP file (io::parse_dmp). A model that parses formats to
// text that parses to the same model (format_dmp is a fixed point); a bad file is an InputError
// naming the file and the line (syntax) or the key.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/io/dmp_json.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_dmp", "fuzz.dmp.json", fuzz::Place::kLineOrField, [&] {
    const std::string once = io::format_dmp(io::parse_dmp(text, "fuzz.dmp.json"));
    if (io::format_dmp(io::parse_dmp(once, "fuzz.dmp.json")) != once) fuzz::violated("fuzz_dmp", "format_dmp() does not read back to itself");
  });
  return 0;
}
