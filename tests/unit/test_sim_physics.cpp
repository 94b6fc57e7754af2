// The world is physical: a ring let go over its peg falls and threads, one let go beside it does
// not, a ring held by friction follows the hand and slips when the grip force falls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <Eigen/Geometry>

#include "surgauto/sim/sim_world.hpp"
#include "surgauto/sim/verdict.hpp"
#include "test_sim_boards.hpp"

namespace surgauto::sim {
namespace {

using testing::hand_at_tube;
using testing::hand_away;
using testing::kMajor;
using testing::kMinor;
using testing::kPegHeight;
using testing::kPegRadius;
using testing::one_peg_one_ring;

void print_ring(const char* what, const SimWorld& w) {
  const auto s = w.state().rings[0];
  std::printf("%s: t %.3f centre (%.4f %.4f %.4f) axis (%.3f %.3f %.3f) v %.4f w %.4f rest %.3f\n", what, w.time_s(),
              s.centre.x(), s.centre.y(), s.centre.z(), s.axis.x(), s.axis.y(), s.axis.z(), s.linear_speed,
              s.angular_speed, s.rest_s);
}

TEST(SimPhysics, ARingLetGoTwoCentimetresAboveItsPegFallsAndThreads) {
  // The ring's underside 2 cm above the peg's top, its centre on the peg's axis.
  SimWorld w(one_peg_one_ring({0.5, 0.0, kPegHeight + 0.02 + kMinor}), {}, hand_away());
  ASSERT_FALSE(judge(w.state(), w.board()).rings[0].threaded);
  ASSERT_EQ(w.step(2.0), Status::kOk) << w.last_error();
  print_ring("threaded", w);
  const auto v = judge(w.state(), w.board());
  const WorldState st = w.state();  // state() returns a copy: keep it while its rings are read
  const auto& s = st.rings[0];
  EXPECT_EQ(v.rings[0].around_peg, 0);
  EXPECT_TRUE(v.rings[0].at_rest);
  EXPECT_TRUE(v.rings[0].threaded);
  EXPECT_TRUE(v.all_threaded());
  EXPECT_FALSE(v.rings[0].off_table);
  // It fell to the table: lying flat, its centre one tube radius up.
  EXPECT_NEAR(s.centre.z(), kMinor, 0.002);
  EXPECT_GT(s.axis.z(), 0.99);
}

TEST(SimPhysics, ARingLetGoTwoCentimetresBesideItsPegDoesNotThread) {
  // The tube's outer edge 2 cm from the peg's side: the hole is not around the axis.
  const double off = kMajor + kMinor + kPegRadius + 0.02;
  SimWorld w(one_peg_one_ring({0.5 + off, 0.0, kPegHeight + 0.02 + kMinor}), {}, hand_away());
  ASSERT_EQ(w.step(2.0), Status::kOk) << w.last_error();
  print_ring("beside", w);
  const auto v = judge(w.state(), w.board());
  EXPECT_EQ(v.rings[0].around_peg, -1);
  EXPECT_TRUE(v.rings[0].at_rest);  // it came to rest on the table, off the peg
  EXPECT_FALSE(v.rings[0].threaded);
  EXPECT_EQ(v.threaded, 0);
  EXPECT_NEAR(w.state().rings[0].centre.z(), kMinor, 0.002);
}

/// Closes on ring 0's tube, lifts 3 cm and carries it 8 cm along x; returns the ring's offset from
/// the hand after the grasp closed (before the lift).
Eigen::Vector3d grasp_lift_carry(SimWorld& w) {
  EXPECT_EQ(w.set_finger_opening(0.0), Status::kOk);
  EXPECT_EQ(w.step(0.8), Status::kOk) << w.last_error();
  const Eigen::Vector3d start = w.hand_pose().position;
  const Eigen::Vector3d held = w.state().rings[0].centre - start;
  EXPECT_EQ(w.set_hand_target({start + Eigen::Vector3d(0, 0, 0.03), 0.0}), Status::kOk);
  EXPECT_EQ(w.step(0.5), Status::kOk) << w.last_error();
  EXPECT_EQ(w.set_hand_target({start + Eigen::Vector3d(0.08, 0, 0.03), 0.0}), Status::kOk);
  EXPECT_EQ(w.step(1.0), Status::kOk) << w.last_error();
  return held;
}

TEST(SimPhysics, ARingHeldByFrictionFollowsTheHandAndSlipsWhenTheGripForceFalls) {
  auto board = one_peg_one_ring({0.45, 0.0, kMinor});
  board.pegs[0].base = {0.45, 0.2, 0.0};
  SimWorld w(board, {}, hand_at_tube(board.rings[0], 0.03));
  const Eigen::Vector3d held = grasp_lift_carry(w);
  print_ring("held", w);
  const Eigen::Vector3d now = w.state().rings[0].centre - w.hand_pose().position;
  std::printf("slip %.3f mm, opening %.4f\n", (now - held).norm() * 1e3, w.finger_opening());
  EXPECT_LT((now - held).norm(), 0.001) << "the ring slipped in the fingers";
  EXPECT_GT(w.state().rings[0].centre.z(), kMinor + 0.025);  // lifted 3 cm, not dragged
  // The pads hold it: pad-ring contacts carry a squeeze.
  double squeeze = 0;
  for (const auto& c : w.contacts())
    if ((c.kind1 == BodyKind::kPad && c.kind2 == BodyKind::kRing) || (c.kind1 == BodyKind::kRing && c.kind2 == BodyKind::kPad))
      squeeze += c.normal_force_n;
  std::printf("squeeze %.2f N\n", squeeze);
  EXPECT_GT(squeeze, 1.0);

  // The grip's force limit falls near zero: friction can no longer carry 0.1 N, the ring falls.
  ASSERT_EQ(w.set_grip_force_limit(0.01), Status::kOk);
  ASSERT_EQ(w.step(1.0), Status::kOk) << w.last_error();
  print_ring("slipped", w);
  EXPECT_LT(w.state().rings[0].centre.z(), kMinor + 0.01);  // back on the table
  EXPECT_FALSE(judge(w.state(), w.board()).rings[0].off_table);
}

TEST(SimPhysics, ARingHeldWithNoslipOnEveryStepStaysPut) {
  auto board = one_peg_one_ring({0.45, 0.0, kMinor});
  board.pegs[0].base = {0.45, 0.2, 0.0};
  PhysicsSettings s;
  s.noslip_only_while_gripping = false;
  SimWorld w(board, s, hand_at_tube(board.rings[0], 0.03));
  const Eigen::Vector3d held = grasp_lift_carry(w);
  const Eigen::Vector3d now = w.state().rings[0].centre - w.hand_pose().position;
  EXPECT_LT((now - held).norm(), 0.001);
}


TEST(SimPhysics, ARingThatJamsLeaningOnItsPegIsNotThreaded) {
  // At MuJoCo's default friction (1) a ring let go 2 cm off the axis, tilted 10 deg, catches on the
  // peg's top and stays leaning on it, as the prototype's did: at rest, but its hole is not around
  // the axis (the peg does not pass through its plane).
  auto board = one_peg_one_ring({0.52, 0.0, kPegHeight + 0.02 + kMinor});
  board.rings[0].axis = Eigen::AngleAxisd(-10 * M_PI / 180, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ();
  PhysicsSettings s;
  s.peg_friction.sliding = s.ring_friction.sliding = 1.0;
  SimWorld w(board, s, hand_away());
  ASSERT_EQ(w.step(3.0), Status::kOk) << w.last_error();
  print_ring("jammed", w);
  const auto ring = w.state().rings[0];
  EXPECT_LT(std::abs(ring.axis.z()), std::cos(45 * M_PI / 180)) << "it did not jam: it lies flat";
  EXPECT_GT(ring.centre.z(), 0.03);
  const auto v = judge(w.state(), w.board());
  EXPECT_TRUE(v.rings[0].at_rest);
  EXPECT_EQ(v.rings[0].around_peg, -1);
  EXPECT_FALSE(v.rings[0].threaded);
}
TEST(SimPhysics, ARingPushedOffTheTableIsReported) {
  // The table ends 5 cm past the workspace and the board's rings; a ring at the workspace's edge
  // pushed 30 cm beyond it slides over the table's edge and falls to the floor.
  auto board = one_peg_one_ring({0.5, 0.0, kMinor});
  board.rings[0].centre = {board.workspace_max.x(), 0.0, kMinor};
  SimWorld w(board, {}, hand_away());
  Push shove;
  shove.max_force_n = 1.0;
  shove.duration_s = 2.0;
  ASSERT_EQ(w.push_ring(0, board.rings[0].centre + Eigen::Vector3d(0.3, 0.0, 0.0), shove), Status::kOk);
  ASSERT_EQ(w.step(2.5), Status::kOk) << w.last_error();
  const auto v = judge(w.state(), w.board());
  EXPECT_TRUE(v.rings[0].off_table);
  EXPECT_EQ(v.off_table, 1);
  EXPECT_FALSE(v.rings[0].threaded);
}

}  // namespace
}  // namespace surgauto::sim

namespace surgauto::sim {
namespace {

/// The same physics at other step sizes and capsule counts: (timestep s, capsules per ring).
class SimPhysicsAcross : public ::testing::TestWithParam<std::tuple<double, int>> {
 protected:
  PhysicsSettings settings() const {
    PhysicsSettings s;
    s.timestep_s = std::get<0>(GetParam());
    s.ring_capsules = std::get<1>(GetParam());
    return s;
  }
};

TEST_P(SimPhysicsAcross, ARingLetGoAboveItsPegThreadsAndBesideItDoesNot) {
  SimWorld on(one_peg_one_ring({0.5, 0.0, kPegHeight + 0.02 + kMinor}), settings(), hand_away());
  ASSERT_EQ(on.step(2.0), Status::kOk) << on.last_error();
  EXPECT_TRUE(judge(on.state(), on.board()).rings[0].threaded);
  SimWorld beside(one_peg_one_ring({0.5 + kMajor + kMinor + kPegRadius + 0.02, 0.0, kPegHeight + 0.02 + kMinor}),
                  settings(), hand_away());
  ASSERT_EQ(beside.step(2.0), Status::kOk) << beside.last_error();
  EXPECT_FALSE(judge(beside.state(), beside.board()).rings[0].threaded);
}

TEST_P(SimPhysicsAcross, ARingHeldByFrictionStaysPutWhileCarried) {
  auto board = one_peg_one_ring({0.45, 0.0, kMinor});
  board.pegs[0].base = {0.45, 0.2, 0.0};
  SimWorld w(board, settings(), hand_at_tube(board.rings[0], 0.03));
  const Eigen::Vector3d held = grasp_lift_carry(w);
  const double slip = (w.state().rings[0].centre - w.hand_pose().position - held).norm();
  std::printf("timestep %g capsules %d: slip %.3f mm\n", std::get<0>(GetParam()), std::get<1>(GetParam()), slip * 1e3);
  EXPECT_LT(slip, 0.001);
  ASSERT_EQ(w.set_grip_force_limit(0.01), Status::kOk);
  ASSERT_EQ(w.step(1.0), Status::kOk) << w.last_error();
  EXPECT_LT(w.state().rings[0].centre.z(), kMinor + 0.01);
}

INSTANTIATE_TEST_SUITE_P(StepsAndCapsules, SimPhysicsAcross,
                         ::testing::Values(std::tuple{0.001, 12}, std::tuple{0.004, 12}, std::tuple{0.002, 8},
                                           std::tuple{0.002, 16}, std::tuple{0.004, 8}));

}  // namespace
}  // namespace surgauto::sim

namespace surgauto::sim {
namespace {

/// A ring of major radius `major` (tube 7 mm) gripped across its tube at `phi_deg` about its axis
/// (the polygons' vertices are at multiples of 360 / N degrees), lifted 3 cm and let go: the
/// fingers open to the controller's 4.5 cm. Returns the ring centre's height 0.8 s later (m).
double height_after_letting_go(const PhysicsSettings& s, double major, double phi_deg) {
  auto board = one_peg_one_ring({0.45, 0.0, 0.007});
  board.rings[0].major_radius = major;
  board.rings[0].minor_radius = 0.007;
  board.pegs[0].base = {0.45, 0.2, 0.0};
  const double phi = phi_deg * std::numbers::pi / 180;
  const auto& r = board.rings[0];
  HandStart h;
  h.position = {r.centre.x() + major * std::cos(phi), r.centre.y() + major * std::sin(phi), r.centre.z() - r.minor_radius + 0.011};
  h.yaw = phi - std::numbers::pi / 2;  // the pads close along the radius
  h.opening = 0.03;
  SimWorld w(board, s, h);
  EXPECT_EQ(w.set_finger_opening(0.0), Status::kOk);
  EXPECT_EQ(w.step(0.8), Status::kOk) << w.last_error();
  const Eigen::Vector3d start = w.hand_pose().position;
  EXPECT_EQ(w.set_hand_target({start + Eigen::Vector3d(0, 0, 0.03), h.yaw}), Status::kOk);
  EXPECT_EQ(w.step(0.6), Status::kOk) << w.last_error();
  EXPECT_GT(w.state().rings[0].centre.z(), 0.03) << "lifted with the hand";
  EXPECT_EQ(w.set_finger_opening(0.045), Status::kOk);
  EXPECT_EQ(w.step(0.8), Status::kOk) << w.last_error();
  return w.state().rings[0].centre.z();
}

TEST(SimPhysics, AnOpenedGripLetsARingGoAtEveryGraspAngle) {
  // Small to large rings; the grasp on a vertex of both polygons (90), between (93.75, 97.5) and
  // on the robot polygon's next vertex (105). Back on the table: centre one tube radius up.
  for (double major : {0.024, 0.026, 0.033})
    for (double phi : {90.0, 93.75, 97.5, 105.0}) {
      const double z = height_after_letting_go({}, major, phi);
      std::printf("R %.3f phi %6.2f: %.4f m\n", major, phi, z);
      EXPECT_LT(z, 0.012) << "R " << major << " at " << phi << " deg rode the opened fingers";
    }
}

TEST(SimPhysics, WithTheWorldsCoarsePolygonForThePadsTooAnOpenedGripCarriesASmallRing) {
  // Why the robot meets a finer polygon: on the 12-gon's inner corner the pad's edge wedges (the
  // two faces' normals 150 degrees apart, past the friction angle at mu 1.2) and the opened grip
  // carries the ring up with it. This is the test above's case with that one setting changed.
  PhysicsSettings s;
  s.ring_robot_capsules = s.ring_capsules;
  EXPECT_GT(height_after_letting_go(s, 0.025, 90.0), 0.03);
}

}  // namespace
}  // namespace surgauto::sim
