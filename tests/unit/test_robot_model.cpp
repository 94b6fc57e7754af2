// URDF loading: the fixture's figures, and clear errors for malformed models.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace {

using namespace surgauto;
namespace fs = std::filesystem;

const std::string kUrdf = std::string(SURGAUTO_FIXTURES_DIR) + "/robots/panda/panda.urdf";
const std::string kSkip = std::string(SURGAUTO_FIXTURES_DIR) + "/robots/panda/self_collision_skip.txt";

std::string fixture_text() {
  std::ifstream in(kUrdf);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The message of the InputError thrown by parsing `xml`, "" if none.
std::string error_of(const std::string& xml, const std::string& base_dir = ".") {
  try {
    robot::parse_robot_model(xml, "bad.urdf", base_dir);
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, FixtureHasThePublishedFigures) {
  const robot::RobotModel m = robot::load_robot_model(kUrdf);
  // Soft limits, hard limits and velocities from panda-and-camera.md.
  const double soft_min[7] = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
  const double soft_max[7] = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};
  const double hard_min[7] = {-2.9671, -1.8326, -2.9671, -3.1416, -2.9671, -0.0873, -2.9671};
  const double hard_max[7] = {2.9671, 1.8326, 2.9671, 0.0873, 2.9671, 3.8223, 2.9671};
  const double vel[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(m.joints[i].name, "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ(m.joints[i].soft_lower, soft_min[i]);
    EXPECT_EQ(m.joints[i].soft_upper, soft_max[i]);
    EXPECT_EQ(m.joints[i].hard_lower, hard_min[i]);
    EXPECT_EQ(m.joints[i].hard_upper, hard_max[i]);
    EXPECT_EQ(m.joints[i].max_velocity, vel[i]);
  }
  EXPECT_EQ(m.finger_joints.size(), 2u);
  EXPECT_EQ(m.finger_max, 0.04);
  int capsules = 0, boxes = 0;
  for (const auto& s : m.shapes) {
    capsules += s.type == robot::ShapeType::kCapsule;
    boxes += s.type == robot::ShapeType::kBox;
  }
  EXPECT_EQ(capsules, 11);  // 12 franka_ros capsules minus the finger envelope (docs/robot.md)
  EXPECT_EQ(boxes, 2);
  // The link5 second capsule as in the table: centre (0, 0.08, -0.13), radius 0.025, length 0.14.
  bool found = false;
  for (const auto& s : m.shapes)
    if (s.name == "link5_c1") {
      found = true;
      EXPECT_EQ(s.moving_frame, 5);
      EXPECT_NEAR((s.frame_from_slide.translation() - Eigen::Vector3d(0, 0.08, -0.13)).norm(), 0, 1e-15);
      EXPECT_EQ(s.radius, 0.025);
      EXPECT_EQ(s.length, 0.14);
    }
  EXPECT_TRUE(found);
  EXPECT_NEAR(m.flange_from_tcp.translation().z(), 0.107 + 0.1034, 1e-15);
}

TEST(RobotModel, SkipListLoadsAndNamesKnownLinks) {
  const robot::RobotModel m = robot::load_robot_model(kUrdf);
  const auto pairs = robot::load_skip_list(kSkip, &m);
  EXPECT_EQ(pairs.size(), 34u);
  const fs::path tmp = fs::temp_directory_path() / "surgauto_skip_bad.txt";
  {
    std::ofstream(tmp) << "# c\npanda_link0 panda_link1\npanda_link0\n";
  }
  try {
    robot::load_skip_list(tmp.string(), &m);
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 3);
  }
  {
    std::ofstream(tmp) << "panda_link0 panda_link99\n";
  }
  EXPECT_THROW(robot::load_skip_list(tmp.string(), &m), io::InputError);
  fs::remove(tmp);
}

TEST(RobotModel, NotXmlGivesTheLine) {
  try {
    robot::parse_robot_model("<robot name=\"x\">\n<link name=\"a\">\n</robot>", "bad.urdf", ".");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.file(), "bad.urdf");
    EXPECT_GT(e.line(), 0);
    EXPECT_NE(std::string(e.what()).find("XML"), std::string::npos) << e.what();
  }
}

TEST(RobotModel, JointWithoutLimitsIsRejectedWithItsLine) {
  const std::string xml = replaced(fixture_text(),
      "<limit lower=\"-1.8326\" upper=\"1.8326\" effort=\"87\" velocity=\"2.175\"/>", "");
  try {
    robot::parse_robot_model(xml, "bad.urdf", ".");
    FAIL();
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("panda_joint2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("limit"), std::string::npos) << e.what();
    EXPECT_GT(e.line(), 0);
  }
}

TEST(RobotModel, JointsThatAreNotATreeAreRejectedWithTheLine) {
  // Found by fuzz_urdf: urdfdom builds a cycle of shared pointers and leaks it.
  const std::string head = "<robot name=\"x\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n";
  const std::string j = "<joint name=\"j%\" type=\"fixed\"><parent link=\"P\"/><child link=\"C\"/></joint>\n";
  auto joint = [&](const char* n, const char* p, const char* c) {
    return replaced(replaced(replaced(j, "%", n), "P", p), "C", c);
  };
  EXPECT_EQ(error_of(head + joint("1", "a", "a") + "</robot>").rfind("bad.urdf:4: joint 'j1': link 'a' is its own parent", 0), 0u)
      << error_of(head + joint("1", "a", "a") + "</robot>");
  EXPECT_NE(error_of(head + joint("1", "a", "b") + joint("2", "b", "a") + "</robot>").find("the joints form a cycle"), std::string::npos);
  EXPECT_NE(error_of(head + joint("1", "a", "b") + joint("2", "a", "b") + "</robot>").find("bad.urdf:5: joint 'j2': link 'b' already has a parent"),
            std::string::npos);
}

TEST(RobotModel, MissingChainIsRejected) {
  // joint 4 made fixed: six revolute joints left.
  std::string xml = fixture_text();
  const std::string j4 = "<joint name=\"panda_joint4\" type=\"revolute\">";
  xml = replaced(xml, j4, "<joint name=\"panda_joint4\" type=\"fixed\">");
  EXPECT_NE(error_of(xml).find("expected 7 revolute joints"), std::string::npos) << error_of(xml);
  // No tool centre point link.
  const std::string no_tcp = replaced(fixture_text(), "<child link=\"panda_hand_tcp\"/>", "<child link=\"panda_tcp2\"/>");
  EXPECT_FALSE(error_of(no_tcp).empty());
  // A joint that makes the tool link its own parent (found by the corruption test: it used to loop).
  const std::string self = replaced(fixture_text(), "<parent link=\"panda_hand\"/><child link=\"panda_hand_tcp\"/>",
                                    "<parent link=\"panda_hand_tcp\"/><child link=\"panda_hand_tcp\"/>");
  EXPECT_FALSE(error_of(self).empty());
}

TEST(RobotModel, CapsuleTripleThatDoesNotLineUpIsRejected) {
  // Move one end sphere of the link3 capsule by 1 mm.
  const std::string xml = replaced(fixture_text(),
      "<collision name=\"link3_c0_b\"><origin xyz=\"0 0 -0.22\"/>",
      "<collision name=\"link3_c0_b\"><origin xyz=\"0 0 -0.221\"/>");
  const std::string msg = error_of(xml);
  EXPECT_NE(msg.find("link3_c0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("capsule triple"), std::string::npos) << msg;
  // A sphere of the wrong radius.
  const std::string xml2 = replaced(fixture_text(),
      "<origin xyz=\"0 0 0.08\"/><geometry><sphere radius=\"0.04\"/>",
      "<origin xyz=\"0 0 0.08\"/><geometry><sphere radius=\"0.041\"/>");
  EXPECT_NE(error_of(xml2).find("capsule triple"), std::string::npos) << error_of(xml2);
}

TEST(RobotModel, MeshPathsResolveOrFail) {
  const fs::path root = fs::temp_directory_path() / "surgauto_mesh_test";
  fs::remove_all(root);
  fs::create_directories(root / "my_pkg" / "meshes");
  fs::create_directories(root / "my_pkg" / "urdf");
  std::ofstream(root / "my_pkg" / "meshes" / "hand.stl") << "solid x\nendsolid x\n";
  const std::string visual_pkg =
      "<link name=\"panda_hand\">\n    <visual><geometry><mesh filename=\"package://my_pkg/meshes/hand.stl\"/></geometry></visual>";
  const std::string xml = replaced(fixture_text(), "<link name=\"panda_hand\">", visual_pkg);
  const robot::RobotModel m = robot::parse_robot_model(xml, "m.urdf", (root / "my_pkg" / "urdf").string());
  ASSERT_EQ(m.meshes.size(), 1u);
  EXPECT_TRUE(fs::equivalent(m.meshes[0], root / "my_pkg" / "meshes" / "hand.stl"));
  // Relative path, resolved against the URDF's directory.
  const std::string visual_rel =
      "<link name=\"panda_hand\">\n    <visual><geometry><mesh filename=\"../meshes/hand.stl\"/></geometry></visual>";
  const robot::RobotModel m2 = robot::parse_robot_model(replaced(fixture_text(), "<link name=\"panda_hand\">", visual_rel),
                                                        "m.urdf", (root / "my_pkg" / "urdf").string());
  ASSERT_EQ(m2.meshes.size(), 1u);
  // A missing visual mesh is a warning naming its line (only collision geometry is used).
  const std::string visual_missing =
      "<link name=\"panda_hand\">\n    <visual><geometry><mesh filename=\"package://my_pkg/meshes/nope.stl\"/></geometry></visual>";
  const std::string with_missing = replaced(fixture_text(), "<link name=\"panda_hand\">", visual_missing);
  EXPECT_EQ(error_of(with_missing, (root / "my_pkg" / "urdf").string()), "");
  const robot::RobotModel m3 = robot::parse_robot_model(with_missing, "m.urdf", (root / "my_pkg" / "urdf").string());
  ASSERT_EQ(m3.warnings.size(), 1u);
  const int line = 1 + static_cast<int>(std::count(with_missing.begin(), with_missing.begin() +
                                                   static_cast<std::ptrdiff_t>(with_missing.find("<visual>")), '\n'));
  EXPECT_EQ(m3.warnings[0].rfind("m.urdf:" + std::to_string(line) + ": ", 0), 0u) << m3.warnings[0];
  EXPECT_NE(m3.warnings[0].find("not found"), std::string::npos) << m3.warnings[0];
  EXPECT_TRUE(m3.meshes.empty());
  fs::remove_all(root);
}

TEST(RobotModel, MissingFileIsAnInputError) {
  EXPECT_THROW(robot::load_robot_model("/nonexistent/panda.urdf"), io::InputError);
}

TEST(RobotModel, ADeviceAsTheUrdfIsRefusedNamingIt) {
  // /dev/zero never ends; the reader refuses it before reading (io::read_input_file).
  try {
    (void)robot::load_robot_model("/dev/zero");
    FAIL() << "/dev/zero loaded";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/dev/zero: not a regular file (a character device)", 0), 0u) << e.what();
  }
}

}  // namespace

namespace {

// Seeded corruptions of the fixture (byte flips, deletions, truncations, digit changes): each
// either loads (and then has 7 finite-limit joints) or throws io::InputError, never anything
// else. SURGAUTO_URDF_MUTATIONS / SURGAUTO_URDF_SEED make it longer or different.
TEST(RobotModel, CorruptedFilesLoadOrGiveAnInputError) {
  const std::string base = fixture_text();
  const char* env_n = std::getenv("SURGAUTO_URDF_MUTATIONS");
  const char* env_s = std::getenv("SURGAUTO_URDF_SEED");
  const int n = env_n ? std::atoi(env_n) : 300;
  uint64_t s = env_s ? std::strtoull(env_s, nullptr, 10) : 1;
  auto next = [&s] {  // xorshift64*
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ull;
  };
  int loaded = 0, rejected = 0;
  const std::string junk = "<>\"/=x0.-9 e&;";
  for (int c = 0; c < n; ++c) {
    std::string xml = base;
    const int edits = 1 + static_cast<int>(next() % 3);
    for (int e = 0; e < edits && !xml.empty(); ++e) {
      const std::size_t at = next() % xml.size();
      switch (next() % 4) {
        case 0: xml[at] = junk[next() % junk.size()]; break;
        case 1: xml.erase(at, 1 + next() % 20); break;
        case 2: xml.resize(at); break;
        case 3: if (std::isdigit(static_cast<unsigned char>(xml[at]))) xml[at] = static_cast<char>('0' + next() % 10); break;
      }
    }
    try {
      const robot::RobotModel m = robot::parse_robot_model(xml, "mutant.urdf", ".");
      for (const auto& j : m.joints) {
        ASSERT_TRUE(std::isfinite(j.soft_lower) && std::isfinite(j.soft_upper)) << "case " << c;
        ASSERT_LT(j.soft_lower, j.soft_upper) << "case " << c;
      }
      ++loaded;
    } catch (const io::InputError& e) {
      ASSERT_EQ(std::string(e.what()).rfind("mutant.urdf", 0), 0u) << e.what();
      ++rejected;
    } catch (const std::exception& e) {
      FAIL() << "case " << c << ": unexpected exception " << e.what();
    }
  }
  EXPECT_GT(rejected, n / 4);
  RecordProperty("loaded", loaded);
}

}  // namespace
