// The paper's experimental protocol (Sec. IV) in the closed-loop simulation: the full task in 10
// different ring orders, 5 rings dropped while carried, 5 rings moved while the arm approaches
// them. Success is judged by the simulator's own state (every ring on its peg), independently of
// the core's opinion, and no sampled configuration of the arm may collide.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "output_lines.hpp"
#include "scenario.hpp"
#include "setpoint_limits.hpp"
#include "simulation.hpp"
#include "surgauto/camera/frame.hpp"
#include "surgauto/io/input_error.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

const LoopSetup& setup() {
  static const LoopSetup s = load_setup(harness::default_task_dir(SURGAUTO_FIXTURES_DIR), SURGAUTO_FIXTURES_DIR);
  return s;
}

Scenario base(bool mirrored) {
  Scenario s = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  if (mirrored) {
    for (auto& r : s.board.rings) r.centre.y() = -r.centre.y();
    for (auto& p : s.board.pegs) p.base.y() = -p.base.y();
  }
  return s;
}

// Runs a scenario; every run also checks that the set-point never exceeded its speed,
// acceleration and jerk limits (finite differences of the recorded outputs), safe stops included.
RunResult run(const Scenario& s, const std::string& what) {
  std::vector<std::string> out;
  const RunResult r = run_scenario(setup(), s, RunOptions{}, nullptr, &out);
  surgauto::testing::SetpointLimits limits;
  for (const auto& l : out) {
    const auto o = surgauto::testing::parse_output_line(l);
    limits.add(o.time_ns, o.setpoint);
  }
  EXPECT_EQ(limits.check(core::LimitSettings{}), "") << what;
  return r;
}

void expect_success(const Scenario& s, const std::string& what) {
  const RunResult r = run(s, what);
  EXPECT_TRUE(r.success) << what << ": " << r.reason;
  EXPECT_EQ(r.rings_placed, r.rings) << what;
  EXPECT_EQ(r.collisions, 0) << what << ": " << r.first_collision;
  EXPECT_GT(r.min_clearance, 0.0) << what;
  for (double t : r.transfer_times) EXPECT_TRUE(std::isfinite(t)) << what;
  if (!s.faults.empty()) {
    EXPECT_EQ(r.faults_applied, static_cast<int>(s.faults.size())) << what;
  }
}

class Orders : public ::testing::TestWithParam<int> {};

TEST_P(Orders, FullTaskInThisOrder) {
  const int k = GetParam();  // 0..5: the paper layout in every order; 6..9: mirrored layout
  Scenario s = base(k >= 6);
  std::vector<int> order = {0, 1, 2};  // red, green, blue
  for (int i = 0; i < k % 6; ++i) std::next_permutation(order.begin(), order.end());
  if (k >= 6) std::reverse(order.begin(), order.end());
  s.sequence = order;
  s.camera_seed = 100 + static_cast<uint64_t>(k);
  expect_success(s, "order case " + std::to_string(k));
}
INSTANTIATE_TEST_SUITE_P(Paper, Orders, ::testing::Range(0, 10));

class Drops : public ::testing::TestWithParam<int> {};

TEST_P(Drops, RingFallsWhileCarriedAndIsRegrasped) {
  const int k = GetParam();
  Scenario s = base(false);
  Fault f;
  f.kind = FaultKind::kDropRing;
  const int rings[] = {0, 2, 1, 0, 2};  // red, blue, green, red, blue
  const double fractions[] = {0.3, 0.45, 0.6, 0.5, 0.35};
  f.ring = rings[k];
  f.carry_fraction = fractions[k];
  s.faults = {f};
  s.camera_seed = 200 + static_cast<uint64_t>(k);
  const RunResult r = run(s, "drop case " + std::to_string(k));
  EXPECT_TRUE(r.success) << "drop case " << k << ": " << r.reason;
  EXPECT_GE(r.drops, 1) << "the rules must have chosen Drop";
  EXPECT_GE(r.regrasps, 1) << "and MoveAndGrasp again";
  EXPECT_EQ(r.faults_applied, 1);
  EXPECT_EQ(r.collisions, 0) << r.first_collision;
}
INSTANTIATE_TEST_SUITE_P(Paper, Drops, ::testing::Range(0, 5));

class Moves : public ::testing::TestWithParam<int> {};

TEST_P(Moves, RingMovedDuringTheApproachIsStillGrasped) {
  const int k = GetParam();
  Scenario s = base(false);
  Fault f;
  f.kind = FaultKind::kMoveRing;
  const int rings[] = {0, 2, 1, 0, 1};
  const Eigen::Vector2d by[] = {{0.03, 0.0}, {-0.03, 0.02}, {0.02, -0.03}, {0.0, -0.04}, {0.03, 0.03}};
  f.ring = rings[k];
  f.by = by[k];
  f.approach_fraction = 0.3 + 0.05 * k;
  s.faults = {f};
  s.camera_seed = 300 + static_cast<uint64_t>(k);
  const RunResult r = run(s, "move case " + std::to_string(k));
  EXPECT_TRUE(r.success) << "move case " << k << ": " << r.reason;
  EXPECT_EQ(r.faults_applied, 1);
  EXPECT_EQ(r.drops, 0) << "the DMP re-plans at the motion level; no task-level recovery needed";
  EXPECT_EQ(r.collisions, 0) << r.first_collision;
}
INSTANTIATE_TEST_SUITE_P(Paper, Moves, ::testing::Range(0, 5));

TEST(Faults, MissedGraspIsNoticedAndRetried) {
  Scenario s = base(false);
  Fault f;
  f.kind = FaultKind::kMissGrasp;
  f.ring = 2;  // blue
  s.faults = {f};
  const RunResult r = run(s, ::testing::UnitTest::GetInstance()->current_test_info()->name());
  EXPECT_TRUE(r.success) << r.reason;
  EXPECT_EQ(r.faults_applied, 1);
  EXPECT_GE(r.drops, 1) << "rule-3-grasp-failed chooses Drop";
  EXPECT_GE(r.regrasps, 1);
}

TEST(Faults, DroppedFramesOnlyPauseTheMotion) {
  Scenario s = base(false);
  Fault f;
  f.kind = FaultKind::kDropFrames;
  f.from = 3.0;
  f.to = 3.6;  // 600 ms without a frame: longer than the 300 ms percept age limit
  Fault g;
  g.kind = FaultKind::kLateFrames;
  g.from = 7.0;
  g.to = 9.0;
  g.delay_ms = 120;
  s.faults = {f, g};
  const RunResult r = run(s, ::testing::UnitTest::GetInstance()->current_test_info()->name());
  EXPECT_TRUE(r.success) << r.reason;
}

TEST(Faults, RingOutOfReachStopsSafelyWithAReason) {
  Scenario s = base(false);
  s.board.rings[2].centre.x() = 0.90;  // the green ring (last in the order) beyond the workspace box
  const RunResult r = run(s, ::testing::UnitTest::GetInstance()->current_test_info()->name());
  EXPECT_FALSE(r.success);
  const bool named = r.reason.find("out_of_workspace") != std::string::npos || r.reason.find("ring_not_found") != std::string::npos;
  EXPECT_TRUE(named) << r.reason;
  EXPECT_EQ(r.rings_placed, 2) << "the two reachable rings are placed first";
  EXPECT_EQ(r.collisions, 0);
}

// The fraction of a ring's outer rim (64 points) that projects into the image, in closed form.
double rim_in_image(const scene::CameraModel& cam, const scene::Ring& ring, const Eigen::Vector3d& c) {
  int in = 0;
  for (int a = 0; a < 64; ++a) {
    const double th = a * 3.141592653589793 / 32;
    const Eigen::Vector3d p = c + (ring.major_radius + ring.minor_radius) * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    double u = 0, v = 0;
    if (camera::project(cam, p, u, v) && u >= 0 && v >= 0 && u <= cam.width - 1 && v <= cam.height - 1) ++in;
  }
  return in / 64.0;
}

// The green ring (last in the order) moved toward -y until the image border leaves between lo and
// hi of its rim in the image.
bool put_green_at_the_border(Scenario& s, double lo, double hi) {
  scene::Ring& green = s.board.rings[2];
  if (green.colour != scene::Colour::kGreen) return false;
  for (double y = -0.12; y > -0.60; y -= 0.002) {
    const Eigen::Vector3d c(green.centre.x(), y, green.centre.z());
    const double f = rim_in_image(s.board.camera, green, c);
    if (f >= lo && f <= hi) {
      green.centre = c;
      return true;
    }
  }
  return false;
}

TEST(Faults, ARingTheImageBorderCutsButLeavesMostlyInViewIsPlaced) {
  // Its fit holds (test_camera_border.cpp): perception reports it, not as a partial view, and the
  // task goes on as with a ring wholly in view.
  Scenario s = base(false);
  ASSERT_TRUE(put_green_at_the_border(s, 0.6, 0.8)) << "a place the border cuts";
  expect_success(s, ::testing::UnitTest::GetInstance()->current_test_info()->name());
}

TEST(Faults, ARingTheImageBorderLeavesMostlyOutOfViewStopsSayingSo) {
  // Less than half of its circle in view: perception leaves it out (its fit could be cm off), the
  // looks aside move the hand, not the camera, and the stop says the border is why, not only that
  // the ring was not seen.
  Scenario s = base(false);
  ASSERT_TRUE(put_green_at_the_border(s, 0.25, 0.35)) << "a place the border cuts";
  const RunResult r = run(s, ::testing::UnitTest::GetInstance()->current_test_info()->name());
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.reason.find("ring_not_found"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("cut by the image border"), std::string::npos) << r.reason;
  EXPECT_EQ(r.rings_placed, 2) << "the two rings in view are placed first";
  EXPECT_EQ(r.collisions, 0);
}

}  // namespace
