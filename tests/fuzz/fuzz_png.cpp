// Fuzz target: arbitrary bytes as the colour image of a frame (camera::decode_png, what
// read_frame() uses for colour.png). An image that decodes has 3 bytes per pixel of a size
// 1..8192 a side; a bad one is an InputError naming the file.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/camera/frame_io.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_png", "colour.png", fuzz::Place::kLineOrField, [&] {
    int w = 0, h = 0;
    const std::vector<uint8_t> rgb = camera::decode_png(bytes, "colour.png", w, h);
    if (w < 1 || h < 1 || w > 8192 || h > 8192 || rgb.size() != static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 3)
      fuzz::violated("fuzz_png", "a decoded image whose size does not match its pixels");
  });
  return 0;
}
