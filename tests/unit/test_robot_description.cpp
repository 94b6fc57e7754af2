// Robot descriptions nobody here wrote: what the collision world exempts comes from the URDF's
// tree, not from the Panda's link names, and a description without a skip list gets one derived
// from its own model. The reference is the project's Panda: the same arm under other link names
// must collide, plan and run as it does.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "cli_run.hpp"
#include "mesh_model.hpp"
#include "run_command.hpp"
#include "surgauto/core/random.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"

namespace {

namespace fs = std::filesystem;
using namespace surgauto;

const std::string kFix = SURGAUTO_FIXTURES_DIR;

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

robot::LoadOptions renamed_options() {
  robot::LoadOptions o;
  o.base_link = "fr3_link0";
  o.tcp_link = "fr3_hand_tcp";
  return o;
}

// The project's Panda with every "panda_" turned into "fr3_" (franka_description's FR3 names).
robot::RobotModel renamed(const std::string& text_edit_from = "", const std::string& text_edit_to = "") {
  std::string xml = replace_all(read(robot::default_urdf_path()), "panda_", "fr3_");
  if (!text_edit_from.empty()) {
    const std::size_t at = xml.find(text_edit_from);
    EXPECT_NE(at, std::string::npos) << text_edit_from;
    if (at != std::string::npos) xml.replace(at, text_edit_from.size(), text_edit_to);
  }
  return robot::parse_robot_model(xml, "fr3.urdf", fs::path(robot::default_urdf_path()).parent_path().string(), renamed_options());
}

std::vector<std::string> sorted(std::vector<std::string> v) {
  std::sort(v.begin(), v.end());
  return v;
}

TEST(RobotDescription, ExemptionsComeFromTheTreeNotFromLinkNames) {
  // The names the collision world had written in before (the Panda's base and first link on the
  // table; its hand and fingers around a held ring), read off panda.urdf by hand.
  const robot::RobotModel panda = robot::load_robot_model(robot::default_urdf_path());
  EXPECT_EQ(sorted(panda.mounted_links), (std::vector<std::string>{"panda_link0", "panda_link1"}));
  EXPECT_EQ(sorted(panda.hand_links), (std::vector<std::string>{"panda_hand", "panda_leftfinger", "panda_rightfinger"}));
  const robot::RobotModel fr3 = renamed();
  EXPECT_EQ(sorted(fr3.mounted_links), (std::vector<std::string>{"fr3_link0", "fr3_link1"}));
  EXPECT_EQ(sorted(fr3.hand_links), (std::vector<std::string>{"fr3_hand", "fr3_leftfinger", "fr3_rightfinger"}));
  // A first joint that is not about the vertical tilts link1: its height changes, it is checked.
  const robot::RobotModel tilted = renamed("<origin xyz=\"0 0 0.333\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>",
                                           "<origin xyz=\"0 0 0.333\" rpy=\"0 0 0\"/><axis xyz=\"0 1 0\"/>");
  EXPECT_EQ(sorted(tilted.mounted_links), (std::vector<std::string>{"fr3_link0"}));
}

TEST(RobotDescription, ARenamedPandaCollidesAsThePandaDoes) {
  // Fails with exemptions by name: the renamed base is checked against the table it stands on.
  const robot::RobotModel panda = robot::load_robot_model(robot::default_urdf_path());
  const robot::RobotModel fr3 = renamed();
  const std::string skip_text = read(robot::default_skip_list_path());
  const auto panda_skip = robot::parse_skip_list(skip_text, "panda skip", &panda);
  const auto fr3_skip = robot::parse_skip_list(replace_all(skip_text, "panda_", "fr3_"), "fr3 skip", &fr3);
  robot::CollisionWorld a(panda, panda_skip), b(fr3, fr3_skip);
  scene::Board board = scene::load_board(kFix + "/tasks/peg_and_ring/scenes/paper.yaml");
  board.table_height = 0.03;  // above the base plane: the base stands in the table's box
  a.set_board(board);
  b.set_board(board);
  const Eigen::Isometry3d tcp_from_ring(Eigen::Translation3d(0.0, 0.03, 0.0));
  core::SplitMix64 rng(20261222);
  int free_count = 0;
  for (int k = 0; k < 400; ++k) {
    robot::Joints q;
    for (int i = 0; i < robot::kJoints; ++i) q[i] = rng.uniform(panda.joints[i].soft_lower, panda.joints[i].soft_upper);
    if (k == 200) {  // the second half holds a ring: the hand's exemption
      a.attach_ring(tcp_from_ring, 0.03, 0.006);
      b.attach_ring(tcp_from_ring, 0.03, 0.006);
    }
    const robot::CollisionReport ra = a.check(q, 0.01), rb = b.check(q, 0.01);
    ASSERT_EQ(ra.free, rb.free) << k << ": " << (ra.body_a >= 0 ? a.body_name(ra.body_a) : "") << " / "
                                << (rb.body_a >= 0 ? b.body_name(rb.body_a) + " - " + b.body_name(rb.body_b) : "");
    ASSERT_EQ(ra.min_distance, rb.min_distance) << k;
    free_count += ra.free;
  }
  EXPECT_GT(free_count, 40) << "some sampled configurations are free, so both answers were tried";
  EXPECT_LT(free_count, 360) << "and some collide";
}

TEST(RobotDescription, ADerivedSkipListHoldsTheNeighboursAndNothingThePandaMatrixChecks) {
  const robot::RobotModel panda = robot::load_robot_model(robot::default_urdf_path());
  const auto derived = robot::derive_skip_list(panda);
  EXPECT_EQ(derived.size(), robot::derive_skip_list(panda).size()) << "deterministic";
  std::set<std::pair<std::string, std::string>> d, shipped;
  auto key = [](const robot::LinkPair& p) { return std::minmax(p.a, p.b); };
  for (const auto& p : derived) d.insert(key(p));
  for (const auto& p : robot::load_skip_list(robot::default_skip_list_path(), &panda)) shipped.insert(key(p));
  // Every pair a joint holds together (read off panda.urdf: link k and k+1, link6/link7 with the
  // hand and fingers on link7's frame, the hand and its fingers) is skipped ...
  for (int k = 0; k < 7; ++k)
    EXPECT_TRUE(d.count(std::minmax("panda_link" + std::to_string(k), "panda_link" + std::to_string(k + 1)))) << k;
  EXPECT_TRUE(d.count(std::minmax(std::string("panda_hand"), std::string("panda_leftfinger"))));
  EXPECT_TRUE(d.count(std::minmax(std::string("panda_leftfinger"), std::string("panda_rightfinger"))));
  // The sampled part: the capsules of link1 and link3 overlap in about a quarter of the range.
  EXPECT_TRUE(d.count(std::minmax(std::string("panda_link1"), std::string("panda_link3"))));
  // ... and the derived list skips nothing the hand-made Panda matrix (shared/reference) checks.
  for (const auto& p : d) EXPECT_TRUE(shipped.count(p)) << p.first << " - " << p.second << " is skipped but can meet";
  // With it the ready pose is free and a folded elbow is not.
  const robot::CollisionWorld w(panda, derived);
  robot::Joints ready, folded;
  ready << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949, 0.785398163397448;
  folded << 0, 0, 0, -3.0, 0, 0.3, 0;
  EXPECT_TRUE(w.check(ready, 0.04).free);
  EXPECT_FALSE(w.check(folded, 0.04).free);
}

#ifdef SURGAUTO_EXE
TEST(RobotDescription, ARenamedPandaWithoutASkipListRunsThePaperLayoutAsThePandaDoes) {
  const std::string dir = surgauto::testing::process_dir(std::string(SURGAUTO_BINARY_DIR) + "/test_robot_description");
  fs::create_directories(dir);
  const std::string urdf = dir + "/fr3.urdf";
  std::ofstream(urdf) << replace_all(read(robot::default_urdf_path()), "panda_", "fr3_");
  const std::string scenario = kFix + "/tasks/peg_and_ring/scenarios/paper.yaml";
  const auto a = surgauto::testing::run_cli("run " + scenario + " --quiet --out " + dir + "/panda");
  ASSERT_EQ(a.code, 0) << a.out;
  const auto b = surgauto::testing::run_cli("run " + scenario + " --quiet --out " + dir + "/fr3 --urdf " + urdf +
                                            " --base-link fr3_link0 --tcp-link fr3_hand_tcp");
  ASSERT_EQ(b.code, 0) << b.out;
  EXPECT_NE(b.out.find("pairs derived from the model"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("success (3/3 rings"), std::string::npos) << b.out;
  // The same arm: the same ticks, bit for bit.
  EXPECT_EQ(read(dir + "/panda/outputs.txt"), read(dir + "/fr3/outputs.txt"));
  const auto list = surgauto::testing::run_cli("skip-list --urdf " + urdf + " --base-link fr3_link0 --tcp-link fr3_hand_tcp");
  ASSERT_EQ(list.code, 0) << list.out;
  EXPECT_NE(list.out.find("\nfr3_link0 fr3_link1\n"), std::string::npos) << list.out;
  EXPECT_EQ(list.out.find("panda_"), std::string::npos) << list.out;
}
#endif

}  // namespace
