// The scenario's robot: keys: paths relative to the scenario file, a round trip through
// format_scenario (what a failed Monte Carlo episode writes), and nothing written without them.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mesh_model.hpp"
#include "scenario.hpp"

namespace {

using namespace surgauto;
namespace fs = std::filesystem;

std::string paper_text() {
  std::ifstream in(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScenarioRobot, KeysRoundTripWithAbsolutePaths) {
  const std::string dir = surgauto::testing::process_dir(std::string(SURGAUTO_BINARY_DIR) + "/test_scenario_robot");
  surgauto::testing::MeshModelOptions o;
  o.franka_like = true;
  const surgauto::testing::MeshModel m = surgauto::testing::write_mesh_model(dir + "/models", o);
  const std::string name = dir + "/s.yaml";
  const std::string text = paper_text() +
                           "robot:\n  urdf: models/franka_like_description/urdf/panda_arm_hand.urdf\n"
                           "  tcp_link: panda_hand\n  tcp_offset: [0, 0, 0.1034, 1, 0, 0, 0]\n  package_path: models\n";
  const harness::Scenario s = harness::parse_scenario(text, name);
  EXPECT_TRUE(fs::equivalent(s.robot.urdf, m.urdf));
  EXPECT_TRUE(fs::path(s.robot.urdf).is_absolute());
  EXPECT_EQ(s.robot.tcp_link, "panda_hand");
  EXPECT_EQ(s.robot.base_link, "panda_link0");
  EXPECT_EQ(s.robot.tcp_offset, (std::vector<double>{0, 0, 0.1034, 1, 0, 0, 0}));
  ASSERT_EQ(s.robot.package_paths.size(), 1u);
  EXPECT_TRUE(fs::equivalent(s.robot.package_paths[0], m.package_root));
  EXPECT_FALSE(s.robot.is_default());
  // Written and read back from another directory: the same description.
  const std::string written = harness::format_scenario(s);
  const harness::Scenario back = harness::parse_scenario(written, "/elsewhere/again.yaml");
  EXPECT_EQ(back.robot.urdf, s.robot.urdf);
  EXPECT_EQ(back.robot.tcp_link, s.robot.tcp_link);
  EXPECT_EQ(back.robot.base_link, s.robot.base_link);
  EXPECT_EQ(back.robot.tcp_offset, s.robot.tcp_offset);
  EXPECT_EQ(back.robot.package_paths, s.robot.package_paths);
  const std::string again = harness::format_scenario(back);
  EXPECT_EQ(again.substr(again.find("robot:")), written.substr(written.find("robot:")));
  // Without robot: keys nothing is written and the default robot is used.
  const harness::Scenario plain = harness::parse_scenario(paper_text(), "p.yaml");
  EXPECT_TRUE(plain.robot.is_default());
  EXPECT_EQ(harness::format_scenario(plain).find("robot:"), std::string::npos);
}

}  // namespace
