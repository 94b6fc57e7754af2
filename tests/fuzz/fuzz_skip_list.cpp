// Fuzz target: arbitrary bytes as the self-collision skip list (robot::parse_skip_list, checked
// against the shipped Panda model). Every pair read names two links with collision shapes; a bad
// file is an InputError naming the file and the line.
#include <cstdint>
#include <string>

#include "fuzz_check.hpp"
#include "surgauto/robot/robot_model.hpp"

using namespace surgauto;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expect_decoded_or_input_error("fuzz_skip_list", "skip.txt", fuzz::Place::kLine, [&] {
    for (const auto& p : robot::parse_skip_list(text, "skip.txt", &model))
      if (p.a.empty() || p.b.empty() || p.a.find_first_of(" \t\n#") != std::string::npos)
        fuzz::violated("fuzz_skip_list", "a pair with an empty or malformed link name");
  });
  return 0;
}
