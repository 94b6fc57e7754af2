// The certified swept-segment check of the collision world: a segment whose ends are free but
// whose middle crosses a peg is blocked, a free one is certified, the reach bound really bounds
// how far collision geometry moves (measured by FK), certified segments are free when sampled
// densely, the answer is the same both ways, and no allocation per check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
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
const scene::Board& board() {
  static const scene::Board b = scene::load_board(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  return b;
}
robot::CollisionWorld make_world() {
  robot::CollisionWorld w(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
  w.set_board(board());
  return w;
}

int from_env(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

// Tool straight down at p, tool x along `heading` (radians about base z).
Eigen::Isometry3d down_at(const Eigen::Vector3d& p, double heading) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  t.translation() = p;
  return t;
}

// Joints for a pose (IK without obstacles, checked).
robot::Joints reach(const Eigen::Isometry3d& target) {
  static robot::CollisionWorld empty(model(), {});
  robot::IkOptions opt;
  opt.clearance = -1.0;  // kinematics only
  const robot::IkSolver ik(empty, opt);
  robot::IkRequest req;
  req.target = target;
  req.q_current = kReady;
  const robot::IkResult res = ik.solve(req);
  EXPECT_GE(static_cast<int>(res.status), 0);
  EXPECT_LT(res.position_error, 1e-5);
  return res.q;
}

// The tool `height` above the table on the circle about the base through a peg, `offset` rad
// along it from the peg, tool x radial. Turning joint 1 moves the tool along that circle, so
// from offset -0.3 to +0.3 the tool passes straight through the peg (when low enough).
robot::Joints beside_peg(int index, double offset, double height) {
  const Eigen::Vector3d peg = board().pegs[index].base;
  const double radius = peg.head<2>().norm(), angle = std::atan2(peg.y(), peg.x()) + offset;
  return reach(down_at(Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), height), angle));
}
robot::Joints beside_red_peg(double offset) { return beside_peg(0, offset, 0.03); }

robot::Joints random_q(robot::RngState& g, const robot::Kinematics& k) {
  robot::Joints q;
  for (int i = 0; i < 7; ++i) q[i] = k.soft_lower()[i] + robot::next_unit(g) * (k.soft_upper()[i] - k.soft_lower()[i]);
  return q;
}

std::string str(const robot::Joints& q) {
  std::string s;
  for (int i = 0; i < 7; ++i) {
    if (i) s += ',';
    s += std::to_string(q[i]);
  }
  return s;
}

TEST(RobotSegment, SegmentThroughAPegIsBlockedThoughItsEndsAreFree) {
  const robot::CollisionWorld w = make_world();
  const robot::Joints a = beside_red_peg(-0.3);
  robot::Joints b = a, mid = a;
  b[0] += 0.6;
  mid[0] += 0.3;
  ASSERT_TRUE(w.check(a, 0.04).free);
  ASSERT_TRUE(w.check(b, 0.04).free);
  EXPECT_FALSE(w.check(mid, 0.04).free);  // the tool on the peg's axis: independent witness
  const robot::SegmentReport r = w.check_segment(a, b, 0.04);
  EXPECT_EQ(r.status, robot::SegmentStatus::kCollision) << robot::segment_status_name(r.status);
  EXPECT_FALSE(r.free);
  EXPECT_LE(r.min_distance, 0.0);
  ASSERT_GT(r.at, 0.0);
  ASSERT_LT(r.at, 1.0);
  EXPECT_FALSE(w.check(a + r.at * (b - a), 0.04).free);  // the collision reported is real
  EXPECT_FALSE(robot::IkSolver(w).segment_free(a, b, 0.04));  // the discrete check agrees
}

TEST(RobotSegment, FreeSegmentIsCertified) {
  const robot::CollisionWorld w = make_world();
  struct Case {
    robot::Joints a, b;
  };
  robot::Joints high = kReady;
  high[0] += 0.8;
  high[3] += 0.3;
  robot::Joints low_a = beside_red_peg(-0.3), low_b = low_a;
  low_b[0] -= 0.4;  // away from the peg, 3 cm over the table
  for (const Case& c : {Case{kReady, high}, Case{low_a, low_b}}) {
    const robot::SegmentReport r = w.check_segment(c.a, c.b, 0.04);
    ASSERT_EQ(r.status, robot::SegmentStatus::kFree) << robot::segment_status_name(r.status);
    EXPECT_TRUE(r.free);
    EXPECT_GT(r.clearance_bound, 0.0);
    EXPECT_LE(r.clearance_bound, r.min_distance);
    // Exact at both ends: no more than either end's smallest distance.
    EXPECT_LE(r.min_distance, w.check(c.a, 0.04).min_distance);
    EXPECT_LE(r.min_distance, w.check(c.b, 0.04).min_distance);
    EXPECT_TRUE(r.min_distance == w.check(c.a, 0.04).min_distance || r.min_distance == w.check(c.b, 0.04).min_distance ||
                (r.at > 0 && r.at < 1));
    // The certified bound holds at every densely sampled configuration.
    for (int k = 0; k <= 400; ++k) {
      const robot::CollisionReport p = w.check(c.a + (k / 400.0) * (c.b - c.a), 0.04);
      ASSERT_GE(p.min_distance, r.clearance_bound - 1e-6) << k;
    }
  }
}

TEST(RobotSegment, SweepBoundIsAnUpperBoundOfHowFarAnyPointMoves) {
  // Random configurations and joint steps; points on every body's surface (arm capsules,
  // finger boxes at a random opening, the held ring's capsules in the second half) followed by
  // FK along the segment: their path length, in the base frame and as seen from every moving
  // frame before the body's, never exceeds the bound.
  const int count = from_env("SURGAUTO_SWEEP_COUNT", 300);
  robot::RngState g{static_cast<uint64_t>(from_env("SURGAUTO_SWEEP_SEED", 17))};
  robot::CollisionWorld w = make_world();
  const robot::Kinematics& k = w.kinematics();
  const int robot_bodies = static_cast<int>(model().shapes.size());
  for (int i = 0; i < robot_bodies; ++i)
    ASSERT_EQ(w.body_name(i), model().shapes[i].link + "/" + model().shapes[i].name);
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  const robot::WorldOptions defaults;
  const int chords = robot::ring_chord_count(0.03, defaults.ring_capsules, defaults.ring_capsule_sagitta);
  const auto ring = robot::torus_capsules(0.03, 0.006, chords);
  double worst = 0;
  for (int c = 0; c < count; ++c) {
    if (c == count / 2) w.attach_ring(tcp_from_ring, 0.03, 0.006);
    const robot::Joints q = random_q(g, k);
    robot::Joints dq;
    const double scale = 0.3 * robot::next_unit(g);
    for (int i = 0; i < 7; ++i) dq[i] = scale * (2 * robot::next_unit(g) - 1);
    const double finger = w.finger_max() * robot::next_unit(g);
    // Local points of each body: (pose index, point in the shape frame).
    struct Probe {
      int body;
      Eigen::Vector3d local;
      int frame;
    };
    std::vector<Probe> probes;
    auto unit = [&] {
      Eigen::Vector3d u(2 * robot::next_unit(g) - 1, 2 * robot::next_unit(g) - 1, 2 * robot::next_unit(g) - 1);
      return u.norm() > 1e-9 ? Eigen::Vector3d(u.normalized()) : Eigen::Vector3d::UnitX();
    };
    for (int b = 0; b < robot_bodies; ++b) {
      const robot::CollisionShape& s = model().shapes[b];
      for (int p = 0; p < 12; ++p) {
        Eigen::Vector3d local;
        if (s.type == robot::ShapeType::kBox) {
          local = 0.5 * s.box_size.cwiseProduct(Eigen::Vector3d(p & 1 ? 1 : -1, p & 2 ? 1 : -1, p & 4 ? 1 : -1));
        } else {
          const double z = s.type == robot::ShapeType::kSphere ? 0.0 : (p % 2 ? 0.5 : -0.5) * s.length;
          local = Eigen::Vector3d(0, 0, z) + s.radius * unit();
        }
        probes.push_back({b, local, s.moving_frame});
      }
    }
    if (w.holding_ring())
      for (int r = 0; r < chords; ++r)
        for (int p = 0; p < 8; ++p)
          probes.push_back({w.body_count() - chords + r,
                            Eigen::Vector3d(0, 0, (p % 2 ? 0.5 : -0.5) * ring[r].length) + ring[r].radius * unit(), 7});
    auto world_point = [&](const Probe& p, const robot::Frames& f) -> Eigen::Vector3d {
      if (p.body < robot_bodies) return robot::shape_pose(model().shapes[p.body], f, finger) * p.local;
      const int r = p.body - (w.body_count() - chords);
      return k.tcp_from(f) * tcp_from_ring * ring[r].ring_from_capsule * p.local;
    };
    constexpr int kSteps = 16;
    std::vector<robot::Frames> frames(kSteps + 1);
    for (int s = 0; s <= kSteps; ++s) k.frames(q + (static_cast<double>(s) / kSteps) * dq, frames[s]);
    for (const Probe& p : probes) {
      for (int from = 0; from <= p.frame; ++from) {
        double path = 0;
        Eigen::Vector3d prev = frames[0][from].inverse() * world_point(p, frames[0]);
        for (int s = 1; s <= kSteps; ++s) {
          const Eigen::Vector3d x = frames[s][from].inverse() * world_point(p, frames[s]);
          path += (x - prev).norm();
          prev = x;
        }
        const double bound = w.sweep_bound(p.body, dq, from);
        ASSERT_LE(path, bound + 1e-12) << "case " << c << " body " << w.body_name(p.body) << " from frame " << from
                                       << " q " << str(q) << " dq " << str(dq) << " finger " << finger;
        if (from == 0) {
          ASSERT_LE(path, w.sweep_bound(dq) + 1e-12) << "case " << c << " " << w.body_name(p.body);
          if (bound > 0) worst = std::max(worst, path / w.sweep_bound(dq));
        }
      }
    }
  }
  // How tight the joint-level bound is for the point that moves most (1 = exact).
  RecordProperty("largest_path_over_bound", std::to_string(worst));
  EXPECT_GT(worst, 0.2);  // a bound, but not a vacuous one
}

TEST(RobotSegment, CertifiedSegmentsAreFreeWhenSampledDensely) {
  // Random segments between free configurations near the board: a certified segment has no
  // colliding sample and none closer than its bound; one with a colliding sample is not certified.
  const int count = from_env("SURGAUTO_SEGMENT_COUNT", 200);
  robot::RngState g{static_cast<uint64_t>(from_env("SURGAUTO_SEGMENT_SEED", 23))};
  const robot::CollisionWorld w = make_world();
  const robot::Kinematics& k = w.kinematics();
  int certified = 0, colliding = 0, tested = 0, free_uncertified = 0;
  while (tested < count) {
    // A third anywhere within the limits, a third short moves, a third low beside a peg turning
    // joint 1 towards it (through it, grazing it or stopping short).
    robot::Joints a = random_q(g, k), b = random_q(g, k);
    if (tested % 3 == 1) {
      for (int i = 0; i < 7; ++i)
        b[i] = std::clamp(a[i] + 0.8 * (2 * robot::next_unit(g) - 1), k.soft_lower()[i], k.soft_upper()[i]);
    } else if (tested % 3 == 2) {
      const int peg = static_cast<int>(3 * robot::next_unit(g));
      const double offset = -0.05 - 0.3 * robot::next_unit(g);
      a = beside_peg(peg, offset, 0.12 * robot::next_unit(g));
      b = a;
      b[0] += 0.7 * robot::next_unit(g);
    }
    const double finger = w.finger_max() * robot::next_unit(g);
    if (!w.is_free(a, finger) || !w.is_free(b, finger)) continue;
    ++tested;
    const robot::SegmentReport r = w.check_segment(a, b, finger);
    const int n = static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 1e-3));
    double smallest = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= n; ++s) smallest = std::min(smallest, w.check(a + (double(s) / n) * (b - a), finger).min_distance);
    if (r.free) {
      ++certified;
      ASSERT_GE(smallest, r.clearance_bound - 1e-6) << "a " << str(a) << " b " << str(b) << " finger " << finger;
    }
    if (smallest <= 0) {
      ++colliding;
      ASSERT_FALSE(r.free) << "a " << str(a) << " b " << str(b) << " finger " << finger;
    }
    free_uncertified += smallest > 0 && !r.free;
  }
  EXPECT_GT(certified, count / 10);  // both kinds occur
  EXPECT_GT(colliding, count / 10);
  RecordProperty("certified", std::to_string(certified));
  RecordProperty("colliding", std::to_string(colliding));
  RecordProperty("free_but_not_certified", std::to_string(free_uncertified));
}

TEST(RobotSegment, BothDirectionsGiveTheSameReport) {
  robot::RngState g{31};
  const robot::CollisionWorld w = make_world();
  for (int c = 0; c < 50; ++c) {
    const robot::Joints a = random_q(g, w.kinematics()), b = random_q(g, w.kinematics());
    const robot::SegmentReport x = w.check_segment(a, b, 0.02), y = w.check_segment(b, a, 0.02);
    ASSERT_EQ(x.status, y.status) << c;
    ASSERT_EQ(x.min_distance, y.min_distance) << c;
    ASSERT_EQ(x.clearance_bound, y.clearance_bound) << c;
    ASSERT_EQ(x.configurations, y.configurations) << c;
    ASSERT_EQ(x.pairs_checked, y.pairs_checked) << c;
    ASSERT_TRUE(x.at == 1.0 - y.at || y.at == 1.0 - x.at) << c;
  }
}

TEST(RobotSegment, MarginAndBudgetTightenTheCertificate) {
  const robot::CollisionWorld w = make_world();
  const robot::Joints a = beside_red_peg(-0.3);
  robot::Joints b = a;
  b[0] -= 0.4;
  const robot::SegmentReport free = w.check_segment(a, b, 0.04);
  ASSERT_TRUE(free.free);
  robot::SegmentOptions o;
  o.margin = 0.5 * free.clearance_bound;
  EXPECT_TRUE(w.check_segment(a, b, 0.04, o).free);
  o.margin = free.min_distance + 1e-3;  // closer than that somewhere: a witness exists
  EXPECT_EQ(w.check_segment(a, b, 0.04, o).status, robot::SegmentStatus::kCollision);
  o = {};
  o.max_configurations = 2;  // the ends alone cannot certify a move 3 cm over the table
  EXPECT_EQ(w.check_segment(a, b, 0.04, o).status, robot::SegmentStatus::kUncertified);
  o = {};
  o.min_step = 1.0;  // no bisection at all
  EXPECT_EQ(w.check_segment(a, b, 0.04, o).status, robot::SegmentStatus::kUncertified);
  EXPECT_EQ(w.check_segment(a, a, 0.04).status, robot::SegmentStatus::kFree);  // a point
}

TEST(RobotSegment, InvalidInputIsRejected) {
  const robot::CollisionWorld w = make_world();
  robot::Joints bad = kReady;
  bad[3] = std::nan("");
  EXPECT_EQ(w.check_segment(kReady, bad, 0.04).status, robot::SegmentStatus::kInvalidInput);
  EXPECT_EQ(w.check_segment(kReady, kReady, -0.001).status, robot::SegmentStatus::kInvalidInput);
  EXPECT_EQ(w.check_segment(kReady, kReady, w.finger_max() + 0.001).status, robot::SegmentStatus::kInvalidInput);
  robot::SegmentOptions o;
  o.margin = std::nan("");
  EXPECT_EQ(w.check_segment(kReady, kReady, 0.04, o).status, robot::SegmentStatus::kInvalidInput);
  o = {};
  o.max_configurations = 1;
  EXPECT_EQ(w.check_segment(kReady, kReady, 0.04, o).status, robot::SegmentStatus::kInvalidInput);
  EXPECT_FALSE(w.check_segment(kReady, bad, 0.04).free);
}

TEST(RobotSegment, HeldRingEnlargesTheReachAndDetachRestoresIt) {
  robot::CollisionWorld w = make_world();
  const robot::Joints before = w.joint_reach();
  for (int i = 0; i < 7; ++i) EXPECT_GT(before[i], 0.0) << i;
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  w.attach_ring(tcp_from_ring, 0.03, 0.006);
  const robot::Joints with_ring = w.joint_reach();
  for (int i = 0; i < 7; ++i) EXPECT_GE(with_ring[i], before[i]) << i;
  EXPECT_GT(with_ring.sum(), before.sum());  // the ring reaches farther from the wrist than the fingers
  // Joint 7's axis passes through the TCP; the first ring capsule's chord ends at the ring's far
  // point, 2R = 6 cm from the TCP, and its radius is r + R (1 - cos(pi/n)), n its chords.
  const robot::WorldOptions defaults;
  const int chords = robot::ring_chord_count(0.03, defaults.ring_capsules, defaults.ring_capsule_sagitta);
  const int first_ring = w.body_count() - chords;
  robot::Joints turn7 = robot::Joints::Zero();
  turn7[6] = 1.0;
  EXPECT_NEAR(w.sweep_bound(first_ring, turn7, 6), 0.06 + 0.006 + 0.03 * (1 - std::cos(M_PI / chords)), 1e-12);
  EXPECT_EQ(w.sweep_bound(first_ring, turn7, 7), 0.0);  // seen from its own frame it does not move
  w.detach_ring();
  EXPECT_EQ(w.joint_reach(), before);
}

TEST(RobotSegment, NoAllocationPerCheck) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  // Capsules only (fingers skipped, no obstacles): FCL's closed form, nothing allocates at all.
  std::vector<robot::LinkPair> skip = robot::load_skip_list(robot::default_skip_list_path(), &model());
  for (const char* finger : {"panda_leftfinger", "panda_rightfinger"})
    for (const auto& s : model().shapes)
      if (s.link != finger) skip.push_back({finger, s.link});
  const robot::CollisionWorld capsules(model(), skip);
  robot::Joints b = kReady;
  int free = 0, configurations = 0;
  {
    surgauto::testing::AllocGuard guard;
    for (int c = 0; c < 50; ++c) {
      b[0] += 0.02;
      b[3] -= 0.01;
      const robot::SegmentReport r = capsules.check_segment(kReady, b, 0.04);
      free += r.free;
      configurations += r.configurations;
    }
    EXPECT_EQ(guard.allocations(), 0);
  }
  EXPECT_EQ(free, 50);
  EXPECT_GE(configurations, 100);  // both ends of every segment at least
  // With the board: FCL's GJK (boxes, pegs, table) makes small objects per distance call.
  const robot::CollisionWorld w = make_world();
  const robot::Joints a = beside_red_peg(-0.3);
  b = a;
  b[0] -= 0.4;
  (void)w.check_segment(a, b, 0.04);
  surgauto::testing::AllocGuard guard;
  const robot::SegmentReport r = w.check_segment(a, b, 0.04);
  RecordProperty("board_allocations_per_fcl_call",
                 std::to_string(static_cast<double>(guard.allocations()) / std::max(1, r.pairs_checked)));
}

}  // namespace
