// Fuzz target: arbitrary bytes as a PCD file (ascii or binary, camera::parse_pcd). A cloud that
// decodes is organised (width x height points, rgb empty or one per point); a bad one is an
// InputError naming the file (and the line, or the byte offset of truncated binary data).
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/camera/frame_io.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_pcd", "fuzz.pcd", fuzz::Place::kLineOrField, [&] {
    const camera::PcdCloud c = camera::parse_pcd(bytes, "fuzz.pcd");
    const std::size_t n = static_cast<std::size_t>(c.width) * static_cast<std::size_t>(c.height);
    if (c.width < 1 || c.height < 1 || c.xyz.size() != 3 * n || (!c.rgb.empty() && c.rgb.size() != 3 * n))
      fuzz::violated("fuzz_pcd", "a decoded cloud whose arrays do not match width x height");
  });
  return 0;
}
