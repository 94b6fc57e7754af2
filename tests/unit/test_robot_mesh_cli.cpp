// Robot descriptions on the command line and in scenarios, end to end: the flags --urdf,
// --base-link, --tcp-link, --tcp-offset, --package-path on fk, ik and run, the scenario's robot:
// keys, and the closed loop of the paper's layout with the tessellated Panda (its meshes written at
// test time, tests/support/mesh_model.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "mesh_model.hpp"

namespace {

namespace fs = std::filesystem;

using surgauto::testing::CliRun;
CliRun run(const std::string& args) { return surgauto::testing::run_cli(args); }

const std::string kFix = SURGAUTO_FIXTURES_DIR;
const std::string kDir = surgauto::testing::process_dir(std::string(SURGAUTO_BINARY_DIR) + "/test_meshes_cli");

const surgauto::testing::MeshModel& franka() {
  static const surgauto::testing::MeshModel m = [] {
    surgauto::testing::MeshModelOptions o;
    o.franka_like = true;
    return surgauto::testing::write_mesh_model(kDir + "/franka_like", o);
  }();
  return m;
}
const surgauto::testing::MeshModel& tessellated() {
  static const surgauto::testing::MeshModel m = surgauto::testing::write_mesh_model(kDir + "/panda_mesh");
  return m;
}

// The lines of `out` that start with `key`.
std::string lines_with(const std::string& out, const std::string& key) {
  std::istringstream in(out);
  std::string line, kept;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) kept += line + "\n";
  return kept;
}

std::string paper_with(const std::string& robot_block) {
  std::ifstream in(kFix + "/tasks/peg_and_ring/scenes/paper.yaml");
  std::ostringstream s;
  s << in.rdbuf() << robot_block;
  return s.str();
}

TEST(RobotMeshCli, HandWithOffsetGivesTheBuiltInToolPose) {
  for (const std::string q : {"0,0,0,0,0,0,0", "0.3,-0.5,0.2,-2,0.1,1.8,0.6", "-1,0.4,1.2,-1.1,-2,3,2.5"}) {
    const CliRun a = run("fk --joints " + q);
    const CliRun b = run("fk --joints " + q + " --urdf " + franka().urdf + " --tcp-link panda_hand --tcp-offset 0,0,0.1034");
    ASSERT_EQ(a.code, 0) << a.out;
    ASSERT_EQ(b.code, 0) << b.out;
    EXPECT_EQ(lines_with(a.out, "position: "), lines_with(b.out, "position: ")) << q;
    EXPECT_EQ(lines_with(a.out, "orientation_wxyz: "), lines_with(b.out, "orientation_wxyz: ")) << q;
    // Its visual meshes do not exist: warnings, not errors.
    EXPECT_NE(b.out.find("warning: " + franka().urdf + ":"), std::string::npos) << b.out;
  }
  // The flange as the tool: 0.1034 m higher at q = 0 (tool z points down there).
  const CliRun f = run("fk --joints 0,0,0,0,0,0,0 --urdf " + franka().urdf + " --tcp-link panda_link8");
  EXPECT_EQ(f.code, 0) << f.out;
  EXPECT_NE(f.out.find("position: 0.088,"), std::string::npos) << f.out;
  EXPECT_NE(f.out.find(",0.92"), std::string::npos) << f.out;  // 0.926 (the built-in TCP: 0.8226)
}

TEST(RobotMeshCli, BadRobotFlagsNameTheFlag) {
  CliRun r = run("fk --joints 0,0,0,0,0,0,0 --tcp-offset 0,0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--tcp-offset"), std::string::npos) << r.out;
  r = run("fk --joints 0,0,0,0,0,0,0 --tcp-offset 0,0,0.1,1,1,0,0");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("--tcp-offset: the quaternion"), std::string::npos) << r.out;
  r = run("ik --pose 0.5,0,0.1 --tcp-offset 0,0,x");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("fk --joints 0,0,0,0,0,0,0 --tcp-link nope");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("no link named 'nope' for the tool centre point (--tcp-link"), std::string::npos) << r.out;
  r = run("ik --pose 0.5,0,0.1 --base-link nope");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("no link named 'nope' for the base (--base-link"), std::string::npos) << r.out;
  // Meshes of a URDF moved away from its package resolve only with --package-path.
  const std::string moved = kDir + "/moved_arm_hand.urdf";
  fs::copy_file(franka().urdf, moved, fs::copy_options::overwrite_existing);
  r = run("fk --joints 0,0,0,0,0,0,0 --urdf " + moved + " --tcp-link panda_hand");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find(moved + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not found"), std::string::npos) << r.out;
  r = run("fk --joints 0,0,0,0,0,0,0 --urdf " + moved + " --tcp-link panda_hand --package-path " + franka().package_root);
  EXPECT_EQ(r.code, 0) << r.out;
}

TEST(RobotMeshCli, IkWithTheMeshModel) {
  const CliRun r = run("ik --pose 0.5,0,0.1 --seed 3 --obstacles " + kFix + "/tasks/peg_and_ring/scenes/paper.yaml --urdf " + tessellated().urdf);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("status: solved"), std::string::npos) << r.out;
}

TEST(RobotMeshCli, ClosedLoopWithTheMeshModelPlacesEveryRing) {
  // The franka_ros-like description through the scenario's robot: keys (paths relative to it).
  const std::string scenario = kDir + "/paper_franka_like.yaml";
  std::ofstream(scenario) << paper_with(
      "robot:\n  urdf: franka_like/franka_like_description/urdf/panda_arm_hand.urdf\n  tcp_link: panda_hand\n"
      "  tcp_offset: [0, 0, 0.1034]\n");
  (void)franka();
  const CliRun r = run("run " + scenario + " --quiet --out " + kDir + "/run_franka_like");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("success (3/3 rings"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" 0 collision(s)"), std::string::npos) << r.out;
  // The tessellated model through --urdf.
  const CliRun m = run("run " + kFix + "/tasks/peg_and_ring/scenes/paper.yaml --quiet --out " + kDir + "/run_mesh --urdf " + tessellated().urdf);
  EXPECT_EQ(m.code, 0) << m.out;
  EXPECT_NE(m.out.find("success (3/3 rings"), std::string::npos) << m.out;
}

TEST(RobotMeshCli, ScenarioRobotKeysAreChecked) {
  (void)franka();
  auto error_of = [&](const std::string& block) {
    const std::string path = kDir + "/bad_robot.yaml";
    std::ofstream(path) << paper_with(block);
    return run("run " + path + " --quiet --out " + kDir + "/run_bad");
  };
  // The paper's layout file has 14 lines; the robot: block starts on line 15.
  CliRun r = error_of("robot:\n  urdf: franka_like/franka_like_description/urdf/panda_arm_hand.urdf\n  tcp_offset: [0, 0]\n");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("bad_robot.yaml:17:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("robot.tcp_offset"), std::string::npos) << r.out;
  r = error_of("robot:\n  tcp_offset: [0, 0, 0.1, 0.5, 0.5, 0.5, 0.6]\n");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unit"), std::string::npos) << r.out;
  r = error_of("robot:\n  urdf: franka_like/franka_like_description/urdf/panda_arm_hand.urdf\n");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("bad_robot.yaml:16:"), std::string::npos) << r.out;  // the mapping's first key
  EXPECT_NE(r.out.find("no link named 'panda_hand_tcp'"), std::string::npos) << r.out;
  r = error_of("robot:\n  tcp: panda_hand\n");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("unknown key 'tcp'"), std::string::npos) << r.out;
}

}  // namespace
