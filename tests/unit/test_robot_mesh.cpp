// Collision meshes and tool links: the project's Panda with its capsules tessellated into STL
// (and its finger boxes as OBJ and COLLADA), written at test time (tests/support/mesh_model.hpp),
// against the primitive model: the same kinematics, distances within the tessellation bound,
// IK answers free under both; a franka_ros-like description with the hand as the tool link; the
// errors of meshes that do not resolve or read.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <sstream>
#include <fstream>
#include <string>

#include "mesh_model.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"

namespace {

using namespace surgauto;
namespace fs = std::filesystem;

// GJK's distance tolerance plus the float32 rounding of the STL vertices.
constexpr double kTolerance = 2e-6;

const std::string kDir = surgauto::testing::process_dir(std::string(SURGAUTO_BINARY_DIR) + "/test_meshes");

const surgauto::testing::MeshModel& mesh_files() {
  static const surgauto::testing::MeshModel m = surgauto::testing::write_mesh_model(kDir + "/panda_mesh");
  return m;
}
const robot::RobotModel& capsules() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}
const robot::RobotModel& meshes() {
  static const robot::RobotModel m = robot::load_robot_model(mesh_files().urdf);
  return m;
}
const std::vector<robot::LinkPair>& skip() {
  static const auto s = robot::load_skip_list(robot::default_skip_list_path(), &capsules());
  return s;
}
const scene::Board& board() {
  static const scene::Board b = scene::load_board(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  return b;
}

// Deterministic joint samples within the soft limits (SplitMix64 through the IK's generator).
robot::Joints sample(const robot::Kinematics& k, robot::RngState& rng) {
  robot::Joints q;
  for (int i = 0; i < robot::kJoints; ++i)
    q[i] = k.soft_lower()[i] + robot::next_unit(rng) * (k.soft_upper()[i] - k.soft_lower()[i]);
  return q;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotMesh, StlObjAndColladaReadAlike) {
  fs::create_directories(kDir);
  const surgauto::testing::TriangleMesh box = surgauto::testing::box_mesh(Eigen::Vector3d(0.02, 0.012, 0.05));
  surgauto::testing::write_binary_stl(kDir + "/box.stl", box, 1000.0);
  surgauto::testing::write_obj(kDir + "/box.obj", box);
  surgauto::testing::write_collada_mm(kDir + "/box.dae", box);
  const robot::MeshData stl = robot::read_mesh(kDir + "/box.stl", Eigen::Vector3d::Constant(0.001));
  const robot::MeshData obj = robot::read_mesh(kDir + "/box.obj");
  const robot::MeshData dae = robot::read_mesh(kDir + "/box.dae");  // its unit is the millimetre, its up axis z
  for (const robot::MeshData* m : {&stl, &obj, &dae}) {
    SCOPED_TRACE(m->file);
    EXPECT_EQ(m->vertices.size(), 8u);
    EXPECT_EQ(m->triangles.size(), 12u);
    EXPECT_TRUE(m->convex);
    // assimp reads in single precision.
    EXPECT_LT((m->lower - Eigen::Vector3d(-0.01, -0.006, -0.025)).norm(), 1e-8);
    EXPECT_LT((m->upper - Eigen::Vector3d(0.01, 0.006, 0.025)).norm(), 1e-8);
  }
  // A per-axis scale stretches each axis.
  const robot::MeshData stretched = robot::read_mesh(kDir + "/box.obj", Eigen::Vector3d(2, 1, 0.5));
  EXPECT_LT((stretched.upper - Eigen::Vector3d(0.02, 0.006, 0.0125)).norm(), 1e-8);
  // Not a mesh, and an empty one.
  std::ofstream(kDir + "/garbage.stl") << "this is not a mesh\n";
  EXPECT_NE(error_of([] { robot::read_mesh(kDir + "/garbage.stl"); }).find("garbage.stl"), std::string::npos);
  EXPECT_NE(error_of([] { robot::read_mesh(kDir + "/missing.stl"); }), "");
  EXPECT_NE(error_of([] { robot::read_mesh(kDir + "/box.obj", Eigen::Vector3d(1, 0, 1)); }).find("scale"), std::string::npos);
}

TEST(RobotMesh, TessellatedModelHasTheSameKinematics) {
  const robot::RobotModel& m = meshes();
  int mesh_shapes = 0;
  for (const auto& s : m.shapes) mesh_shapes += s.type == robot::ShapeType::kMesh;
  EXPECT_EQ(mesh_shapes, mesh_files().meshes);
  EXPECT_EQ(m.shapes.size(), capsules().shapes.size());
  EXPECT_TRUE(m.warnings.empty());
  const robot::Kinematics a(capsules()), b(m);
  robot::RngState rng;
  for (int n = 0; n < 200; ++n) {
    const robot::Joints q = sample(a, rng);
    robot::Frames fa, fb;
    a.frames(q, fa);
    b.frames(q, fb);
    for (int i = 0; i <= robot::kJoints; ++i) EXPECT_TRUE(fa[i].matrix() == fb[i].matrix());
    EXPECT_TRUE(a.tcp(q).matrix() == b.tcp(q).matrix());
  }
  // Each mesh sits where its capsule or box is: same link, moving frame and placement.
  for (const auto& s : m.shapes) {
    const auto it = std::find_if(capsules().shapes.begin(), capsules().shapes.end(),
                                 [&](const robot::CollisionShape& c) { return c.name == s.name; });
    ASSERT_NE(it, capsules().shapes.end()) << s.name;
    EXPECT_EQ(it->link, s.link);
    EXPECT_EQ(it->moving_frame, s.moving_frame);
    EXPECT_LT((it->frame_from_slide.matrix() - s.frame_from_slide.matrix()).norm(), 1e-12) << s.name;
    EXPECT_LT((it->slide_from_shape.matrix() - s.slide_from_shape.matrix()).norm(), 1e-12) << s.name;
  }
}

// For every configuration: d(capsules) - tol <= d(meshes) <= d(capsules) + 2 delta + tol, where
// delta bounds how far a capsule reaches beyond its mesh's hull (mesh_model.hpp); boxes are exact.
void expect_within_tessellation(robot::MeshCollision how, bool hold_ring) {
  robot::WorldOptions wo;
  wo.mesh_collision = how;
  robot::CollisionWorld cap(capsules(), skip()), mesh(meshes(), skip(), wo);
  cap.set_board(board());
  mesh.set_board(board());
  if (hold_ring) {
    Eigen::Isometry3d ring = Eigen::Isometry3d::Identity();
    ring.translation() = Eigen::Vector3d(0.028, 0, 0);
    cap.attach_ring(ring, 0.026, 0.004);
    mesh.attach_ring(ring, 0.026, 0.004);
  }
  const double delta = mesh_files().max_error;
  ASSERT_GT(delta, 0);
  ASSERT_LT(delta, 6e-4);  // 48 x 12: under 0.6 mm on the largest (6 cm) capsule
  robot::RngState rng;
  rng.s = hold_ring ? 7 : 3;
  int apart = 0, overlapping = 0;
  for (int n = 0; n < 300; ++n) {
    const robot::Joints q = sample(cap.kinematics(), rng);
    const double finger = 0.04 * robot::next_unit(rng);
    const robot::CollisionReport rc = cap.check(q, finger), rm = mesh.check(q, finger);
    // The pruned query finds the exact minimum (the bounds about a mesh's centre are sound).
    EXPECT_EQ(rm.min_distance, mesh.check_exhaustive(q, finger).min_distance) << n;
    if (rc.min_distance > 0) {
      ++apart;
      EXPECT_GE(rm.min_distance, rc.min_distance - kTolerance) << n;
      EXPECT_LE(rm.min_distance, rc.min_distance + 2 * delta + kTolerance) << n;
    } else {
      ++overlapping;
      EXPECT_LE(rm.min_distance, 2 * delta + kTolerance) << n;
    }
    // is_free agrees with the full query.
    EXPECT_EQ(mesh.is_free(q, finger, 0.01), rm.min_distance > 0.01) << n;
  }
  EXPECT_GT(apart, 20);
  EXPECT_GT(overlapping, 20);
}

TEST(RobotMesh, ConvexHullDistancesWithinTheTessellationError) { expect_within_tessellation(robot::MeshCollision::kConvexHull, false); }
TEST(RobotMesh, ConvexHullDistancesWithinTheTessellationErrorHoldingARing) {
  expect_within_tessellation(robot::MeshCollision::kConvexHull, true);
}
TEST(RobotMesh, TriangleDistancesWithinTheTessellationError) { expect_within_tessellation(robot::MeshCollision::kTriangles, false); }

TEST(RobotMesh, ConvexHullSeesABodyWhollyInside) {
  // A peg inside the hand's mesh touches no triangle: the hull reads it as an overlap.
  robot::CollisionWorld mesh(meshes(), skip());
  robot::WorldOptions tri;
  tri.mesh_collision = robot::MeshCollision::kTriangles;
  robot::CollisionWorld triangles(meshes(), skip(), tri);
  const robot::Joints q = (robot::Joints() << 0, -0.785, 0, -2.356, 0, 1.571, 0.785).finished();
  robot::Frames f;
  mesh.kinematics().frames(q, f);
  const Eigen::Vector3d hand = (f[robot::kJoints] * Eigen::Vector3d(0, 0, 0.107 + 0.04));  // hand capsule centre
  scene::Board b = board();
  b.table_height = -5;
  b.pegs.resize(1);
  b.pegs[0].radius = 0.005;
  b.pegs[0].height = 0.01;
  b.pegs[0].base = hand - Eigen::Vector3d(0, 0, 0.005);
  mesh.set_board(b);
  triangles.set_board(b);
  EXPECT_LT(mesh.check(q, 0.04).min_distance, 0);
  EXPECT_FALSE(mesh.is_free(q, 0.04));
  EXPECT_GT(triangles.check(q, 0.04).min_distance, 0);  // why the hull is the default
}

TEST(RobotMesh, MeshFingersOverAndIntoTheTableMatchTheClosedForm) {
  // As test_robot_collision's box fingers, with the fingers as OBJ and COLLADA boxes: 15 mm above
  // the table, then 2 mm into it (the depth without EPA: the shortest separating move, upwards).
  robot::CollisionWorld free_space(capsules(), skip());
  const robot::IkSolver ik(free_space);
  auto reach = [&](const Eigen::Vector3d& p) {
    robot::IkRequest req;
    req.target.setIdentity();
    req.target.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
    req.target.translation() = p;
    req.q_current = (robot::Joints() << 0, -0.785, 0, -2.356, 0, 1.571, 0.785).finished();
    const robot::IkResult r = ik.solve(req);
    EXPECT_LT(r.position_error, 1e-5);
    return r.q;
  };
  robot::CollisionWorld mesh(meshes(), skip());
  mesh.set_board(board());
  const robot::CollisionReport r = mesh.check(reach({0.5, 0.0, 0.02}), 0.04);
  EXPECT_NEAR(r.min_distance, 0.015, 2e-5);
  EXPECT_EQ(mesh.body_name(r.body_b), "table");
  const robot::Joints q2 = reach({0.5, 0.0, 0.003});
  const robot::CollisionReport r2 = mesh.check(q2, 0.04);
  EXPECT_FALSE(mesh.is_free(q2, 0.04));
  EXPECT_EQ(mesh.body_name(r2.body_b), "table");
  EXPECT_NEAR(r2.min_distance, -0.002, 2e-5);
}

TEST(RobotMesh, CertifiedSegmentsAreFreeAllAlong) {
  robot::CollisionWorld mesh(meshes(), skip());
  mesh.set_board(board());
  robot::RngState rng;
  rng.s = 11;
  int certified = 0;
  for (int n = 0; n < 60; ++n) {
    const robot::Joints q0 = sample(mesh.kinematics(), rng);
    const robot::Joints q1 = q0 + 0.3 * (sample(mesh.kinematics(), rng) - q0);
    robot::SegmentOptions so;
    so.margin = 0.005;
    const robot::SegmentReport r = mesh.check_segment(q0, q1, 0.02, so);
    if (!r.free) continue;
    ++certified;
    for (int k = 0; k <= 100; ++k) {
      const robot::Joints q = q0 + (k / 100.0) * (q1 - q0);
      EXPECT_GT(mesh.check(q, 0.02).min_distance, so.margin) << n << " at " << k;
    }
  }
  EXPECT_GT(certified, 5);
}

Eigen::Isometry3d down_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.translation() = p;
  return t;
}

TEST(RobotMesh, IkAnswersAreFreeUnderBothModels) {
  robot::CollisionWorld cap(capsules(), skip()), mesh(meshes(), skip());
  cap.set_board(board());
  mesh.set_board(board());
  const double delta = mesh_files().max_error;
  robot::IkOptions cap_options, mesh_options;
  mesh_options.clearance = 2 * delta + kTolerance;  // then the capsules are apart too
  const robot::IkSolver ik_cap(cap, cap_options), ik_mesh(mesh, mesh_options);
  const robot::Joints ready = (robot::Joints() << 0, -0.785, 0, -2.356, 0, 1.571, 0.785).finished();
  int answers = 0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.45, 0.0, 0.05), Eigen::Vector3d(0.5, 0.15, 0.12), Eigen::Vector3d(0.4, -0.2, 0.03),
                                  Eigen::Vector3d(0.55, -0.1, 0.2), Eigen::Vector3d(0.35, 0.25, 0.08)}) {
    robot::IkRequest req;
    req.target = down_at(p + Eigen::Vector3d(0, 0, board().table_height));
    req.mode = robot::IkTarget::kVerticalGrasp;
    req.q_current = ready;
    const robot::IkResult rm = ik_mesh.solve(req), rc = ik_cap.solve(req);
    if (static_cast<int>(rm.status) >= 0) {
      ++answers;
      EXPECT_TRUE(mesh.is_free(rm.q, req.finger)) << p.transpose();
      EXPECT_TRUE(cap.is_free(rm.q, req.finger)) << p.transpose();
    }
    if (static_cast<int>(rc.status) >= 0) {
      ++answers;
      EXPECT_TRUE(cap.is_free(rc.q, req.finger)) << p.transpose();
      EXPECT_TRUE(mesh.is_free(rc.q, req.finger)) << p.transpose();
    }
  }
  EXPECT_GE(answers, 8);
}

// ---- franka_ros-like descriptions ----------------------------------------------------------

const surgauto::testing::MeshModel& franka_files() {
  static const surgauto::testing::MeshModel m = [] {
    surgauto::testing::MeshModelOptions o;
    o.franka_like = true;
    return surgauto::testing::write_mesh_model(kDir + "/franka_like", o);
  }();
  return m;
}

TEST(RobotMesh, FrankaLikeHandWithOffsetIsTheBuiltInTool) {
  // Without a tool link named panda_hand_tcp the default fails, saying what to pass.
  const std::string msg = error_of([] { robot::load_robot_model(franka_files().urdf); });
  EXPECT_NE(msg.find("--tcp-link panda_hand --tcp-offset 0,0,0.1034"), std::string::npos) << msg;
  EXPECT_NE(msg.find("panda_link8"), std::string::npos) << msg;  // the links are listed
  robot::LoadOptions o;
  o.tcp_link = "panda_hand";
  std::string why;
  ASSERT_TRUE(robot::tcp_offset_from({0, 0, 0.1034}, o.tcp_offset, why)) << why;
  const robot::RobotModel m = robot::load_robot_model(franka_files().urdf, o);
  // The visual meshes do not exist: a warning each, naming the URDF line.
  EXPECT_EQ(m.warnings.size(), 11u);
  ASSERT_FALSE(m.warnings.empty());
  EXPECT_NE(m.warnings[0].find(franka_files().urdf + ":"), std::string::npos) << m.warnings[0];
  EXPECT_NE(m.warnings[0].find("visual mesh"), std::string::npos) << m.warnings[0];
  const robot::Kinematics built_in(capsules()), franka(m);
  robot::RngState rng;
  for (int n = 0; n < 100; ++n) {
    const robot::Joints q = sample(built_in, rng);
    EXPECT_LT((built_in.tcp(q).matrix() - franka.tcp(q).matrix()).norm(), 1e-12);
  }
  // The flange as the tool: 0.1034 m above the built-in tool centre point along the tool z.
  robot::LoadOptions flange;
  flange.tcp_link = "panda_link8";
  const robot::Kinematics k8(robot::load_robot_model(franka_files().urdf, flange));
  const robot::Joints q = (robot::Joints() << 0.3, -0.5, 0.2, -2.0, 0.1, 1.8, 0.6).finished();
  const Eigen::Isometry3d t = built_in.tcp(q), f8 = k8.tcp(q);
  EXPECT_LT((t.translation() - t.linear().col(2) * 0.1034 - f8.translation()).norm(), 1e-12);
  // A full offset with a rotation: the tool turned a quarter about its z.
  robot::LoadOptions turned = o;
  const double s = std::sqrt(0.5);
  ASSERT_TRUE(robot::tcp_offset_from({0, 0, 0.1034, s, 0, 0, s}, turned.tcp_offset, why)) << why;
  const Eigen::Isometry3d tt = robot::Kinematics(robot::load_robot_model(franka_files().urdf, turned)).tcp(q);
  EXPECT_LT((tt.translation() - t.translation()).norm(), 1e-12);
  EXPECT_LT((tt.linear().col(0) - t.linear().col(1)).norm(), 1e-12);
  // The base link may be any link above the chain: panda_link1 is below joint 1.
  robot::LoadOptions wrong_base = o;
  wrong_base.base_link = "panda_link1";
  EXPECT_NE(error_of([&] { robot::load_robot_model(franka_files().urdf, wrong_base); }).find("expected 7 revolute"),
            std::string::npos);
  robot::LoadOptions no_such = o;
  no_such.base_link = "world";
  EXPECT_NE(error_of([&] { robot::load_robot_model(franka_files().urdf, no_such); }).find("no link named 'world'"),
            std::string::npos);
}

TEST(RobotMesh, PackagePathsResolveMeshesOutsideThePackage) {
  // The URDF moved away from its package: package:// resolves only through the search path.
  const std::string moved = kDir + "/moved.urdf";
  fs::copy_file(franka_files().urdf, moved, fs::copy_options::overwrite_existing);
  robot::LoadOptions o;
  o.tcp_link = "panda_hand";
  const std::string msg = error_of([&] { robot::load_robot_model(moved, o); });
  EXPECT_NE(msg.find("moved.urdf:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("collision mesh 'package://franka_like_description/meshes/collision/"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not found"), std::string::npos) << msg;
  o.package_paths = {franka_files().package_root};
  const robot::RobotModel m = robot::load_robot_model(moved, o);
  EXPECT_EQ(static_cast<int>(m.shapes.size()), franka_files().meshes);
  // The directory of the package itself works too.
  o.package_paths = {franka_files().package_root + "/franka_like_description"};
  EXPECT_EQ(robot::load_robot_model(moved, o).shapes.size(), m.shapes.size());
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The line of the first occurrence of `needle` in text (1-based).
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  return at == std::string::npos ? 0 : 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
}

TEST(RobotMesh, CollisionMeshThatDoesNotResolveOrReadNamesTheLine) {
  const std::string text = text_of(mesh_files().urdf);
  const std::string dir = fs::path(mesh_files().urdf).parent_path().string();
  std::string missing = text;
  const std::string ref = "meshes/hand_c0.stl";
  ASSERT_NE(missing.find(ref), std::string::npos);
  missing.replace(missing.find(ref), ref.size(), "meshes/no_such.stl");
  std::string msg = error_of([&] { robot::parse_robot_model(missing, "m.urdf", dir); });
  EXPECT_NE(msg.find("m.urdf:" + std::to_string(line_of(text, ref)) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'meshes/no_such.stl' not found"), std::string::npos) << msg;
  std::string garbage = text;
  std::ofstream(dir + "/meshes/garbage.stl") << "not a mesh at all\n";
  garbage.replace(garbage.find(ref), ref.size(), "meshes/garbage.stl");
  msg = error_of([&] { robot::parse_robot_model(garbage, "m.urdf", dir); });
  EXPECT_NE(msg.find("m.urdf:" + std::to_string(line_of(text, ref)) + ":"), std::string::npos) << msg;
  EXPECT_NE(msg.find("does not read"), std::string::npos) << msg;
}

TEST(RobotMesh, ToolOffsetsAreChecked) {
  Eigen::Isometry3d t;
  std::string why;
  EXPECT_TRUE(robot::tcp_offset_from({0, 0, 0.1}, t, why));
  EXPECT_TRUE(robot::tcp_offset_from({0, 0, 0.1, 1, 0, 0, 0}, t, why));
  EXPECT_FALSE(robot::tcp_offset_from({0, 0}, t, why));
  EXPECT_NE(why.find("3 or 7"), std::string::npos);
  EXPECT_FALSE(robot::tcp_offset_from({0, 0, 0.1, 1, 1, 0, 0}, t, why));
  EXPECT_NE(why.find("unit"), std::string::npos);
  EXPECT_FALSE(robot::tcp_offset_from({0, 0, NAN}, t, why));
}

}  // namespace
