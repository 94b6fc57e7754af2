// Fuzz target: arbitrary bytes as a board (scene) YAML file (scene::parse_board). A board that
// parses formats to YAML that parses to the same board (format_board is a fixed point); a bad
// file is an InputError naming the file and the line.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_board", "board.yaml", fuzz::Place::kLine, [&] {
    const std::string once = scene::format_board(scene::parse_board(text, "board.yaml"));
    if (scene::format_board(scene::parse_board(once, "board.yaml")) != once)
      fuzz::violated("fuzz_board", "format_board() does not read back to itself");
  });
  return 0;
}
