// The robot-side grasp check (grasp_checker.hpp): a ring beside a tall peg, where the Panda
// hand's palm meets the peg at every radial heading, is reached with the closing axis turned
// past the peg, and a ring lying beside a peg has a grasp on every side of it; each candidate
// passed is checked against an independent collision query of the pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "surgauto/core/pose.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/grasp_checker.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/scene/board.hpp"

namespace {

using namespace surgauto;
constexpr double kPi = 3.141592653589793;

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

constexpr double kMajor = 0.03, kMinor = 0.006;

// A board: the red ring `gap` m (centre to axis) beside a 10 cm blue peg (none: no blue peg),
// its own red peg far off to the left; the green peg in front.
scene::Board board_beside(double gap, bool blue_peg = true) {
  scene::Board b;
  b.pegs.push_back({scene::Colour::kRed, Eigen::Vector3d(0.45, 0.25, 0.0), 0.006, 0.08, ""});
  b.pegs.push_back({scene::Colour::kGreen, Eigen::Vector3d(0.62, -0.22, 0.0), 0.006, 0.08, ""});
  if (blue_peg) b.pegs.push_back({scene::Colour::kBlue, Eigen::Vector3d(0.55, 0.0, 0.0), 0.006, 0.10, ""});
  scene::Ring r;
  r.colour = scene::Colour::kRed;
  r.centre = Eigen::Vector3d(0.55, gap, kMinor);
  r.major_radius = kMajor;
  r.minor_radius = kMinor;
  b.rings.push_back(r);
  return b;
}

// The percept of that board: pegs calibrated, the red ring with 8 candidates around it, each
// with its radial heading (the closing axis along the ring's radius), as perception offers them.
core::Percept percept_of(const scene::Board& b) {
  core::Percept p;
  for (const auto& g : b.pegs) {
    auto& s = p.pegs[static_cast<std::size_t>(g.colour)];
    s.found = true;
    s.colour = static_cast<int32_t>(g.colour);
    s.top = g.base + Eigen::Vector3d(0, 0, g.height);
  }
  const scene::Ring& ring = b.rings[0];
  core::RingPercept& r = p.rings[core::kColourRed];
  r.found = true;
  r.colour = core::kColourRed;
  r.centre = ring.centre;
  r.candidate_count = 8;
  for (int k = 0; k < 8; ++k) {
    const double th = 2 * kPi * k / 8;
    core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    c.point = ring.centre + kMajor * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    const Eigen::Vector3d radial = c.point - ring.centre;
    c.heading = std::atan2(-radial.x(), radial.y());
  }
  r.grasp = r.candidates[0].point;
  return p;
}

double wrap(double a) {
  a = std::remainder(a, 2 * kPi);
  return a <= -kPi ? a + 2 * kPi : a;
}
// How far a heading is from the candidate's radial heading (either of the two equivalent ones).
double off_radial(const core::GraspCandidate& c, const Eigen::Vector3d& centre) {
  const Eigen::Vector3d radial = c.point - centre;
  const double h = std::atan2(-radial.x(), radial.y());
  return std::fmin(std::abs(wrap(c.heading - h)), std::abs(wrap(c.heading - h - kPi)));
}

int reachable_count(const core::Percept& p) {
  int n = 0;
  const core::RingPercept& r = p.rings[core::kColourRed];
  for (int k = 0; k < r.candidate_count; ++k) n += r.candidates[static_cast<std::size_t>(k)].passed() ? 1 : 0;
  return n;
}

// Independently of the checker: the hand at the grasp pose of every candidate it passed, with
// the heading it passed with, keeps clear of the board (IK to the pose with no obstacles, then the
// collision world of the board, fingers open).
void expect_reachable_ones_free(const scene::Board& b, const core::Percept& p, const std::string& what) {
  static const robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  robot::CollisionWorld world(model, robot::load_skip_list(robot::default_skip_list_path(), &model));
  world.set_board(b);
  const robot::CollisionWorld empty(model, {});
  robot::IkOptions io;
  io.clearance = -1.0;  // the kinematics only
  const robot::IkSolver ik(empty, io);
  const robot::GraspCheckOptions d;
  const core::RingPercept& r = p.rings[core::kColourRed];
  for (int k = 0; k < r.candidate_count; ++k) {
    const core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    if (!c.passed()) continue;
    robot::IkRequest req;
    req.target = Eigen::Isometry3d::Identity();
    req.target.linear() = core::tool_down(c.heading).toRotationMatrix();
    req.target.translation() = Eigen::Vector3d(c.point.x(), c.point.y(), d.min_grasp_height);
    req.mode = robot::IkTarget::kPose;
    req.q_current = kReady;
    req.finger = d.finger;
    const robot::IkResult q = ik.solve(req);
    ASSERT_GE(static_cast<int>(q.status), 0) << what << ", candidate " << k;
    const robot::CollisionReport rep = world.check(q.q, d.finger);
    EXPECT_TRUE(rep.free) << what << ", candidate " << k << ": " << (rep.body_a >= 0 ? world.body_name(rep.body_a) : "");
  }
}

TEST(GraspCheck, ARingBesideATallPegIsReachedWithTheClosingAxisTurnedPastThePeg) {
  // 5.3 cm centre to axis: the ring lies beside the peg (beyond R + r + peg radius, 4.2 cm), and
  // at every radial heading the hand's palm (its capsule 4 cm thick, 5 cm to either side of the
  // TCP along the closing axis, 2.3 cm above the TCP at its lowest) comes within the clearance of
  // the peg, whose top is 10 cm up.
  const scene::Board b = board_beside(0.053);
  robot::GraspCheckOptions radial_only;
  radial_only.oblique_heading = 0.0;
  core::Percept p0 = percept_of(b);
  robot::GraspChecker radial(b, kReady, radial_only);
  radial.check(p0);
  EXPECT_EQ(reachable_count(p0), 0) << "no radial heading clears the peg";

  core::Percept p1 = percept_of(b);
  robot::GraspChecker turned(b, kReady);
  turned.check(p1);
  ASSERT_GE(reachable_count(p1), 1) << "a turned heading clears it";
  const core::RingPercept& r = p1.rings[core::kColourRed];
  for (int k = 0; k < r.candidate_count; ++k) {
    const core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    if (c.passed()) {
      EXPECT_NEAR(off_radial(c, r.centre), robot::GraspCheckOptions{}.oblique_heading, 1e-9) << "candidate " << k << ": passed only turned";
    }
  }
  expect_reachable_ones_free(b, p1, "5.3 cm beside a 10 cm peg");
}

TEST(GraspCheck, AFreeRingIsReachedRadiallyAsBefore) {
  // Far from every peg (the nearest 23 cm off): the radial headings pass, and no candidate is turned.
  const scene::Board b = board_beside(0.0, false);
  core::Percept p = percept_of(b);
  robot::GraspChecker checker(b, kReady);
  checker.check(p);
  const core::RingPercept& r = p.rings[core::kColourRed];
  ASSERT_GE(reachable_count(p), 1);
  for (int k = 0; k < r.candidate_count; ++k) {
    const core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(k)];
    EXPECT_TRUE(c.passed() || !c.checked()) << "candidate " << k;
    if (c.passed()) {
      EXPECT_NEAR(off_radial(c, r.centre), 0.0, 1e-9) << "candidate " << k;
    }
  }
}

TEST(GraspCheck, CandidatesTurnedRoundAnUnmovedRingAreCheckedNotLeftWithoutAVerdict) {
  // Monte Carlo seed 24122049, episode 419: a ring leaning 59 degrees against a peg had every
  // candidate refused; as its fit settled the candidates turned round it by 12-13 degrees, its
  // centre within reuse_distance, and the answers were reused for those each matched. Two matched
  // none and were left unchecked, which the core takes for not judged when none passed: it grasped
  // one, and a pad met the peg. Here the ring is checked, then seen again with its candidates
  // turned 22.5 degrees (halfway between the answers' angles): each gets a verdict.
  const scene::Board b = board_beside(0.0, false);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  robot::GraspChecker checker(b, kReady, o);
  core::Percept p = percept_of(b);
  checker.check(p);
  const core::RingPercept& r = p.rings[core::kColourRed];
  for (int k = 0; k < r.candidate_count; ++k) ASSERT_TRUE(r.candidates[static_cast<std::size_t>(k)].checked()) << "candidate " << k;
  core::Percept turned = percept_of(b);
  core::RingPercept& t = turned.rings[core::kColourRed];
  for (int k = 0; k < t.candidate_count; ++k) {
    const double th = 2 * kPi * k / 8 + kPi / 8;
    core::GraspCandidate& c = t.candidates[static_cast<std::size_t>(k)];
    c.point = t.centre + kMajor * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    const Eigen::Vector3d radial = c.point - t.centre;
    c.heading = std::atan2(-radial.x(), radial.y());
  }
  checker.check(turned);
  for (int k = 0; k < t.candidate_count; ++k) EXPECT_TRUE(t.candidates[static_cast<std::size_t>(k)].checked()) << "candidate " << k;
  // Seen again as first checked, the answers are reused (nothing to check afresh).
  const int64_t before = checker.ik_checks();
  core::Percept again = turned;
  for (auto& c : again.rings[core::kColourRed].candidates) c.verdict = core::Verdict{};
  checker.check(again);
  EXPECT_EQ(checker.ik_checks(), before);
  for (int k = 0; k < t.candidate_count; ++k)
    EXPECT_EQ(again.rings[core::kColourRed].candidates[static_cast<std::size_t>(k)].passed(), t.candidates[static_cast<std::size_t>(k)].passed());
}

TEST(GraspCheck, ARingLyingBesideAPegHasAGraspOnEverySideOfIt) {
  // The map of how close is too close: a ring lying beside a 6 or a 10 cm peg, its tube 3 mm to
  // 2 cm off the peg (centre to axis 4.5-6 cm; touching is 4.2), in 8 directions around it. The
  // radial headings alone leave some of these with none (the palm meets the peg); with the turned
  // ones every place keeps at least two of the 8 candidates (measured over 16 directions and gaps
  // of 2.5 mm: 2 from 4.5 cm, 4 from 5.5 cm; none at 4.25 cm, the tube 0.5 mm off the peg).
  int radial_none = 0;
  for (const double height : {0.06, 0.10})
    for (const double gap : {0.045, 0.05, 0.06})
      for (int k = 0; k < 8; ++k) {
        const double dir = 2 * kPi * k / 8 + kPi / 8 * (k % 2);
        scene::Board b = board_beside(0.0);
        b.pegs[2].height = height;
        b.rings[0].centre = b.pegs[2].base + Eigen::Vector3d(gap * std::cos(dir), gap * std::sin(dir), kMinor);
        const std::string what = "ring " + std::to_string(gap) + " m beside a " + std::to_string(height) +
                                 " m peg, direction " + std::to_string(dir) + " rad";
        robot::GraspCheckOptions o;
        o.want_reachable = 8;  // every candidate checked
        core::Percept p = percept_of(b);
        robot::GraspChecker checker(b, kReady, o);
        checker.check(p);
        EXPECT_GE(reachable_count(p), 2) << what;
        expect_reachable_ones_free(b, p, what);
        o.oblique_heading = 0.0;
        core::Percept p0 = percept_of(b);
        robot::GraspChecker radial(b, kReady, o);
        radial.check(p0);
        radial_none += reachable_count(p0) == 0 ? 1 : 0;
      }
  EXPECT_GT(radial_none, 0) << "the radial headings alone reach every one of these (the test would show nothing)";
  std::printf("places with no radial grasp: %d of 48\n", radial_none);
}

}  // namespace

namespace {

// A free red ring with a blue ring lying `gap` m beyond it (tube to tube) on its +x side.
scene::Board board_with_neighbour(double gap) {
  scene::Board b = board_beside(0.0, false);
  scene::Ring blue = b.rings[0];
  blue.colour = scene::Colour::kBlue;
  blue.centre.x() += 2 * (kMajor + kMinor) + gap;
  b.rings.push_back(blue);
  return b;
}

core::Percept percept_with_neighbour(const scene::Board& b) {
  core::Percept p = percept_of(b);
  core::RingPercept& blue = p.rings[core::kColourBlue];
  blue.found = true;
  blue.colour = core::kColourBlue;
  blue.centre = b.rings[1].centre;
  return p;
}

// Where the finger away from the red ring's centre ends up for candidate k (radial heading): the
// candidate point plus one finger's opening along the radius (the pad's inner face), by hand.
double outer_finger_x(const core::Percept& p, int k, double open_finger) {
  const core::RingPercept& r = p.rings[core::kColourRed];
  const Eigen::Vector3d radial = (r.candidates[static_cast<std::size_t>(k)].point - r.centre).normalized();
  return (r.candidates[static_cast<std::size_t>(k)].point + open_finger * radial).x();
}

}  // namespace

TEST(GraspCheck, NoFingerLandsOnANeighbouringRing) {
  // The blue ring 1 cm beyond the red one: the candidate facing it puts its outer finger (the
  // pad's inner face 2.25 cm past the tube's centre circle, by hand: x = 0.6025) over the blue
  // ring's tube (x 0.596 .. 0.608), so it is refused, at every heading tried; the one facing away
  // passes. With the neighbour check off, the facing candidate passes: the check is what refused it.
  const scene::Board b = board_with_neighbour(0.01);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;  // every candidate checked
  const double blue_inner = b.rings[1].centre.x() - kMajor - kMinor, blue_tube_out = b.rings[1].centre.x() - kMajor + kMinor;
  core::Percept p = percept_with_neighbour(b);
  ASSERT_GT(outer_finger_x(p, 0, o.open_finger), blue_inner);
  ASSERT_LT(outer_finger_x(p, 0, o.open_finger), blue_tube_out) << "the hand check: candidate 0's outer finger is over the tube";
  robot::GraspChecker checker(b, kReady, o);
  checker.check(p);
  const core::RingPercept& r = p.rings[core::kColourRed];
  EXPECT_TRUE(r.candidates[0].checked());
  EXPECT_FALSE(r.candidates[0].passed()) << "the candidate facing the blue ring";
  EXPECT_TRUE(r.candidates[4].passed()) << "the candidate facing away";

  o.neighbour_clearance = -1.0;
  core::Percept p_off = percept_with_neighbour(b);
  robot::GraspChecker unchecked(b, kReady, o);
  unchecked.check(p_off);
  EXPECT_TRUE(p_off.rings[core::kColourRed].candidates[0].passed()) << "without the neighbour check";

  // 8 cm apart (tube to tube) the fingers, 2.25 cm out plus the pad, are clear: nothing refused.
  const scene::Board far = board_with_neighbour(0.08);
  o.neighbour_clearance = robot::GraspCheckOptions{}.neighbour_clearance;
  core::Percept p_far = percept_with_neighbour(far);
  robot::GraspChecker far_checker(far, kReady, o);
  far_checker.check(p_far);
  EXPECT_EQ(reachable_count(p_far), 8);
}

TEST(GraspCheck, ANeighbourThatMovesAwayIsCheckedAgain) {
  // The answers are reused while the ring stays put, but not when a neighbour moved: candidate 0,
  // refused beside the blue ring, passes once the blue ring is 8 cm off.
  const scene::Board b = board_with_neighbour(0.01);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  robot::GraspChecker checker(b, kReady, o);
  core::Percept p = percept_with_neighbour(b);
  checker.check(p);
  ASSERT_FALSE(p.rings[core::kColourRed].candidates[0].passed());
  core::Percept moved = percept_with_neighbour(b);
  moved.rings[core::kColourBlue].centre.x() += 0.07;
  checker.check(moved);
  EXPECT_TRUE(moved.rings[core::kColourRed].candidates[0].passed());
  // And a blue ring carried above (its centre 10 cm up) is no neighbour.
  core::Percept lifted = percept_with_neighbour(b);
  lifted.rings[core::kColourBlue].centre.z() += 0.10;
  checker.check(lifted);
  EXPECT_TRUE(lifted.rings[core::kColourRed].candidates[0].passed());
}

TEST(GraspCheck, AnAnswerIsReusedOnlyForTheGraspPointItWasFoundFor) {
  // Found on physics (seed 24122030, episode 432): a ring dropped against a neighbour was checked
  // while it still rocked, its grasp point beside the neighbour 8 mm higher than where it came to
  // rest, 1 mm from the same centre; the fingertips there passed above the neighbour, and that
  // answer was reused for the lower point: a pad came down on the neighbour. Here candidate 0 of the
  // red ring, facing the blue ring 1 cm off, is first seen 2 cm up (the fingertips above the blue
  // ring's top and margin: passed), then at rest with the same centre: checked again, refused.
  const scene::Board b = board_with_neighbour(0.01);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  auto rocking = [&] {
    core::Percept p = percept_with_neighbour(b);
    p.rings[core::kColourRed].candidates[0].point.z() += 0.02;
    return p;
  };
  auto answers = [&](const robot::GraspCheckOptions& opt, bool& first, bool& at_rest) {
    robot::GraspChecker checker(b, kReady, opt);
    core::Percept p = rocking();
    checker.check(p);
    first = p.rings[core::kColourRed].candidates[0].passed();
    core::Percept settled = percept_with_neighbour(b);
    checker.check(settled);
    at_rest = settled.rings[core::kColourRed].candidates[0].passed();
  };
  bool first = false, at_rest = true;
  answers(o, first, at_rest);
  ASSERT_TRUE(first) << "2 cm up the fingertips stay above the blue ring";
  EXPECT_FALSE(at_rest) << "at rest the same grasp puts a pad on the blue ring";
  // Matched by the centre and the angle alone (what the cache did before), the stale pass stays.
  o.point_reuse_distance = 1.0;
  answers(o, first, at_rest);
  EXPECT_TRUE(at_rest);
}

TEST(GraspCheck, ARingLyingOnAnotherIsGraspedAboveIt) {
  // Found on physics (seed 24122030, episodes 178 and 486): a ring dropped onto another has no grasp
  // whose fingers stay off the ring beneath, and every candidate was refused. Here the red ring
  // lies on the blue one (its centre 3 r up, candidate 0 right over the blue ring's tube, whose top
  // is 2 r up). Its fingers' lowest point is 5 mm below the tool centre (the finger boxes of the
  // URDF end 0.1084 m below the flange, the TCP 0.1034: by hand), 1 mm above the blue ring's top:
  // raised by 2 mm they clear it by neighbour_top_clearance (3 mm) and still reach 3 mm below the
  // tube's centre (more than a third of r). So candidate 0 passes with its point 2 mm up; with no
  // raise allowed it is refused.
  scene::Board b = board_with_neighbour(-2 * kMinor);
  b.rings[0].centre.z() = 3 * kMinor;
  auto on_blue = [&] {
    core::Percept p = percept_with_neighbour(b);
    core::RingPercept& red = p.rings[core::kColourRed];
    red.centre.z() = 3 * kMinor;
    for (int k = 0; k < red.candidate_count; ++k) red.candidates[static_cast<std::size_t>(k)].point.z() = 3 * kMinor;
    return p;
  };
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  const double blue_top = 2 * kMinor;
  core::Percept p = on_blue();
  ASSERT_NEAR(p.rings[core::kColourRed].candidates[0].point.x(), b.rings[1].centre.x() - kMajor, 1e-12) << "over the blue tube";
  robot::GraspChecker checker(b, kReady, o);
  checker.check(p);
  const core::GraspCandidate& c0 = p.rings[core::kColourRed].candidates[0];
  ASSERT_TRUE(c0.passed());
  EXPECT_NEAR(c0.point.z(), 3 * kMinor + 0.002, 2e-4);
  EXPECT_GE(c0.point.z() - 0.005, blue_top + o.neighbour_top_clearance - 2e-4) << "the fingertips above the blue ring";
  EXPECT_LE(c0.point.z() - 0.005, 3 * kMinor - o.raised_grip_depth * kMinor) << "and still down the red tube";
  // The candidate facing away from the blue ring is not raised.
  EXPECT_TRUE(p.rings[core::kColourRed].candidates[4].passed());
  EXPECT_DOUBLE_EQ(p.rings[core::kColourRed].candidates[4].point.z(), 3 * kMinor);
  // Reused on the next frame, raised the same.
  core::Percept again = on_blue();
  checker.check(again);
  EXPECT_TRUE(again.rings[core::kColourRed].candidates[0].passed());
  EXPECT_DOUBLE_EQ(again.rings[core::kColourRed].candidates[0].point.z(), c0.point.z());
  // No raise: refused, as before.
  o.raised_grip_depth = -1.0;
  core::Percept flat = on_blue();
  robot::GraspChecker unraised(b, kReady, o);
  unraised.check(flat);
  EXPECT_FALSE(flat.rings[core::kColourRed].candidates[0].passed());
}

TEST(GraspCheck, ANeighbourTheArmHidesIsStillKeptClearOf) {
  // Candidate 0 of the red ring is refused beside the blue ring. A later frame does not find the
  // blue ring (the arm hides it) and finds the red one 4 mm off (so its candidates are checked
  // again): the blue ring is still where it was last found, and candidate 0 stays refused. A
  // checker that never found the blue ring passes it: the memory is what refuses it.
  const scene::Board b = board_with_neighbour(0.01);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  robot::GraspChecker checker(b, kReady, o);
  core::Percept p = percept_with_neighbour(b);
  checker.check(p);
  ASSERT_FALSE(p.rings[core::kColourRed].candidates[0].passed());
  auto hidden = [&] {
    core::Percept h = percept_with_neighbour(b);
    h.rings[core::kColourBlue] = core::RingPercept{};
    auto& r = h.rings[core::kColourRed];
    r.centre.y() += 0.004;
    for (int k = 0; k < r.candidate_count; ++k) r.candidates[static_cast<std::size_t>(k)].point.y() += 0.004;
    return h;
  };
  core::Percept later = hidden();
  checker.check(later);
  EXPECT_TRUE(later.rings[core::kColourRed].candidates[0].checked());
  EXPECT_FALSE(later.rings[core::kColourRed].candidates[0].passed()) << "the hidden blue ring is still beside it";
  robot::GraspChecker fresh(b, kReady, o);
  core::Percept never = hidden();
  fresh.check(never);
  EXPECT_TRUE(never.rings[core::kColourRed].candidates[0].passed()) << "no blue ring ever found";
}

TEST(GraspCheck, ANeighboursPartFitDoesNotMoveItWhereItWasSeenWhole) {
  // Found on physics (seed 24122030, episode 64): the arm hid most of the red ring, the fit of what
  // it left in view put the red ring 6 cm off, on the green one, and every grasp of the green ring
  // was refused. Here the blue ring, seen whole 8 cm beyond the red one, is then fitted in part 1 cm
  // beyond it (and the red ring 4 mm off, so its candidates are checked again): the blue ring stays
  // where it was seen whole, and candidate 0 still passes. A checker that never saw it whole takes
  // the part fit, and refuses candidate 0.
  const scene::Board far = board_with_neighbour(0.08), near = board_with_neighbour(0.01);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  auto part_fit = [&] {
    core::Percept p = percept_with_neighbour(near);
    p.rings[core::kColourBlue].partial = true;
    auto& r = p.rings[core::kColourRed];
    r.centre.y() += 0.004;
    for (int k = 0; k < r.candidate_count; ++k) r.candidates[static_cast<std::size_t>(k)].point.y() += 0.004;
    return p;
  };
  robot::GraspChecker checker(far, kReady, o);
  core::Percept whole = percept_with_neighbour(far);
  checker.check(whole);
  ASSERT_TRUE(whole.rings[core::kColourRed].candidates[0].passed());
  core::Percept later = part_fit();
  checker.check(later);
  EXPECT_TRUE(later.rings[core::kColourRed].candidates[0].checked());
  EXPECT_TRUE(later.rings[core::kColourRed].candidates[0].passed()) << "the blue ring is where it was seen whole";
  robot::GraspChecker fresh(far, kReady, o);
  core::Percept only_part = part_fit();
  fresh.check(only_part);
  EXPECT_FALSE(only_part.rings[core::kColourRed].candidates[0].passed()) << "never seen whole: the part fit is all there is";
}

TEST(GraspCheck, NoPadComesDownOnTheCrestOfTheRingsOwnTube) {
  // A small ring with a thick tube (R 2.62 cm, r 7.1 mm: Monte Carlo seed 24122026, episode 371)
  // beside the tall peg, where only turned headings clear it. Turned 30 degrees, the pad inside
  // the ring reaches 2.3-2.6 cm from its centre (the box 2 cm wide, its inner face 2.25 cm from the
  // tool centre: by hand), past the middle of the tube (R - r / 2 = 2.27 cm), so the check refuses
  // it; with that check off the same headings pass. (A 3 cm ring with a 6 mm tube keeps its turned
  // grasps: ARingBesideATallPegIsReachedWithTheClosingAxisTurnedPastThePeg.)
  const double major = 0.0262, minor = 0.0071;
  scene::Board b = board_beside(0.050);
  b.rings[0].major_radius = major;
  b.rings[0].minor_radius = minor;
  b.rings[0].centre.z() = minor;
  auto small_percept = [&] {
    core::Percept p = percept_of(b);
    core::RingPercept& r = p.rings[core::kColourRed];
    for (int k = 0; k < r.candidate_count; ++k) {
      const double th = 2 * kPi * k / 8;
      r.candidates[static_cast<std::size_t>(k)].point = r.centre + major * Eigen::Vector3d(std::cos(th), std::sin(th), 0);
    }
    return p;
  };
  robot::GraspCheckOptions off;
  off.own_tube_overlap = -1.0;
  off.want_reachable = 8;
  core::Percept p_off = small_percept();
  robot::GraspChecker unchecked(b, kReady, off);
  unchecked.check(p_off);
  int turned_off = 0;
  for (int k = 0; k < 8; ++k) {
    const core::GraspCandidate& c = p_off.rings[core::kColourRed].candidates[static_cast<std::size_t>(k)];
    if (c.passed() && off_radial(c, b.rings[0].centre) > 0.1) ++turned_off;
  }
  ASSERT_GE(turned_off, 1) << "without the check a turned heading passes";

  robot::GraspCheckOptions on = off;
  on.own_tube_overlap = robot::GraspCheckOptions{}.own_tube_overlap;
  core::Percept p_on = small_percept();
  robot::GraspChecker checker(b, kReady, on);
  checker.check(p_on);
  for (int k = 0; k < 8; ++k) {
    const core::GraspCandidate& c = p_on.rings[core::kColourRed].candidates[static_cast<std::size_t>(k)];
    if (c.passed()) {
      EXPECT_LT(off_radial(c, b.rings[0].centre), 1e-9) << "candidate " << k << " passed turned";
    }
  }
}

TEST(GraspCheck, RingsTangledWithNeitherOnTopAreNotGrasped) {
  // Found on physics (seed 24122031, episode 218): two dropped rings came to rest across each other,
  // tilted 11-13 degrees, centres 3.8 cm apart at one height; lifting the green one dragged the red
  // one along and flipped it, a pad on it as the fingers closed. Here the blue ring's centre circle
  // crosses the red one's (centres 5.5 cm apart, R 3 cm: the tubes overlap by 5 mm plus both tube
  // radii) at the red one's height: every red candidate is refused and the check names the blue
  // ring. Without the tangle check the candidate facing away passes (its inner finger's centre
  // 6.25 cm from the blue centre, the blue tube's outer edge 3.6 cm): the check is what refused it.
  // With the blue centre 2 r higher it lies on the red ring, not tangled.
  const scene::Board b = board_with_neighbour(0.055 - 2 * (kMajor + kMinor));
  ASSERT_NEAR(b.rings[1].centre.x() - b.rings[0].centre.x(), 0.055, 1e-12);
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  core::Percept p = percept_with_neighbour(b);
  robot::GraspChecker checker(b, kReady, o);
  checker.check(p);
  EXPECT_EQ(reachable_count(p), 0);
  EXPECT_TRUE(p.rings[core::kColourRed].candidates[4].refused());
  EXPECT_EQ(checker.tangled_with(core::kColourRed), core::kColourBlue);

  o.tangle_height = -1.0;
  core::Percept off = percept_with_neighbour(b);
  robot::GraspChecker unchecked(b, kReady, o);
  unchecked.check(off);
  EXPECT_TRUE(off.rings[core::kColourRed].candidates[4].passed()) << "the candidate facing away, without the tangle check";
  EXPECT_EQ(unchecked.tangled_with(core::kColourRed), -1);

  o.tangle_height = robot::GraspCheckOptions{}.tangle_height;
  core::Percept on_top = percept_with_neighbour(b);
  on_top.rings[core::kColourBlue].centre.z() += 2 * kMinor;
  robot::GraspChecker piled(b, kReady, o);
  piled.check(on_top);
  EXPECT_EQ(piled.tangled_with(core::kColourRed), -1) << "the blue ring on top: a pile, not a tangle";
}

TEST(GraspCheck, ThePadsClosingOntoTheTubeClearThePegs) {
  // Found on physics (FLS board, seed 24122033, episode 137): a dropped ring's tube lay 12 mm from
  // another ring's peg; the grasp was free with the hand opened wide and at the grasp pose, and the
  // outer pad, closing from 2.25 cm onto the tube, went through the peg. Here a short peg (4 mm,
  // below the hand's palm and its clearance) stands 13 mm beyond candidate 0 along its radius: the
  // pad opened wide (4 cm, 3.5 .. 4.5 cm out, by hand) keeps 1.7 cm from it and the IK passes it, but
  // the pad's sweep from 2.25 cm in to the tube (0.6 .. 2.75 cm out) covers the peg (0.8 .. 1.8 cm
  // out): refused. Without the sweep check it passes: the check is what refused it.
  scene::Board b = board_beside(0.1, false);
  const Eigen::Vector3d point = b.rings[0].centre + Eigen::Vector3d(kMajor, 0, 0);
  b.pegs.push_back({scene::Colour::kBlue, Eigen::Vector3d(point.x() + 0.013, point.y(), 0.0), 0.005, 0.004, ""});
  robot::GraspCheckOptions o;
  o.want_reachable = 8;
  core::Percept p = percept_of(b);
  robot::GraspChecker checker(b, kReady, o);
  checker.check(p);
  EXPECT_TRUE(p.rings[core::kColourRed].candidates[0].refused()) << "the candidate whose closing pad sweeps the peg";
  EXPECT_TRUE(p.rings[core::kColourRed].candidates[4].passed()) << "the candidate facing away";

  o.peg_sweep_clearance = -1.0;
  core::Percept off = percept_of(b);
  robot::GraspChecker unchecked(b, kReady, o);
  unchecked.check(off);
  EXPECT_TRUE(off.rings[core::kColourRed].candidates[0].passed()) << "without the sweep check";
}
