// Fuzz target: arbitrary bytes as a frame's camera.json (camera::parse_camera_json). A camera
// that decodes has a size 1..8192, positive finite focal lengths and a rigid base_from_camera;
// camera_json() of it decodes to the same camera (a fixed point). A bad file is an InputError
// naming the file and the line (syntax) or the key.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/camera/frame_io.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_camera_json", "camera.json", fuzz::Place::kLineOrField, [&] {
    scene::CameraModel c;
    int64_t t = 0;
    camera::parse_camera_json(text, "camera.json", c, t);
    if (c.width < 1 || c.height < 1 || c.width > 8192 || c.height > 8192 || !(c.fx > 0) || !(c.fy > 0) ||
        !std::isfinite(c.fx) || !std::isfinite(c.fy) || !c.base_from_camera.matrix().allFinite())
      fuzz::violated("fuzz_camera_json", "a decoded camera out of its documented range");
    const std::string once = camera::camera_json(c, t);
    scene::CameraModel c2;
    int64_t t2 = 0;
    camera::parse_camera_json(once, "camera.json", c2, t2);
    if (camera::camera_json(c2, t2) != once) fuzz::violated("fuzz_camera_json", "camera_json() does not read back to itself");
  });
  return 0;
}
