// The FCL collision world: known free and colliding configurations, distances against closed
// forms, the held ring enlarging the collision set, and no allocation per query.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "alloc_guard.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/scene/board.hpp"

namespace {

using namespace surgauto;

const robot::RobotModel& model() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}

robot::CollisionWorld make_world() {
  robot::CollisionWorld w(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
  w.set_board(scene::load_board(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml"));
  return w;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

// Joints placing the tool at p with the given orientation (IK without obstacles, checked).
robot::Joints reach(const Eigen::Vector3d& p, const Eigen::Matrix3d& r, robot::IkTarget mode) {
  static robot::CollisionWorld empty(model(), {});
  robot::IkOptions opt;
  opt.clearance = -1.0;  // accept anything: we only want the kinematics here
  const robot::IkSolver ik(empty, opt);
  robot::IkRequest req;
  req.target.setIdentity();
  req.target.linear() = r;
  req.target.translation() = p;
  req.mode = mode;
  req.q_current = kReady;
  const robot::IkResult res = ik.solve(req);
  EXPECT_GE(static_cast<int>(res.status), 0);
  EXPECT_LT(res.position_error, 1e-5);
  return res.q;
}

const Eigen::Matrix3d kDown = Eigen::Vector3d(1, -1, -1).asDiagonal();  // tool z down, tool x = base x

TEST(RobotCollision, ReadyPoseIsFree) {
  const robot::CollisionWorld w = make_world();
  const robot::CollisionReport r = w.check(kReady, 0.04);
  EXPECT_TRUE(r.free);
  EXPECT_GT(r.min_distance, 0.05);
  EXPECT_TRUE(w.is_free(kReady, 0.04));
}

TEST(RobotCollision, FingersAboveTheTableMatchTheClosedForm) {
  const robot::CollisionWorld w = make_world();
  // Tool 20 mm above the table, far from the pegs: the lowest bodies are the finger boxes, whose
  // bottom is 0.1084 - 0.1034 = 5 mm below the TCP, so the clearance is 15 mm.
  const robot::Joints q = reach({0.5, 0.0, 0.02}, kDown, robot::IkTarget::kPose);
  const robot::CollisionReport r = w.check(q, 0.04);
  EXPECT_TRUE(r.free);
  EXPECT_NEAR(r.min_distance, 0.015, 2e-5);
  EXPECT_EQ(w.body_name(r.body_b), "table");
  // 3 mm above the table: the fingers are 2 mm into it.
  const robot::Joints q2 = reach({0.5, 0.0, 0.003}, kDown, robot::IkTarget::kPose);
  const robot::CollisionReport r2 = w.check(q2, 0.04);
  EXPECT_FALSE(r2.free);
  EXPECT_FALSE(w.is_free(q2, 0.04));
  EXPECT_EQ(w.body_name(r2.body_b), "table");
  // Its depth (box into box, no EPA: the shortest separating move found, here straight up).
  EXPECT_NEAR(r2.min_distance, -0.002, 2e-5);
}

TEST(RobotCollision, HandAbovePegMatchesTheClosedForm) {
  const robot::CollisionWorld w = make_world();
  // Tool straight above the green peg (top at z = 0.08), fingers open around it. The hand
  // capsule (axis along hand y at 0.04 in the hand frame, radius 0.04) has its lowest point
  // 0.1034 - 0.08 = 0.0234 above the TCP, straight above the peg's top face.
  for (double z : {0.07, 0.09}) {
    const robot::Joints q = reach({0.60, -0.12, z}, kDown, robot::IkTarget::kPose);
    const robot::CollisionReport r = w.check(q, 0.04);
    const double expected = z + 0.0234 - 0.08;
    EXPECT_NEAR(r.min_distance, expected, 2e-5) << "z = " << z;
    EXPECT_EQ(r.free, expected > 0);
    EXPECT_EQ(w.body_name(r.body_a), "panda_hand/hand_c0");
    EXPECT_EQ(w.body_name(r.body_b), "peg/green");
  }
}

TEST(RobotCollision, SelfCollisionWhenFolded) {
  robot::CollisionWorld w(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
  // Elbow folded all the way with the wrist turned back onto the upper arm.
  robot::Joints q;
  q << 0, 0, 0, -3.0, 0, 0.3, 0;
  const robot::CollisionReport r = w.check(q, 0.04);
  EXPECT_FALSE(r.free) << w.body_name(r.body_a) << " - " << w.body_name(r.body_b) << " " << r.min_distance;
  // Without the skip list even the ready pose "collides" (neighbouring capsules overlap).
  robot::CollisionWorld no_skip(model(), {});
  EXPECT_FALSE(no_skip.check(kReady, 0.04).free);
}

TEST(RobotCollision, HeldRingEnlargesTheCollisionSet) {
  robot::CollisionWorld w = make_world();
  const int pairs_without = w.pair_count();
  // Tool 4 mm above the green peg's top height, 6 cm beside it along base -x, fingers closed on a
  // ring tube: free without the ring.
  const robot::Joints q = reach({0.54, -0.12, 0.084}, kDown, robot::IkTarget::kPose);
  EXPECT_TRUE(w.check(q, 0.006).free);
  // The ring held at its tube: centre 3 cm along tool x (= base x here), lying flat. Its far
  // side is then over the peg, with the tube (6 mm, enclosed by 8.3 mm capsules) below the top.
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.linear() = kDown.transpose();  // ring axis = base z
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  w.attach_ring(tcp_from_ring, 0.03, 0.006);
  EXPECT_GT(w.pair_count(), pairs_without);
  // The ring's capsules (18 for a 3 cm ring: sagitta at most 0.5 mm) against the 10 arm capsules
  // off the hand and fingers and the 3 pegs.
  const robot::WorldOptions defaults;
  const int chords = robot::ring_chord_count(0.03, defaults.ring_capsules, defaults.ring_capsule_sagitta);
  EXPECT_EQ(chords, 18);
  EXPECT_EQ(w.pair_count(), pairs_without + chords * (10 + 3));
  const robot::CollisionReport r = w.check(q, 0.006);
  EXPECT_FALSE(r.free);
  EXPECT_EQ(w.body_name(r.body_b).rfind("held_ring/", 0), 0u) << w.body_name(r.body_a) << " " << w.body_name(r.body_b);
  w.detach_ring();
  EXPECT_EQ(w.pair_count(), pairs_without);
  EXPECT_TRUE(w.check(q, 0.006).free);
}

TEST(RobotCollision, ARingTakenAgainstAPegIsNotCheckedAgainstItUntilLiftedClear) {
  // Found on physics (Monte Carlo seed 24122031 episode 218; the FLS board, seed 24122027 episodes
  // 66 and 98): a ring lying against a peg, taken by the fingers, was against the peg at once, and
  // the IK refused every answer while they closed. The world's own contact is allowed: the ring's
  // pairs with the peg it touched when taken are left out until the ring is 5 mm clear of it. Here
  // the held ring of HeldRingEnlargesTheCollisionSet, over the green peg's top.
  robot::CollisionWorld w = make_world();
  const robot::Joints q = reach({0.54, -0.12, 0.084}, kDown, robot::IkTarget::kPose);
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.linear() = kDown.transpose();
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  w.attach_ring(tcp_from_ring, 0.03, 0.006);
  ASSERT_FALSE(w.check(q, 0.006).free);
  const int pairs_all = w.pair_count();
  w.allow_ring_touches(q, 0.006, 0.002);
  EXPECT_EQ(w.allowed_touches(), 1) << "the green peg";
  EXPECT_TRUE(w.check(q, 0.006).free);
  EXPECT_LT(w.pair_count(), pairs_all);
  // Lifted 1 mm: still against it, still allowed.
  const robot::Joints q_up1 = reach({0.54, -0.12, 0.085}, kDown, robot::IkTarget::kPose);
  EXPECT_FALSE(w.update_ring_allowance(q_up1, 0.006, 0.005));
  EXPECT_EQ(w.allowed_touches(), 1);
  // Lifted 5 cm, the ring well above the top: the allowance ends, and back at the peg it is checked.
  const robot::Joints q_up = reach({0.54, -0.12, 0.134}, kDown, robot::IkTarget::kPose);
  EXPECT_TRUE(w.update_ring_allowance(q_up, 0.006, 0.005));
  EXPECT_EQ(w.allowed_touches(), 0);
  EXPECT_EQ(w.pair_count(), pairs_all);
  EXPECT_FALSE(w.check(q, 0.006).free);
  // A ring taken clear of everything has no allowance; letting it go ends any.
  w.allow_ring_touches(q_up, 0.006, 0.002);
  EXPECT_EQ(w.allowed_touches(), 0);
  w.allow_ring_touches(q, 0.006, 0.002);
  w.detach_ring();
  EXPECT_EQ(w.allowed_touches(), 0);
}

TEST(RobotCollision, AHeldRingsCapsulesReachAtMostAMillimetreIntoItsHole) {
  // The chords grow with the ring: the capsules enclose the torus (below) and reach at most twice
  // the sagitta (1 mm) into the hole, so a ring resting 1 mm from a peg inside it is held clear of it.
  const robot::WorldOptions o;
  for (const double big : {0.02, 0.03, 0.0345, 0.055, 0.08}) {
    const int n = robot::ring_chord_count(big, o.ring_capsules, o.ring_capsule_sagitta);
    EXPECT_GE(n, 8);
    EXPECT_LE(big * (1 - std::cos(M_PI / n)), o.ring_capsule_sagitta + 1e-15) << big;
    EXPECT_GT(big * (1 - std::cos(M_PI / (n - 1))), o.ring_capsule_sagitta) << big << ": the fewest chords that do";
    const auto caps = robot::torus_capsules(big, 0.006, n);
    double inner = 1e9;  // the nearest any capsule comes to the ring's axis (in its plane)
    for (const auto& c : caps)
      for (int k = 0; k <= 100; ++k) {
        const Eigen::Vector3d p = c.ring_from_capsule * Eigen::Vector3d(0, 0, (k / 100.0 - 0.5) * c.length);
        inner = std::min(inner, p.head<2>().norm() - c.radius);
      }
    EXPECT_GE(inner, big - 0.006 - 2 * o.ring_capsule_sagitta - 1e-9) << big;
    EXPECT_LE(inner, big - 0.006) << big;
  }
  // 5.5 cm (the FLS board's rings): 8 chords reached 8.4 mm into the hole.
  const auto eight = robot::torus_capsules(0.055, 0.006, 8);
  EXPECT_NEAR(0.055 * std::cos(M_PI / 8) - eight[0].radius, 0.055 - 0.006 - 2 * 0.055 * (1 - std::cos(M_PI / 8)), 1e-12);
}

TEST(RobotCollision, TorusCapsulesEncloseTheTorus) {
  const double big = 0.03, small = 0.006;
  const auto caps = robot::torus_capsules(big, small, 8);
  ASSERT_EQ(caps.size(), 8u);
  // Every point on the torus surface is within some capsule.
  for (int i = 0; i < 72; ++i)
    for (int j = 0; j < 24; ++j) {
      const double u = 2 * M_PI * i / 72, v = 2 * M_PI * j / 24;
      const Eigen::Vector3d p((big + small * std::cos(v)) * std::cos(u), (big + small * std::cos(v)) * std::sin(u),
                              small * std::sin(v));
      bool inside = false;
      for (const auto& c : caps) {
        const Eigen::Vector3d local = c.ring_from_capsule.inverse() * p;
        const double z = std::clamp(local.z(), -c.length / 2, c.length / 2);
        inside = inside || (local - Eigen::Vector3d(0, 0, z)).norm() <= c.radius + 1e-12;
      }
      ASSERT_TRUE(inside) << i << " " << j;
    }
}

TEST(RobotCollision, NonFiniteIsNotFree) {
  const robot::CollisionWorld w = make_world();
  robot::Joints q = kReady;
  q[2] = std::nan("");
  EXPECT_FALSE(w.check(q, 0.04).free);
  EXPECT_FALSE(w.is_free(q, 0.04));
}

TEST(RobotCollision, NoAllocationPerQueryAfterTheFirst) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const robot::CollisionWorld w = make_world();
  (void)w.check(kReady, 0.04);
  robot::Joints q = kReady;
  int free = 0;
  surgauto::testing::AllocGuard guard;
  for (int c = 0; c < 50; ++c) {
    q[0] += 0.01;
    free += w.check(q, 0.04).free;
    free += w.is_free(q, 0.04);
  }
  // 100 queries after the first (which may set up FCL's tables): not one allocation.
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_EQ(free, 100);
}

}  // namespace

namespace {

using namespace surgauto;

TEST(RobotCollision, PrunedQueryEqualsExhaustive) {
  // Bounding-sphere pruning must not change the answer: same minimum, same pair, bit for bit.
  robot::CollisionWorld w = make_world();
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  robot::RngState g{5};
  const robot::Kinematics& k = w.kinematics();
  int pruned_calls = 0, all_calls = 0, colliding = 0;
  for (int c = 0; c < 300; ++c) {
    if (c == 150) w.attach_ring(tcp_from_ring, 0.03, 0.006);
    robot::Joints q;
    for (int i = 0; i < 7; ++i) q[i] = k.soft_lower()[i] + robot::next_unit(g) * (k.soft_upper()[i] - k.soft_lower()[i]);
    const double finger = 0.04 * robot::next_unit(g);
    const robot::CollisionReport a = w.check(q, finger), b = w.check_exhaustive(q, finger);
    ASSERT_EQ(a.free, b.free) << c;
    ASSERT_EQ(a.min_distance, b.min_distance) << c;
    ASSERT_EQ(w.is_free(q, finger), b.free) << c;
    ASSERT_EQ(w.is_free(q, finger, 0.02), b.min_distance > 0.02) << c;
    pruned_calls += a.pairs_checked;
    all_calls += b.pairs_checked;
    colliding += !b.free;
  }
  EXPECT_GT(colliding, 10);   // the sample covers both cases
  EXPECT_LT(colliding, 290);
  EXPECT_LT(pruned_calls, all_calls);
  RecordProperty("narrow_phase_fraction", std::to_string(double(pruned_calls) / all_calls));
}

// Closest distance between segments p0-p1 and q0-q1 (Ericson, Real-Time Collision Detection 5.1.9).
double segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                        const Eigen::Vector3d& q1) {
  const Eigen::Vector3d d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0, t = 0;
  const double c = d1.dot(r), b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 1e-15 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0) {
    t = 0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1) {
    t = 1;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
  return ((p0 + s * d1) - (q0 + t * d2)).norm();
}

TEST(RobotCollision, ArmCapsuleDistancesMatchSegmentGeometry) {
  // For every capsule-capsule self pair of the arm, the world's FCL distance equals the segment
  // distance minus the radii (an independent closed form), at random configurations.
  robot::CollisionWorld w(model(), {});
  const robot::Kinematics& k = w.kinematics();
  std::vector<const robot::CollisionShape*> caps;
  for (const auto& s : model().shapes)
    if (s.type == robot::ShapeType::kCapsule) caps.push_back(&s);
  robot::RngState g{9};
  for (int c = 0; c < 100; ++c) {
    robot::Joints q;
    for (int i = 0; i < 7; ++i) q[i] = k.soft_lower()[i] + robot::next_unit(g) * (k.soft_upper()[i] - k.soft_lower()[i]);
    robot::Frames f;
    k.frames(q, f);
    // Per link pair: the smallest capsule distance and whether any capsule pair overlaps. Link
    // pairs with an overlap go into the skip list of the world under test; over the others the
    // world must find the smallest distance.
    std::map<std::pair<std::string, std::string>, std::pair<double, bool>> per_link;
    for (std::size_t i = 0; i < caps.size(); ++i)
      for (std::size_t j = i + 1; j < caps.size(); ++j) {
        if (caps[i]->link == caps[j]->link) continue;
        const Eigen::Isometry3d a = robot::shape_pose(*caps[i], f, 0), b = robot::shape_pose(*caps[j], f, 0);
        const Eigen::Vector3d ha = a.linear().col(2) * caps[i]->length / 2, hb = b.linear().col(2) * caps[j]->length / 2;
        const double d = segment_distance(a.translation() - ha, a.translation() + ha, b.translation() - hb,
                                          b.translation() + hb) - caps[i]->radius - caps[j]->radius;
        auto key = std::minmax(caps[i]->link, caps[j]->link);
        auto it = per_link.try_emplace({key.first, key.second}, std::numeric_limits<double>::infinity(), false).first;
        it->second.first = std::min(it->second.first, d);
        it->second.second = it->second.second || d <= 0;
      }
    double expected = std::numeric_limits<double>::infinity();
    std::vector<robot::LinkPair> overlapping;
    for (const auto& [key, v] : per_link) {
      if (v.second) overlapping.push_back({key.first, key.second});
      else expected = std::min(expected, v.first);
    }
    // Links with only capsules; the finger boxes are kept out by skipping them against all.
    for (const char* finger : {"panda_leftfinger", "panda_rightfinger"})
      for (const auto& s : model().shapes)
        if (s.link != finger) overlapping.push_back({finger, s.link});
    overlapping.push_back({"panda_leftfinger", "panda_rightfinger"});
    robot::CollisionWorld sub(model(), overlapping);
    const robot::CollisionReport r = sub.check(q, 0);
    if (!std::isfinite(expected)) continue;
    ASSERT_NEAR(r.min_distance, expected, 1e-9) << "case " << c;
  }
}

}  // namespace
