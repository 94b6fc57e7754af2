// `surgauto ik` and `surgauto fk` end to end: output, exit codes, one-line errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <fstream>
#include <string>

#include "cli_run.hpp"

namespace {

using surgauto::testing::CliRun;
CliRun run(const std::string& args) { return surgauto::testing::run_cli(args); }

const std::string kFix = SURGAUTO_FIXTURES_DIR;

TEST(RobotCli, FkAtZero) {
  const CliRun r = run("fk --joints 0,0,0,0,0,0,0 --fixtures " + kFix);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("position: 0.088,"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(",0.822"), std::string::npos) << r.out;
}

TEST(RobotCli, IkSolvesAndPrints) {
  const CliRun r = run("ik --pose 0.5,0,0.1 --seed 3 --obstacles " + kFix + "/tasks/peg_and_ring/scenes/paper.yaml");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("status: solved"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("joints: "), std::string::npos);
  EXPECT_NE(r.out.find("clearance_m: "), std::string::npos);
  const CliRun again = run("ik --pose 0.5,0,0.1 --seed 3 --obstacles " + kFix + "/tasks/peg_and_ring/scenes/paper.yaml");
  EXPECT_EQ(r.out, again.out);
}

TEST(RobotCli, IkUnreachableExitsOne) {
  const CliRun r = run("ik --pose 2,0,0.1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("status: unreachable"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("why: "), std::string::npos);
}

TEST(RobotCli, BadInputsGiveOneLineAndTheirCode) {
  CliRun r = run("ik --pose 0.5,0");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("fk --joints 0,0,nan,0,0,0,0");
  EXPECT_EQ(r.code, 2) << r.out;
  const std::string bad = std::string(SURGAUTO_BINARY_DIR) + "/bad_robot.urdf";
  std::ofstream(bad) << "<robot name=\"x\">\n  <link name=\"a\">\n</robot>\n";
  r = run("fk --joints 0,0,0,0,0,0,0 --urdf " + bad);
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("bad_robot.urdf:"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
}

}  // namespace
