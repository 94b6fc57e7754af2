// GraspTarget on its own: which candidate a grasp takes, what the robot side's verdicts mean for
// it, and how a candidate keeps its identity across frames (associate()).
#include <gtest/gtest.h>

#include <cmath>

#include "core_world_fixture.hpp"
#include "surgauto/core/grasp_target.hpp"
#include "surgauto/core/motion_plan.hpp"

using namespace surgauto;
using namespace surgauto::core;
using surgauto::testing::HandWorld;

namespace {

constexpr double kPi = 3.141592653589793;
constexpr int kRed = 0;  // the task's ring index of the red ring

struct Fixture {
  HandWorld h;
  MotionPlan plan;
  GraspTarget t;
  Fixture() {
    plan.configure(h.cfg.settings);
    t.configure(plan, h.cfg.settings.perception, h.cfg.settings.motion.max_reaims);
    t.reset();
  }
  double angle_of(const Vec3& p) const {
    const Vec3 r = p - h.world.ring_centre(kRed);
    return std::atan2(r.y(), r.x());
  }
};

}  // namespace

TEST(GraspTarget, ARingWithoutCandidatesIsGraspedAtThePerceptsPoint) {
  Fixture f;
  ASSERT_EQ(f.h.see(), Status::kOk);
  EXPECT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  EXPECT_EQ(f.t.associate(f.h.world, kRed).matched, nullptr);
  EXPECT_TRUE(f.t.point(f.h.world, kRed).isApprox(f.h.ring(kColourRed).grasp));
}

TEST(GraspTarget, WhileTheCheckPassedAnyOnlyThoseAreChosenInPerceptionsOrder) {
  Fixture f;
  f.h.add_candidate(kColourRed, kPi, Verdict::kRefused);
  f.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kPassed, 1.0);
  f.h.add_candidate(kColourRed, -kPi / 2, Verdict::kPassed, 2.0);
  ASSERT_EQ(f.h.see(), Status::kOk);
  // After 0, 1, 2 grasps that closed on nothing: the first passed, the second, the first again.
  const double want[] = {kPi / 2, -kPi / 2, kPi / 2};
  for (int failures = 0; failures < 3; ++failures) {
    ASSERT_EQ(f.t.choose(f.h.world, kRed, failures), Status::kOk);
    EXPECT_NEAR(f.angle_of(f.t.point(f.h.world, kRed)), want[failures], 1e-9) << "after " << failures << " misses";
    double heading = 0.0;
    ASSERT_TRUE(f.t.aim(f.h.world, kRed, 0.0, heading));
    EXPECT_EQ(heading, failures == 1 ? 2.0 : 1.0) << "a passed candidate is closed with the heading it passed with";
  }
}

TEST(GraspTarget, UncheckedCandidatesAreTakenWhenNoneWasChecked) {
  Fixture f;
  f.h.add_candidate(kColourRed, kPi, Verdict::kUnchecked);
  f.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 1), Status::kOk);
  EXPECT_NEAR(std::abs(f.angle_of(f.t.point(f.h.world, kRed))), 0.0, 1e-9);
}

TEST(GraspTarget, EveryCandidateRefusedIsOutOfReachAndOnlyOutsideTheWorkspaceIsOutOfWorkspace) {
  Fixture f;
  f.h.add_candidate(kColourRed, kPi, Verdict::kRefused);
  f.h.add_candidate(kColourRed, 0.0, Verdict::kRefused);
  ASSERT_EQ(f.h.see(), Status::kOk);
  EXPECT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kRingOutOfReach);

  Fixture g;
  g.h.set_ring(kColourRed, Vec3(g.h.cfg.settings.limits.workspace_max.x() + 0.01, 0.12, 0.006));
  g.h.add_candidate(kColourRed, 0.0, Verdict::kPassed);
  ASSERT_EQ(g.h.see(), Status::kOk);
  EXPECT_EQ(g.t.choose(g.h.world, kRed, 0), Status::kOutOfWorkspace);
}

TEST(GraspTarget, ACandidateKeepsItsIdentityWhenPerceptionReordersThem) {
  Fixture f;
  f.h.add_candidate(kColourRed, 0.0, Verdict::kPassed);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kPassed);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 1), Status::kOk);  // the second: at a quarter turn
  // The next frame offers them the other way round, each a millimetre off.
  auto& r = f.h.ring(kColourRed);
  std::swap(r.candidates[0], r.candidates[1]);
  r.candidates[0].point += Vec3(0.001, 0.0, 0.0);
  r.candidates[1].point += Vec3(0.0, 0.001, 0.0);
  ASSERT_EQ(f.h.see(), Status::kOk);
  const GraspCandidate* m = f.t.associate(f.h.world, kRed).matched;
  ASSERT_NE(m, nullptr);
  EXPECT_NEAR(f.angle_of(m->point), kPi / 2, 0.05);
}

TEST(GraspTarget, ArrivingAboveARefusedTargetReaimsAtAPassedOneAndWithoutOneIsOutOfReach) {
  Fixture f;
  f.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kUnchecked);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  const Vec3 grasp0 = f.plan.grasp_goal(f.t.point(f.h.world, kRed));
  f.t.take(f.h.world, kRed, grasp0);
  Vec3 grasp, pre;
  EXPECT_EQ(f.t.on_arrival(f.h.world, kRed, grasp, pre).answer, GraspTarget::Answer::kKeep) << "nothing against it: descend";
  // A later percept: the check refuses the target's pose and passes the other.
  f.h.ring(kColourRed).candidates[0].verdict = Verdict::kRefused;
  f.h.ring(kColourRed).candidates[1].verdict = Verdict::kPassed;
  ASSERT_EQ(f.h.see(), Status::kOk);
  f.t.note_verdicts(f.h.world, kRed);
  EXPECT_TRUE(f.t.refused());
  // A refusal is remembered whatever later views say.
  f.h.ring(kColourRed).candidates[0].verdict = Verdict::kUnchecked;
  ASSERT_EQ(f.h.see(), Status::kOk);
  const GraspTarget::Update u = f.t.on_arrival(f.h.world, kRed, grasp, pre);
  EXPECT_EQ(u.answer, GraspTarget::Answer::kReaim);
  EXPECT_EQ(u.reason, GraspTarget::Reason::kRefusedHere);
  EXPECT_NEAR(f.angle_of(grasp), kPi / 2, 1e-9);
  EXPECT_GE(pre.z(), grasp.z() + f.h.cfg.settings.motion.pregrasp_height - 1e-12);

  // Nothing passed: out of reach.
  Fixture g;
  g.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  ASSERT_EQ(g.h.see(), Status::kOk);
  ASSERT_EQ(g.t.choose(g.h.world, kRed, 0), Status::kOk);
  g.t.take(g.h.world, kRed, g.plan.grasp_goal(g.t.point(g.h.world, kRed)));
  g.h.ring(kColourRed).candidates[0].verdict = Verdict::kRefused;
  ASSERT_EQ(g.h.see(), Status::kOk);
  EXPECT_EQ(g.t.on_arrival(g.h.world, kRed, grasp, pre).answer, GraspTarget::Answer::kOutOfReach);
}

TEST(GraspTarget, ARefusalOfAnotherPoseAtTheSamePointIsNoVerdictOnTheTarget) {
  Fixture f;
  f.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  const Vec3 target = f.t.point(f.h.world, kRed);
  f.t.take(f.h.world, kRed, f.plan.grasp_goal(target));
  // A part fit 3 cm off in x and y: one of its candidates lands on the target's point, at a right
  // angle around that fit; the check refuses it.
  auto& r = f.h.ring(kColourRed);
  r.centre += Vec3(0.03, -0.03, 0.0);
  r.candidate_count = 0;
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kRefused);
  ASSERT_LT(std::hypot(r.candidates[0].point.x() - target.x(), r.candidates[0].point.y() - target.y()), GraspTarget::kSamePoint);
  ASSERT_EQ(f.h.see(), Status::kOk);
  f.t.note_verdicts(f.h.world, kRed);
  EXPECT_FALSE(f.t.refused());
}

TEST(GraspTarget, AMovedRingIsFollowedUnlessTheHandIsCloseAboveOrTheViewIsPartial) {
  Fixture f;
  f.h.add_candidate(kColourRed, kPi, Verdict::kPassed);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  const Vec3 grasp0 = f.plan.grasp_goal(f.t.point(f.h.world, kRed));
  const Vec3 pre0 = f.plan.pregrasp_goal(f.h.world, grasp0);
  f.t.take(f.h.world, kRed, grasp0);
  // The ring moved 4 cm.
  auto& r = f.h.ring(kColourRed);
  r.centre += Vec3(0.0, 0.04, 0.0);
  r.candidates[0].point += Vec3(0.0, 0.04, 0.0);
  ASSERT_EQ(f.h.see(), Status::kOk);
  Vec3 grasp, pre;
  const Vec3 far_hand(0.40, 0.0, 0.30);
  EXPECT_EQ(f.t.follow(f.h.world, kRed, far_hand, pre0, grasp, pre).answer, GraspTarget::Answer::kRetarget);
  EXPECT_NEAR(grasp.y() - grasp0.y(), 0.04, 1e-12);
  EXPECT_EQ(f.t.follow(f.h.world, kRed, grasp0 + Vec3(0, 0, 0.02), pre0, grasp, pre).reason, GraspTarget::Reason::kCloseAbove);
  r.partial = true;
  ASSERT_EQ(f.h.see(), Status::kOk);
  EXPECT_EQ(f.t.follow(f.h.world, kRed, far_hand, pre0, grasp, pre).reason, GraspTarget::Reason::kPartView);
}

TEST(GraspTarget, ATargetTheCheckPassedAndThenLeftUncheckedIsDescendedOntoButOneNeverPassedIsNot) {
  // The check stops after want_reachable passed, so a later frame may leave the target unchecked
  // while it passes others: no verdict on the target, which it passed when it was taken.
  Fixture f;
  f.h.add_candidate(kColourRed, 0.0, Verdict::kPassed, 1.0);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kUnchecked);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  f.t.take(f.h.world, kRed, f.plan.grasp_goal(f.t.point(f.h.world, kRed)));
  EXPECT_TRUE(f.t.passed());
  auto& r = f.h.ring(kColourRed);
  r.candidates[0].verdict = Verdict::kUnchecked;
  r.candidates[1].verdict = Verdict::kPassed;
  ASSERT_EQ(f.h.see(), Status::kOk);
  Vec3 grasp, pre;
  const GraspTarget::Update u = f.t.on_arrival(f.h.world, kRed, grasp, pre);
  EXPECT_EQ(u.answer, GraspTarget::Answer::kKeep);
  EXPECT_EQ(u.reason, GraspTarget::Reason::kGrasp);

  // The same frames, but the target was never passed (taken while nothing was checked).
  Fixture g;
  g.h.add_candidate(kColourRed, 0.0, Verdict::kUnchecked);
  g.h.add_candidate(kColourRed, kPi / 2, Verdict::kUnchecked);
  ASSERT_EQ(g.h.see(), Status::kOk);
  ASSERT_EQ(g.t.choose(g.h.world, kRed, 0), Status::kOk);
  g.t.take(g.h.world, kRed, g.plan.grasp_goal(g.t.point(g.h.world, kRed)));
  EXPECT_FALSE(g.t.passed());
  g.h.ring(kColourRed).candidates[1].verdict = Verdict::kPassed;
  ASSERT_EQ(g.h.see(), Status::kOk);
  const GraspTarget::Update v = g.t.on_arrival(g.h.world, kRed, grasp, pre);
  EXPECT_EQ(v.answer, GraspTarget::Answer::kReaim);
  EXPECT_EQ(v.reason, GraspTarget::Reason::kNotPassed);
  EXPECT_NEAR(g.angle_of(grasp), kPi / 2, 1e-9);

  // A refusal since take() still wins over an earlier pass.
  r.candidates[0].verdict = Verdict::kRefused;
  ASSERT_EQ(f.h.see(), Status::kOk);
  f.t.note_verdicts(f.h.world, kRed);
  r.candidates[0].verdict = Verdict::kUnchecked;
  ASSERT_EQ(f.h.see(), Status::kOk);
  EXPECT_EQ(f.t.on_arrival(f.h.world, kRed, grasp, pre).reason, GraspTarget::Reason::kRefusedHere);
}

TEST(GraspTarget, VerdictsThatFlipWithEveryArrivalEndInAnUnsteadyStopAfterMaxReaims) {
  // Two candidates; on each arrival the check refuses the one the hand is above and passes the
  // other (as when the hand hides part of the ring or of its neighbour).
  Fixture f;
  const int max_reaims = f.h.cfg.settings.motion.max_reaims;
  ASSERT_GE(max_reaims, 1);
  f.h.add_candidate(kColourRed, 0.0, Verdict::kPassed);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kPassed);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 0), Status::kOk);
  f.t.take(f.h.world, kRed, f.plan.grasp_goal(f.t.point(f.h.world, kRed)));
  auto& r = f.h.ring(kColourRed);
  Vec3 grasp, pre;
  for (int k = 0; k <= max_reaims; ++k) {
    const int here = std::abs(f.angle_of(f.t.target())) < 0.1 ? 0 : 1;
    r.candidates[here].verdict = Verdict::kRefused;
    r.candidates[1 - here].verdict = Verdict::kPassed;
    ASSERT_EQ(f.h.see(), Status::kOk);
    const GraspTarget::Update u = f.t.on_arrival(f.h.world, kRed, grasp, pre);
    if (k < max_reaims) {
      ASSERT_EQ(u.answer, GraspTarget::Answer::kReaim) << "arrival " << k;
      f.t.take(f.h.world, kRed, grasp);
      EXPECT_EQ(f.t.reaims(), k + 1);
    } else {
      EXPECT_EQ(u.answer, GraspTarget::Answer::kUnsteady);
      EXPECT_EQ(u.reason, GraspTarget::Reason::kReaimLimit);
    }
  }
  // A new grasp counts afresh.
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 1), Status::kOk);
  EXPECT_EQ(f.t.reaims(), 0);
}

TEST(GraspTarget, AnApproachKeepsATargetTheCheckPassedThatALaterCheckLeftUnchecked) {
  // The ring has not moved; a later check passes others first and leaves the target unchecked
  // (a neighbour hidden, then seen again): no verdict, so the approach keeps it. Had the check
  // refused it, the approach goes over to the first passed one.
  Fixture f;
  f.h.add_candidate(kColourRed, 0.0, Verdict::kPassed, 1.0);
  f.h.add_candidate(kColourRed, kPi / 2, Verdict::kPassed, 2.0);
  ASSERT_EQ(f.h.see(), Status::kOk);
  ASSERT_EQ(f.t.choose(f.h.world, kRed, 1), Status::kOk);  // the one at a quarter turn
  const Vec3 grasp0 = f.plan.grasp_goal(f.t.point(f.h.world, kRed));
  const Vec3 pre0 = f.plan.pregrasp_goal(f.h.world, grasp0);
  f.t.take(f.h.world, kRed, grasp0);
  auto& r = f.h.ring(kColourRed);
  r.candidates[1].verdict = Verdict::kUnchecked;
  ASSERT_EQ(f.h.see(), Status::kOk);
  Vec3 grasp, pre;
  const Vec3 far_hand(0.40, 0.0, 0.30);
  EXPECT_EQ(f.t.follow(f.h.world, kRed, far_hand, pre0, grasp, pre).answer, GraspTarget::Answer::kKeep);
  EXPECT_NEAR(f.angle_of(f.t.point(f.h.world, kRed)), kPi / 2, 1e-9);
  r.candidates[1].verdict = Verdict::kRefused;
  ASSERT_EQ(f.h.see(), Status::kOk);
  const GraspTarget::Update u = f.t.follow(f.h.world, kRed, far_hand, pre0, grasp, pre);
  EXPECT_EQ(u.answer, GraspTarget::Answer::kRetarget);
  EXPECT_EQ(u.reason, GraspTarget::Reason::kMovedToPassed);
  EXPECT_NEAR(f.angle_of(grasp), 0.0, 1e-9);
}
