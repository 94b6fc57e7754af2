// The texts of a run's stops (harness/src/stop_reason.hpp) and the colour-to-ring lookups
// (harness/src/ring_lookup.hpp). Reports and Monte Carlo summaries hold these texts: each is
// written out here in full, as the loop wrote it before it had a function of its own.
#include <gtest/gtest.h>

#include "ring_lookup.hpp"
#include "stop_reason.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

StopFacts facts() {
  StopFacts f;
  f.time_ns = 12345 * core::kNsPerMs;
  f.action = "MoveAndGrasp";
  f.ring = "blue ring";
  f.attempts = 4;
  f.unseen_wait_ns = 1000 * core::kNsPerMs;
  f.stall_timeout_ns = 20 * core::kNsPerS;
  return f;
}

TEST(StopReason, EachSafeStopSaysWhatItIsAbout) {
  StopFacts f = facts();
  EXPECT_EQ(stop_reason(core::Status::kGraspAttemptsExhausted, f),
            "safe stop: the blue ring cannot be grasped after 4 attempts (the ontology's maximum), at t = 12.345 s");
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check), at t = 12.345 s");
  f.near = StopFacts::NearPeg::kAround;
  f.near_peg = "the green peg";
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies around the green "
            "peg: no top-down grasp clears that peg), at t = 12.345 s");
  f.near = StopFacts::NearPeg::kBeside;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies beside the green "
            "peg: the hand, closing across the tube, cannot come down without meeting that peg), at t = 12.345 s");
  StopFacts o = facts();
  o.over_ring = "red ring";
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, o),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies on the red "
            "ring: no finger comes down beside its tube without meeting that ring), at t = 12.345 s");
  o.on_top = false;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, o),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies under the red "
            "ring: no finger comes down beside its tube without meeting that ring), at t = 12.345 s");
  // Tangled with another ring: that, whatever else is near (a peg beside it).
  StopFacts t = facts();
  t.near = StopFacts::NearPeg::kBeside;
  t.near_peg = "green peg";
  t.tangled_ring = "red ring";
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, t),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it is tangled with the "
            "red ring, neither on top: lifting it would drag that ring along), at t = 12.345 s");
  // A task with a push: its pushes used up, or none that could begin.
  StopFacts p = facts();
  p.can_push = true;
  p.pushes = p.max_pushes = 2;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, p),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check), pushed 2 times (the "
            "ontology's maximum), at t = 12.345 s");
  p.pushes = 1;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, p),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check), and no push clears it (the "
            "hand would meet a peg, or the ring another peg or ring, whichever way), at t = 12.345 s");
  EXPECT_EQ(stop_reason(core::Status::kRingNotFound, f),
            "safe stop: the blue ring was not seen for 1 s at each of three places when the rules wanted it (ring_not_found; is it "
            "in the camera's view?), at t = 12.345 s during MoveAndGrasp");
  f.object_at_edge = true;
  EXPECT_EQ(stop_reason(core::Status::kRingNotFound, f),
            "safe stop: the blue ring was not seen for 1 s at each of three places when the rules wanted it (ring_not_found; the "
            "last frame had an object cut by the image border, which perception does not report), at t = 12.345 s during MoveAndGrasp");
  EXPECT_EQ(stop_reason(core::Status::kPegNotFound, f),
            "safe stop: a peg was not seen after looking from the side, and no ring is picked up before every peg was "
            "(peg_not_found), at t = 12.345 s during MoveAndGrasp");
  f.missing_peg = "the red peg";
  EXPECT_EQ(stop_reason(core::Status::kPegNotFound, f),
            "safe stop: the red peg was not seen after looking from the side, and no ring is picked up before every peg was "
            "(peg_not_found), at t = 12.345 s during MoveAndGrasp");
  EXPECT_EQ(stop_reason(core::Status::kNoProgress, f),
            "safe stop: no action began for 20 s (no_progress), at t = 12.345 s during MoveAndGrasp");
  f.max_reaims = 4;
  EXPECT_EQ(stop_reason(core::Status::kGraspTargetUnsteady, f),
            "safe stop: the blue ring was not grasped: the hand re-aimed 4 times above it without descending, the reachability "
            "check's verdicts on its grasp candidates changing as it moved (grasp_target_unsteady), at t = 12.345 s");
  EXPECT_EQ(stop_reason(core::Status::kPlacementUnseen, f),
            "safe stop: every ring was let go over its peg but not every one was seen there within 1 s at the start location and "
            "at two places aside (placement_unseen), at t = 12.345 s");
}

TEST(StopReason, ATiltedRingSaysHowFarItLeans) {
  // Monte Carlo seed 24122049, episode 419: the blue ring, dropped, came to rest leaning 59 degrees
  // against the green peg; no top-down candidate passed.
  StopFacts f = facts();
  f.tilt_deg = 58.6;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies tilted 59 "
            "degrees), at t = 12.345 s");
  f.near = StopFacts::NearPeg::kBeside;
  f.near_peg = "the green peg";
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f),
            "safe stop: the blue ring is out of reach (no grasp candidate passed the reachability check) (it lies tilted 59 "
            "degrees beside the green peg: the hand, closing across the tube, cannot come down without meeting that peg), at t = "
            "12.345 s");
  // Below kNamedTilt the fit's wander is no tilt to speak of.
  f.tilt_deg = 9.9;
  EXPECT_EQ(stop_reason(core::Status::kRingOutOfReach, f).find("tilted"), std::string::npos);
}

TEST(StopReason, APegIsAroundARingWhenItsAxisPassesThroughTheHole) {
  const core::Vec3 c(0.5, 0.0, 0.03);
  const double major = 0.03;
  // Flat: the plan distance decides.
  EXPECT_TRUE(peg_through_hole(c, core::Vec3::UnitZ(), core::Vec3(0.5 + 0.029, 0.0, 0.1), major));
  EXPECT_FALSE(peg_through_hole(c, core::Vec3::UnitZ(), core::Vec3(0.5 + 0.031, 0.0, 0.1), major));
  // Tilted by a about the y axis: the plane z = c.z - tan(a) (x - c.x); a peg at plan distance d
  // along x meets it d / cos(a) from the centre. At 60 degrees, d = 0.014 is 0.028 off (through
  // the hole), d = 0.016 is 0.032 (outside), though both are well within `major` in plan view.
  const double a = 60.0 * 3.141592653589793 / 180.0;
  const core::Vec3 n(std::sin(a), 0.0, std::cos(a));
  EXPECT_TRUE(peg_through_hole(c, n, core::Vec3(0.5 + 0.014, 0.0, 0.1), major));
  EXPECT_FALSE(peg_through_hole(c, n, core::Vec3(0.5 + 0.016, 0.0, 0.1), major));
  // Across the tilt the plane is level: the plan distance again.
  EXPECT_TRUE(peg_through_hole(c, n, core::Vec3(0.5, 0.029, 0.1), major));
  EXPECT_FALSE(peg_through_hole(c, n, core::Vec3(0.5, 0.031, 0.1), major));
  // On edge: never.
  EXPECT_FALSE(peg_through_hole(c, core::Vec3::UnitX(), core::Vec3(0.5, 0.0, 0.1), major));
}

TEST(StopReason, AnyOtherSafeStopNamesItsStatusAndAction) {
  EXPECT_EQ(stop_reason(core::Status::kOutOfWorkspace, facts()),
            std::string("safe stop: ") + core::status_name(core::Status::kOutOfWorkspace) + " at t = 12.345 s during MoveAndGrasp");
}

TEST(StopReason, TheHarnessStopsSayWhy) {
  EXPECT_EQ(stale_percept_reason(3102 * core::kNsPerMs), "no fresh percept for 2 s (t = 3.102 s)");
  EXPECT_EQ(arm_stop_reason(robot::IkStatus::kSegmentBlocked, "", 5 * core::kNsPerS, "CarryAndLeave", core::MotionPhase::kDmp),
            std::string("the arm cannot follow the set-point (IK: only far configurations) at t = 5 s during CarryAndLeave ") +
                core::phase_name(core::MotionPhase::kDmp));
  EXPECT_EQ(arm_stop_reason(robot::IkStatus::kObstructed, "panda_hand against peg/red", 5 * core::kNsPerS, "CarryAndLeave",
                            core::MotionPhase::kDmp),
            std::string("the arm cannot follow the set-point (IK: ") + robot::ik_status_name(robot::IkStatus::kObstructed) +
                ", panda_hand against peg/red) at t = 5 s during CarryAndLeave " + core::phase_name(core::MotionPhase::kDmp));
}

TEST(RingLookup, AColourFindsItsTaskRingAndItsPlantRing) {
  core::TaskSettings task;
  task.ring_count = 3;
  task.ring_colour[0] = core::kColourGreen;
  task.ring_colour[1] = core::kColourRed;
  task.ring_colour[2] = core::kColourBlue;
  EXPECT_EQ(task_ring_of_colour(task, core::kColourRed), 1);
  EXPECT_EQ(task_ring_of_colour(task, core::kColourBlue), 2);
  EXPECT_EQ(task_ring_of_colour(task, core::kColourYellow), -1);  // ring_colour[3] is yellow, beyond ring_count
  std::vector<scene::Ring> rings(2);
  rings[0].colour = scene::Colour::kBlue;
  rings[1].colour = scene::Colour::kRed;
  EXPECT_EQ(plant_ring_of_colour(rings, core::kColourRed), 1);
  EXPECT_EQ(plant_ring_of_colour(rings, core::kColourGreen), -1);
}

}  // namespace
