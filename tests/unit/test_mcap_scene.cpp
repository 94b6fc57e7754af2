// The pieces of the MCAP export's scene (harness mcap_json, world_mcap): the superquadric surface
// drawn for the potentials lies on the core's own C = 0, base64 is RFC 4648's, the depth image's
// bytes are 16UC1 little-endian, and every scene entity carries every list Foxglove's schema requires.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mcap_json.hpp"
#include "surgauto/core/superquadric.hpp"
#include "world_mcap.hpp"

using namespace surgauto;
using nlohmann::json;

TEST(McapScene, Base64IsRfc4648) {
  // RFC 4648 section 10's test vectors.
  const std::string in[] = {"", "f", "fo", "foo", "foob", "fooba", "foobar"};
  const std::string out[] = {"", "Zg==", "Zm8=", "Zm9v", "Zm9vYg==", "Zm9vYmE=", "Zm9vYmFy"};
  for (int i = 0; i < 7; ++i)
    EXPECT_EQ(harness::mcapjson::base64(reinterpret_cast<const uint8_t*>(in[i].data()), in[i].size()), out[i]) << in[i];
  const uint8_t high[] = {0xff, 0xfe, 0xfd};
  EXPECT_EQ(harness::mcapjson::base64(high, 3), "//79");
}

TEST(McapScene, TheDrawnSuperquadricLiesOnTheCoresIsopotentialZero) {
  for (const int m : {2, 3, 4}) {
    core::Superquadric q;
    q.centre = core::Vec3(0.5, -0.1, 0.04);
    q.rotation = Eigen::AngleAxisd(0.3, core::Vec3(1, 2, 3).normalized()).toRotationMatrix();
    q.semi_axes = core::Vec3(0.03, 0.02, 0.05);
    q.n = 1;
    q.m = m;
    const json t = harness::superquadric_triangles(q, harness::mcapjson::rgba(1, 0, 0, 1), 24, 12);
    ASSERT_EQ(t["points"].size(), 24u * 12u * 6u);
    double worst = 0;
    for (const json& p : t["points"]) {
      const core::Vec3 x(p["x"].get<double>(), p["y"].get<double>(), p["z"].get<double>());
      worst = std::max(worst, std::abs(core::superquadric_isopotential(q, x)));
    }
    EXPECT_LT(worst, 1e-9) << "m = " << m;
  }
}

TEST(McapScene, DepthIs16UC1LittleEndianInMillimetres) {
  harness::WorldTrace::Image im;
  im.width = 2;
  im.height = 1;
  im.depth_mm = {0x0102, 1000};
  const json d = harness::depth_image(im);
  EXPECT_EQ(d["encoding"], "16UC1");
  EXPECT_EQ(d["step"], 4);
  // bytes 02 01 e8 03
  const uint8_t bytes[] = {0x02, 0x01, 0xe8, 0x03};
  EXPECT_EQ(d["data"], harness::mcapjson::base64(bytes, 4));
}

TEST(McapScene, EveryEntityHasEveryListTheSchemaRequires) {
  harness::WorldTrace w;
  w.shapes.push_back({"link/capsule", harness::WorldTrace::Shape::Kind::kCapsule, {}, 0.05, 0.2, {}});
  w.pegs.push_back({0, core::Vec3(0.5, 0, 0), 0.006, 0.08});
  harness::WorldTrace::Sample s;
  s.shape_poses.push_back(Eigen::Isometry3d::Identity());
  s.rings.push_back({0, core::Vec3(0.4, 0, 0.006), core::Vec3::UnitZ(), 0.03, 0.006});
  const json required = harness::mcapjson::scene_update_schema()["properties"]["entities"]["items"]["properties"];
  for (const json& update : {harness::robot_scene(w, 0), harness::world_scene(w, s)})
    for (const json& e : update["entities"])
      for (const auto& [key, schema] : required.items()) EXPECT_TRUE(e.contains(key)) << e["id"] << " lacks " << key;
  // A capsule is a cylinder between two spheres on its axis, length apart.
  const json capsule = harness::robot_scene(w, 0)["entities"][0];
  ASSERT_EQ(capsule["spheres"].size(), 2u);
  EXPECT_DOUBLE_EQ(capsule["spheres"][1]["pose"]["position"]["z"].get<double>() - capsule["spheres"][0]["pose"]["position"]["z"].get<double>(), 0.2);
  EXPECT_TRUE(capsule["frame_locked"].get<bool>());
  EXPECT_EQ(capsule["frame_id"], "link/capsule");
}
