// The physics world as built: the model from the board, the settings' record, determinism (two
// runs, a reset, a reload: the same bytes of qpos) and bad input (a clear error, never a crash).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <mujoco/mujoco.h>

#include "surgauto/sim/sim_world.hpp"
#include "surgauto/sim/verdict.hpp"
#include "test_sim_boards.hpp"

namespace surgauto::sim {
namespace {

using testing::hand_at_tube;
using testing::hand_away;
using testing::kMinor;
using testing::kPegHeight;
using testing::one_peg_one_ring;
using testing::three_rings_at_rest;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const SimError& e) {
    return e.what();
  }
  return "";
}

TEST(SimWorld, ThePadsTouchTheRingsRobotPolygonAndTheTableItsWorldPolygon) {
  // A ring gripped where it lies: it touches the table and both pads at once.
  const auto board = one_peg_one_ring({0.45, 0.0, kMinor});
  SimWorld w(board, {}, hand_at_tube(board.rings[0], 0.03));
  ASSERT_EQ(w.set_finger_opening(0.0), Status::kOk);
  ASSERT_EQ(w.step(0.8), Status::kOk) << w.last_error();
  const mjModel* m = w.model();
  const mjData* d = w.data();
  const auto name = [&](int g) { return std::string(mj_id2name(m, mjOBJ_GEOM, g)); };
  const auto robot_polygon = [](const std::string& n) { return n.find("_robot_") != std::string::npos; };
  int pad_ring = 0, table_ring = 0;
  for (int i = 0; i < d->ncon; ++i) {
    std::string a = name(d->contact[i].geom1), b = name(d->contact[i].geom2);
    if (b.rfind("ring", 0) != 0) std::swap(a, b);
    if (b.rfind("ring", 0) != 0) continue;  // not a ring's contact
    if (a.find("pad") != std::string::npos) {
      ++pad_ring;
      EXPECT_TRUE(robot_polygon(b)) << a << " touched " << b;
    } else {
      ++table_ring;
      EXPECT_FALSE(robot_polygon(b)) << a << " touched " << b;
    }
  }
  EXPECT_GE(pad_ring, 2);
  EXPECT_GE(table_ring, 3);
}

TEST(SimWorld, TheModelHasTheBoardsBodiesAndTheGripper) {
  const auto board = three_rings_at_rest();
  PhysicsSettings s;
  SimWorld w(board, s, hand_away());
  const mjModel* m = w.model();
  // Table, floor, 3 pegs, 3 rings of N capsules, palm, 2 pads.
  EXPECT_EQ(m->ngeom, 2 + 3 + 3 * (s.ring_capsules + s.ring_robot_capsules) + 3);
  // 3 free rings (7 + 6 each), hand x, y, z, yaw, 2 fingers.
  EXPECT_EQ(m->nq, 3 * 7 + 4 + 2);
  EXPECT_EQ(m->nv, 3 * 6 + 4 + 2);
  EXPECT_EQ(m->nu, 6);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_EQ(m->opt.timestep, s.timestep_s);
  EXPECT_EQ(m->opt.impratio, s.impratio);
  EXPECT_EQ(m->njmax, s.njmax);
  EXPECT_EQ(m->nconmax, s.nconmax);
  EXPECT_EQ(m->nstack, s.nstack);
  // A ring's mass and inertia are the solid torus's.
  const int ring = mj_name2id(m, mjOBJ_BODY, "ring0");
  const auto in = torus_inertia(s.ring_density_kg_m3, 0.03, 0.006);
  EXPECT_DOUBLE_EQ(m->body_mass[ring], in.mass);
  EXPECT_NEAR(in.mass, 0.010, 0.0002);  // the task's ring weighs 10 g
  EXPECT_DOUBLE_EQ(m->body_inertia[3 * ring + 2], in.axial);
  EXPECT_DOUBLE_EQ(m->body_inertia[3 * ring + 0], in.diametral);
  // The hand starts where it was put, open as asked.
  EXPECT_TRUE(w.hand_pose().position.isApprox(hand_away().position, 1e-12));
  EXPECT_NEAR(w.finger_opening(), hand_away().opening, 1e-12);
  // The rings start where the board has them.
  const auto st = w.state();
  ASSERT_EQ(st.rings.size(), 3u);
  for (size_t i = 0; i < 3; ++i) EXPECT_TRUE(st.rings[i].centre.isApprox(board.rings[i].centre, 1e-12));
}

TEST(SimWorld, ARingDrivenIntoTheTableEdgeOnComesOutOnTop) {
  // A ring pressed edge-on into the table can sink its lowest capsule into it. MuJoCo resolves a
  // capsule in a box through the box's nearest face: past the middle of a 2 cm slab that was its
  // bottom face, and the ring ended threaded on the table, the slab through its hole, most of it
  // below the top (FLS Monte Carlo seed 24122027, episode 87: the 5.5 cm ring turned upright in the
  // grip and the arm pressed it into the table; it stood there, its centre 1.8 cm above the top,
  // and perception never saw it again). The table is 20 cm thick: here the FLS's ring stands
  // edge-on with its tube's centre circle 18 mm into the top (past the old slab's middle), and
  // comes out on top.
  auto board = three_rings_at_rest();
  auto& r = board.rings[2];
  r.major_radius = 0.055;
  r.axis = Eigen::Vector3d::UnitX();
  r.centre.z() = board.table_height + r.major_radius - 0.018;
  PhysicsSettings s;
  SimWorld w(board, s, hand_away());
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(w.step(s.timestep_s), Status::kOk);
  const RingState st = w.ring(2);
  const double tilt_sin = std::sqrt(std::max(0.0, 1.0 - st.axis.z() * st.axis.z()));
  const double lowest = st.centre.z() - r.major_radius * tilt_sin - r.minor_radius;
  EXPECT_GT(lowest, board.table_height - 0.002) << "the ring's lowest point (centre z " << st.centre.z() << ")";
}

TEST(SimWorld, ARingOutsideTheWorkspaceStillLiesOnTheTable) {
  // The table is under the workspace and under every ring and peg of the board: a ring beyond the
  // robot's reach rests where the board puts it (one 6 cm past the workspace fell to the floor,
  // and a test of a ring the image border cuts stopped for a ring that was not there).
  auto board = three_rings_at_rest();
  board.rings[2].centre.y() = board.workspace_min.y() - 0.06;
  PhysicsSettings s;
  SimWorld w(board, s, hand_away());
  for (int i = 0; i < 500; ++i) ASSERT_EQ(w.step(s.timestep_s), Status::kOk);
  const RingState r = w.ring(2);
  EXPECT_NEAR(r.centre.z(), board.table_height + kMinor, 5e-4) << "on the table top, not fallen";
  EXPECT_NEAR(r.centre.y(), board.rings[2].centre.y(), 1e-3);
  EXPECT_GT(r.axis.z(), 0.999) << "flat";
}

TEST(SimWorld, TheTorusInertiaMatchesItsClosedForm) {
  // m = rho 2 pi^2 R r^2; about the axis m (R^2 + 3/4 r^2), about a diameter m (R^2/2 + 5/8 r^2).
  const auto in = torus_inertia(1000.0, 0.1, 0.02);
  EXPECT_NEAR(in.mass, 1000.0 * 2 * M_PI * M_PI * 0.1 * 0.0004, 1e-12);
  EXPECT_NEAR(in.axial, in.mass * (0.01 + 0.75 * 0.0004), 1e-15);
  EXPECT_NEAR(in.diametral, in.mass * (0.005 + 0.625 * 0.0004), 1e-15);
  // Perpendicular axis theorem for a flat body does not hold for a torus, but I_axis < 2 I_diam does.
  EXPECT_LT(in.axial, 2 * in.diametral);
}

TEST(SimWorld, EverySettingIsRecordedAsNameValueLines) {
  const std::string text = format_physics_settings(PhysicsSettings{});
  EXPECT_NE(text.find("timestep_s 0.002\n"), std::string::npos) << text;
  EXPECT_NE(text.find("cone elliptic\n"), std::string::npos);
  EXPECT_NE(text.find("impratio 10\n"), std::string::npos);
  EXPECT_NE(text.find("noslip_iterations 5\n"), std::string::npos);
  EXPECT_NE(text.find("friction.pad.sliding 1.2\n"), std::string::npos);
  EXPECT_NE(text.find("finger.force_limit_n 70\n"), std::string::npos);
  EXPECT_NE(text.find("ring.capsules 12\n"), std::string::npos);
  EXPECT_NE(text.find("ring.robot_capsules 24\n"), std::string::npos);
  EXPECT_NE(text.find("size.nstack 150000\n"), std::string::npos);
  int lines = 0, fields = 0;
  for (char c : text) lines += c == '\n';
  const PhysicsSettings defaults;
  visit_physics_settings(defaults, [&](const char*, const auto&) { ++fields; });
  EXPECT_EQ(lines, fields);
  EXPECT_EQ(validate_physics_settings(PhysicsSettings{}), "");
}

/// A script that moves everything: a ring dropped on its peg, the hand closing on another ring,
/// lifting and carrying it.
std::vector<double> run_script(SimWorld& w) {
  EXPECT_EQ(w.set_finger_opening(0.0), Status::kOk);
  EXPECT_EQ(w.step(0.4), Status::kOk);
  const Eigen::Vector3d p = w.hand_pose().position;
  EXPECT_EQ(w.set_hand_target({p + Eigen::Vector3d(0.05, 0.02, 0.03), 0.2}), Status::kOk);
  EXPECT_EQ(w.step(0.6), Status::kOk) << w.last_error();
  return {w.qpos().begin(), w.qpos().end()};
}

scene::Board script_board() {
  auto b = one_peg_one_ring({0.5, 0.0, kPegHeight + 0.03});
  b.rings.push_back(testing::ring_at({0.4, -0.1, kMinor}, scene::Colour::kRed));
  return b;
}

TEST(SimWorld, TwoRunsOfOneScriptGiveBitIdenticalQpos) {
  const auto board = script_board();
  const auto hand = hand_at_tube(board.rings[1], 0.03);
  SimWorld a(board, {}, hand), b(board, {}, hand);
  const auto qa = run_script(a), qb = run_script(b);
  ASSERT_EQ(qa.size(), qb.size());
  EXPECT_EQ(std::memcmp(qa.data(), qb.data(), qa.size() * sizeof(double)), 0);
  // The same world after reset(), and a world compiled again from the same board.
  a.reset();
  const auto qr = run_script(a);
  EXPECT_EQ(std::memcmp(qa.data(), qr.data(), qa.size() * sizeof(double)), 0);
  SimWorld c(board, {}, hand);
  const auto qc = run_script(c);
  EXPECT_EQ(std::memcmp(qa.data(), qc.data(), qa.size() * sizeof(double)), 0);
  EXPECT_EQ(a.mjcf(), c.mjcf());
  // Something did move (the comparison is not of two idle worlds).
  EXPECT_GT(std::abs(qa[2] - (kPegHeight + 0.03)), 0.01);
}

TEST(SimWorld, ANonFiniteTargetIsRefusedAndTheWorldGoesOn) {
  const auto board = one_peg_one_ring({0.5, 0.0, kMinor + 0.001});
  SimWorld w(board, {}, hand_away());
  EXPECT_EQ(w.set_hand_target({{kNaN, 0, 0.2}, 0}), Status::kNonFiniteCommand);
  EXPECT_EQ(w.set_hand_target({{0.5, 0, 0.2}, std::numeric_limits<double>::infinity()}), Status::kNonFiniteCommand);
  EXPECT_EQ(w.set_finger_opening(kNaN), Status::kNonFiniteCommand);
  EXPECT_EQ(w.set_finger_opening(0.09), Status::kOutOfRange);
  EXPECT_EQ(w.set_finger_opening(-0.001), Status::kOutOfRange);
  EXPECT_EQ(w.set_grip_force_limit(kNaN), Status::kNonFiniteCommand);
  EXPECT_EQ(w.set_grip_force_limit(71.0), Status::kOutOfRange);
  EXPECT_EQ(w.step(kNaN), Status::kBadDuration);
  EXPECT_EQ(w.step(-0.002), Status::kBadDuration);
  EXPECT_EQ(w.step(0.0), Status::kBadDuration);
  EXPECT_EQ(w.step(0.003), Status::kBadDuration);  // not a whole number of 2 ms steps
  ASSERT_EQ(w.step(0.1), Status::kOk);
  EXPECT_TRUE(w.hand_pose().position.allFinite());
  EXPECT_TRUE((w.hand_pose().position - hand_away().position).norm() < 1e-3);  // the NaN target was not taken
  EXPECT_EQ(w.steps(), 50);
}

TEST(SimWorld, ABoardWithNoPegsIsRefusedWithAClearError) {
  auto board = one_peg_one_ring({0.5, 0.0, kMinor});
  board.pegs.clear();
  const std::string e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("no pegs"), std::string::npos) << e;
}

TEST(SimWorld, ARingOfRadiusZeroIsRefusedWithAClearError) {
  auto board = one_peg_one_ring({0.5, 0.0, kMinor});
  board.rings[0].major_radius = 0;
  std::string e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("rings[0].major_radius: must be > 0"), std::string::npos) << e;
  board.rings[0].major_radius = 0.03;
  board.rings[0].minor_radius = 0;
  e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("rings[0].minor_radius: must be > 0"), std::string::npos) << e;
  board.rings[0].minor_radius = 0.03;
  e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("must be < major_radius"), std::string::npos) << e;
  board.rings[0].minor_radius = 0.006;
  board.rings[0].axis = Eigen::Vector3d::Zero();
  e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("rings[0].axis"), std::string::npos) << e;
  board.rings[0].axis = Eigen::Vector3d::UnitZ();
  board.rings[0].centre.x() = kNaN;
  e = error_of([&] { SimWorld w(board); });
  EXPECT_NE(e.find("rings[0].centre: must be finite"), std::string::npos) << e;
}

TEST(SimWorld, BadSettingsAndAHandStartOutOfRangeAreRefused) {
  const auto board = one_peg_one_ring({0.5, 0.0, kMinor});
  PhysicsSettings s;
  s.timestep_s = kNaN;
  EXPECT_NE(error_of([&] { SimWorld w(board, s); }).find("timestep_s: must be finite"), std::string::npos);
  s = {};
  s.impratio = 0.5;
  EXPECT_NE(error_of([&] { SimWorld w(board, s); }).find("impratio"), std::string::npos);
  s = {};
  s.ring_capsules = 2;
  EXPECT_NE(error_of([&] { SimWorld w(board, s); }).find("ring.capsules"), std::string::npos);
  s = {};
  s.ring_robot_capsules = 65;
  EXPECT_NE(error_of([&] { SimWorld w(board, s); }).find("ring.robot_capsules"), std::string::npos);
  HandStart h;
  h.opening = 0.2;
  EXPECT_NE(error_of([&] { SimWorld w(board, {}, h); }).find("opening"), std::string::npos);
  h = {};
  h.position.z() = kNaN;
  EXPECT_NE(error_of([&] { SimWorld w(board, {}, h); }).find("hand start"), std::string::npos);
}

TEST(SimWorld, AStackTooSmallForAStepIsAnErrorNotAnExit) {
  // MuJoCo's own handler would print and exit(); the world's handler turns it into an error.
  const auto board = three_rings_at_rest();
  PhysicsSettings s;
  s.nstack = 1000;
  std::string e;
  try {
    SimWorld w(board, s, hand_away());
    EXPECT_EQ(w.step(0.2), Status::kPhysicsError);
    e = w.last_error();
    EXPECT_EQ(w.step(0.002), Status::kFailed);
    w.reset();
    EXPECT_EQ(w.steps(), 0);
  } catch (const SimError& x) {
    e = x.what();  // or already while compiling
  }
  EXPECT_NE(e.find("MuJoCo"), std::string::npos) << e;
}

TEST(SimWorld, ContactsNameTheirBodiesWithDepthAndForce) {
  const auto board = three_rings_at_rest();
  SimWorld w(board, {}, hand_away());
  ASSERT_EQ(w.step(0.2), Status::kOk);
  int ring_table = 0;
  double weight = 0;
  for (const auto& c : w.contacts()) {
    if ((c.kind1 == BodyKind::kTable && c.kind2 == BodyKind::kRing) || (c.kind1 == BodyKind::kRing && c.kind2 == BodyKind::kTable)) {
      ++ring_table;
      weight += c.normal_force_n;
      EXPECT_LT(c.depth_m, 0.001);
    }
  }
  EXPECT_GT(ring_table, 3);
  // The table carries the three rings' weight.
  const double m = torus_inertia(PhysicsSettings{}.ring_density_kg_m3, 0.03, 0.006).mass;
  EXPECT_NEAR(weight, 3 * m * 9.81, 0.05 * 3 * m * 9.81);
}

}  // namespace
}  // namespace surgauto::sim

#include "alloc_guard.hpp"

namespace surgauto::sim {
namespace {

TEST(SimWorld, StepsAllocateNothingOnTheHeap) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const auto board = testing::three_rings_at_rest();
  SimWorld w(board, {}, testing::hand_at_tube(board.rings[0], 0.03));
  ASSERT_EQ(w.set_finger_opening(0.0), Status::kOk);
  ASSERT_EQ(w.step(0.8), Status::kOk);  // noslip switches on while the pads touch the ring
  surgauto::testing::AllocGuard guard;
  for (int k = 0; k < 200; ++k) {
    if (k == 50) w.set_hand_target({w.hand_pose().position + Eigen::Vector3d(0.05, 0, 0.03), 0.2});
    if (w.step(0.002) != Status::kOk) break;
  }
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_EQ(w.steps(), 600);
}

}  // namespace
}  // namespace surgauto::sim

namespace surgauto::sim {
namespace {

TEST(SimWorld, MoreContactsThanTheListHoldsIsAPhysicsErrorNotSilentlyDropped) {
  // Seven rings put in one place, in the air: far more contacts than size.nconmax among them.
  // (Thirteen, as this test had them on the table top, overflow MuJoCo's stack already when the
  // world is built since the table is 20 cm thick, in the air too, from nine rings: also an error,
  // "MuJoCo refused the world", but not this one; why the slab's thickness moves that bound is not
  // known. The runs' own contact counts did not change: the goldens' at most 76 and 149.)
  auto board = testing::one_peg_one_ring({0.4, 0.1, 0.05});
  for (int i = 0; i < 6; ++i) board.rings.push_back(testing::ring_at({0.4, 0.1, 0.05}));
  SimWorld w(board, {}, testing::hand_away());
  EXPECT_EQ(w.step(0.1), Status::kPhysicsError);
  EXPECT_NE(w.last_error().find("contact list full"), std::string::npos) << w.last_error();
  EXPECT_EQ(w.step(0.1), Status::kFailed);
  w.reset();
  EXPECT_EQ(w.steps(), 0);
  EXPECT_TRUE(w.last_error().empty());
}

}  // namespace
}  // namespace surgauto::sim
