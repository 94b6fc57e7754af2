// Fuzz target: arbitrary bytes as the robot's URDF (robot::parse_robot_model, meshes resolved
// against the shipped robot's directory). A model that loads has 7 joints with ordered limits and
// finite frames; a bad file is an InputError naming the file.
#include <cmath>
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/robot/robot_model.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_urdf", "fuzz.urdf", fuzz::Place::kLineOrField, [&] {
    const robot::RobotModel m = robot::parse_robot_model(xml, "fuzz.urdf", SURGAUTO_FIXTURES_DIR "/robots/panda");
    for (const auto& j : m.joints)
      if (!j.origin.matrix().allFinite() || !j.axis.allFinite() || !(j.hard_lower <= j.hard_upper))
        fuzz::violated("fuzz_urdf", "a loaded joint with non-finite frame or disordered limits");
    if (!m.flange_from_tcp.matrix().allFinite()) fuzz::violated("fuzz_urdf", "a non-finite tool frame");
  });
  return 0;
}
