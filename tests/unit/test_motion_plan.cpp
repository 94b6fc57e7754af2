// MotionPlan on its own: climbing first, the raised pre-grasp, the lift centred on a peg, the
// floor and workspace clamps, the wrist's half turn.
#include <gtest/gtest.h>

#include <cmath>

#include "core_world_fixture.hpp"
#include "surgauto/core/motion_plan.hpp"
#include "surgauto/core/safety_filter.hpp"

using namespace surgauto;
using namespace surgauto::core;
using surgauto::testing::HandWorld;

namespace {

constexpr double kPi = 3.141592653589793;

struct Fixture {
  HandWorld h;
  MotionPlan plan;
  Fixture() {
    plan.configure(h.cfg.settings);
    EXPECT_EQ(h.see(), Status::kOk);
  }
};

}  // namespace

TEST(MotionPlan, AMoveFromBelowAPegTopItPassesClimbsToItsTopMarginFirst) {
  Fixture f;
  const double margin = f.h.cfg.settings.obstacles.top_margin;
  const Vec3& red_top = f.h.peg_top[0];
  double h = 0.0;
  // From 3 cm beside the red peg, low, to far away: over its top first.
  const Vec3 from = red_top + Vec3(0.03, 0.0, -0.07);
  EXPECT_TRUE(f.plan.needs_climb(f.h.world, from, Vec3(0.40, 0.0, 0.30), h));
  EXPECT_DOUBLE_EQ(h, red_top.z() + margin);
  // Already above it: no climb.
  EXPECT_FALSE(f.plan.needs_climb(f.h.world, red_top + Vec3(0.03, 0, margin + 0.01), Vec3(0.40, 0.0, 0.30), h));
  // No peg within the hand's reach of the segment: -inf.
  EXPECT_EQ(f.plan.clear_height(f.h.world, Vec3(0.30, -0.35, 0.01), Vec3(0.30, -0.30, 0.01)), -INFINITY);
}

TEST(MotionPlan, ThePregraspIsRaisedOverAPegTheHandCanReach) {
  Fixture f;
  const MotionSettings& m = f.h.cfg.settings.motion;
  const Vec3 far_grasp(0.30, -0.35, 0.006);
  EXPECT_DOUBLE_EQ(f.plan.pregrasp_goal(f.h.world, far_grasp).z(), far_grasp.z() + m.pregrasp_height);
  const Vec3 near_grasp = f.h.peg_top[0] + Vec3(0.04, 0.0, -0.074);
  EXPECT_DOUBLE_EQ(f.plan.pregrasp_goal(f.h.world, near_grasp).z(),
                   std::fmax(near_grasp.z() + m.pregrasp_height, f.h.peg_top[0].z() + f.h.cfg.settings.obstacles.top_margin));
}

TEST(MotionPlan, ARingTakenFromAroundAPegIsLiftedCentredOnIt) {
  Fixture f;
  // The red ring lies around the green peg, 1 cm off its axis.
  const Vec3 green = f.h.peg_top[1];
  f.h.set_ring(kColourRed, Vec3(green.x() + 0.01, green.y(), 0.006));
  ASSERT_EQ(f.h.see(), Status::kOk);
  const Vec3 tcp(green.x() + 0.01 - 0.03, green.y(), 0.006);
  const Vec3 lift = f.plan.lift_goal(f.h.world, 0, tcp);
  EXPECT_NEAR(lift.x() - tcp.x(), -0.01, 1e-12);
  EXPECT_NEAR(lift.y() - tcp.y(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(lift.z(), tcp.z() + f.h.cfg.settings.motion.lift_height);
  // A ring on the table away from every peg: straight up.
  f.h.set_ring(kColourRed, Vec3(0.30, -0.30, 0.006));
  ASSERT_EQ(f.h.see(), Status::kOk);
  const Vec3 up = f.plan.lift_goal(f.h.world, 0, Vec3(0.27, -0.30, 0.006));
  EXPECT_DOUBLE_EQ(up.x(), 0.27);
  EXPECT_DOUBLE_EQ(up.y(), -0.30);
}

TEST(MotionPlan, ADmpSampleStaysAboveTheLowerOfItsEndsAndInsideTheWorkspace) {
  Fixture f;
  const LimitSettings& l = f.h.cfg.settings.limits;
  const Vec3 start(0.40, 0.0, 0.20), goal(0.50, 0.10, 0.10);
  EXPECT_DOUBLE_EQ(f.plan.keep_in_bounds(Vec3(0.45, 0.05, 0.05), Vec3(0.45, 0.05, 0.12), start, goal, 0.0).z(), 0.10);
  const Vec3 out = f.plan.keep_in_bounds(Vec3(l.workspace_max.x() + 0.1, 0.0, 0.2), Vec3(0.5, 0.0, 0.2), start, goal, 0.004);
  EXPECT_DOUBLE_EQ(out.x(), l.workspace_max.x());
  // Begun outside: not pulled in by more than it moves.
  const Vec3 before(l.workspace_max.x() + 0.05, 0.0, 0.2);
  EXPECT_DOUBLE_EQ(f.plan.keep_in_bounds(before + Vec3(0.01, 0, 0), before, before, goal, 0.004).x(), before.x());
}

// Found on physics (seed 24122030, episodes 942 and 971): a gesture's DMP came down at 0.4 m/s
// onto its floor (the pre-grasp's height) and was cut off there in one tick; the safety filter,
// braking by itself at 4 m/s^2, went 1.4-1.9 cm below the floor, and the hand met a neighbouring
// ring and a peg's top. Coming down onto the floor the sample brakes, and the real filter following
// it stays within a millimetre of the floor.
TEST(MotionPlan, ADmpSampleComingDownOntoItsFloorBrakesSoThatTheSafetyFilterStopsThere) {
  Fixture f;
  const LimitSettings& l = f.h.cfg.settings.limits;
  const Vec3 start(0.40, 0.0, 0.30), goal(0.50, 0.10, 0.10);
  constexpr double kDt = 0.004, kSpeed = 0.4;
  auto lowest = [&](bool brake) {
    SafetyFilter filter;
    filter.configure(l);
    Pose p{start, tool_down(0.0)};
    filter.reset(p);
    Vec3 before = start, dmp = start;
    double low = 1e9, max_drop = 0;
    for (int k = 0; k < 1000; ++k) {
      dmp.z() -= kSpeed * kDt;  // a DMP sample going on down past the floor
      const Vec3 x = f.plan.keep_in_bounds(dmp, before, start, goal, brake ? kDt : 0.0);
      max_drop = std::fmax(max_drop, before.z() - x.z());
      before = x;
      p.position = x;
      filter.track(p, kDt);
      low = std::fmin(low, filter.pose().position.z());
    }
    EXPECT_DOUBLE_EQ(before.z(), goal.z()) << "it ends on the floor";
    EXPECT_LE(max_drop, kSpeed * kDt + 1e-12) << "never faster than the DMP";
    return low;
  };
  EXPECT_GE(lowest(true), goal.z() - 0.001);
  // Cut off in one tick (dt 0: no braking), the same filter overshoots by centimetres: what the
  // braking is for.
  EXPECT_LT(lowest(false), goal.z() - 0.01);
}

TEST(MotionPlan, AHalfTurnOfTheFingersGoesTheWayTheWristHasRoomFor) {
  Fixture f;
  const Vec3 p(0.5, 0.0, 0.2);
  const double ref = f.h.cfg.settings.motion.heading_reference;
  // Within kMaxDmpTurn: the turn itself.
  const Quat q0 = tool_down(ref), q1 = tool_down(ref + 1.0);
  EXPECT_LT(angle_between(f.plan.wrist_way(p, q0, p, q1), q1), 1e-12);
  // From 100 degrees one side of the wrist's middle to 100 the other: 200 degrees through the
  // middle, not the 160 past the far side. The DMP turns kMaxDmpTurn of it.
  const double a = 100.0 * kPi / 180.0;
  const Quat from = tool_down(ref + a), to = tool_down(ref - a);
  const Quat way = f.plan.wrist_way(p, from, p, to);
  EXPECT_NEAR(std::remainder(finger_heading(way) - (ref + a - MotionPlan::kMaxDmpTurn), 2 * kPi), 0.0, 1e-9);
}

TEST(MotionPlan, ARingAtTheWorkspacesEdgeBesideAPegIsPushedWithTheHandsLongSideLeading) {
  // Monte Carlo seed 24122051, episode 121: a ring moved to the workspace's edge nearest the robot
  // (centre 0.5 mm outside it), a tall peg 5.8 cm on its other side. The ways that keep the fingers
  // inside the workspace run past the peg, and across each of them the hand's 10 cm span reached
  // it: no push with the narrow side leading. With the closing axis along the drag one clears.
  struct {
    HandWorld h;
    MotionPlan plan;
  } f;
  f.h.cfg.settings.limits.workspace_min.x() = 0.25;
  f.h.peg_top[1] = Vec3(0.3082, 0.010, 0.08);  // the pegs are calibrated from the first frame
  f.h.p.pegs[1].top = f.h.peg_top[1];
  const Vec3 c(0.2495, 0.0, 0.006);
  f.h.set_ring(kColourRed, c);
  f.plan.configure(f.h.cfg.settings);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_NEAR((f.h.world.place_top(1) - f.h.peg_top[1]).norm(), 0.0, 1e-12);
  MotionPlan::Push push;
  ASSERT_TRUE(f.plan.plan_push(f.h.world, 0, push));
  const Vec3 drag = (push.end - push.start).normalized();
  const Vec3 closing(-std::sin(push.axis_heading), std::cos(push.axis_heading), 0.0);
  EXPECT_NEAR(std::abs(closing.dot(drag)), 1.0, 1e-9) << "the closing axis along the drag";
  EXPECT_TRUE(f.plan.inside_workspace(push.start));
  EXPECT_TRUE(f.plan.inside_workspace(push.end));
  // Independently: the hand (its long axis along the drag, hand_half_span to either side of the
  // TCP, hand_radius thick) keeps push_clearance from every peg all the way, in plan view.
  const ObstacleSettings& o = f.h.cfg.settings.obstacles;
  const double need = o.hand_radius + f.h.cfg.settings.motion.push_clearance;
  for (int i = 0; i <= 100; ++i) {
    const Vec3 tcp = push.start + (push.end - push.start) * (i / 100.0);
    for (const Vec3& top : f.h.peg_top) {
      double nearest = 1e9;
      for (int k = -50; k <= 50; ++k) {
        const Vec3 q = tcp + drag * (o.hand_half_span * k / 50.0);
        nearest = std::fmin(nearest, std::hypot(q.x() - top.x(), q.y() - top.y()));
      }
      EXPECT_GE(nearest, need - 1e-3) << "at " << i << "% of the drag";
    }
  }
  // The fingers go down inside the ring's hole.
  const double hole = f.h.cfg.settings.task.ring_major_radius[0] - f.h.cfg.settings.task.ring_minor_radius;
  EXPECT_LT(std::hypot(push.start.x() - c.x(), push.start.y() - c.y()), hole);
}
