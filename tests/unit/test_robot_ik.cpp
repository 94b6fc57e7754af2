// Collision-free IK: FK(IK(pose)) over the task workspace, determinism for a seed, limits,
// unreachable/obstructed poses within the work bound.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "surgauto/robot/ik.hpp"
#include "surgauto/scene/board.hpp"

namespace {

using namespace surgauto;
const double kPi = 3.14159265358979323846;

const robot::RobotModel& model() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}
const scene::Board& board() {
  static const scene::Board b = scene::load_board(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  return b;
}
robot::CollisionWorld& world() {
  static robot::CollisionWorld w = [] {
    robot::CollisionWorld x(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
    x.set_board(board());
    return x;
  }();
  return w;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

Eigen::Isometry3d down_at(const Eigen::Vector3d& p, double yaw = 0) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  t.translation() = p;
  return t;
}

// True when p is near enough a peg that the hand may legitimately be obstructed.
bool near_peg(const Eigen::Vector3d& p) {
  for (const auto& peg : board().pegs)
    if ((p.head<2>() - peg.base.head<2>()).norm() < 0.06 && p.z() < peg.height + 0.04) return true;
  return false;
}

void expect_valid_answer(const robot::IkRequest& req, const robot::IkResult& r, const robot::IkSolver& ik) {
  const robot::Kinematics& k = world().kinematics();
  ASSERT_GE(static_cast<int>(r.status), 0) << robot::ik_status_name(r.status);
  EXPECT_TRUE(k.within_soft_limits(r.q));
  const Eigen::Isometry3d t = k.tcp(r.q);
  EXPECT_LT((t.translation() - req.target.translation()).norm(), 1e-4);  // 0.1 mm
  double pe = 0, oe = 0;
  robot::pose_error(t, req.target, req.mode, pe, oe);
  EXPECT_LT(oe, 0.1 * kPi / 180);  // 0.1 degree
  EXPECT_EQ(pe, r.position_error);
  const robot::CollisionReport c = world().check(r.q, req.finger);
  EXPECT_TRUE(c.free) << world().body_name(c.body_a) << " - " << world().body_name(c.body_b);
  EXPECT_EQ(c.min_distance, r.clearance);
  if (r.status == robot::IkStatus::kSolved) {
    EXPECT_TRUE(ik.segment_free(req.q_current, r.q, req.finger));
  }
}

TEST(RobotIk, ReachesTheTaskWorkspaceVertically) {
  const robot::IkSolver ik(world());
  int solved = 0, total = 0;
  for (double x = 0.35; x <= 0.651; x += 0.075)
    for (double y = -0.25; y <= 0.251; y += 0.125)
      for (double z : {0.02, 0.1, 0.2}) {
        const Eigen::Vector3d p(x, y, z);
        if (near_peg(p)) continue;
        robot::IkRequest req;
        req.target = down_at(p);
        req.mode = robot::IkTarget::kVerticalGrasp;
        req.q_current = kReady;
        req.rng.s = 1;
        const robot::IkResult r = ik.solve(req);
        ++total;
        SCOPED_TRACE(::testing::Message() << "target " << p.transpose());
        expect_valid_answer(req, r, ik);
        solved += r.status == robot::IkStatus::kSolved;
        // tool z down
        EXPECT_LT(world().kinematics().tcp(r.q).linear().col(2).dot(Eigen::Vector3d::UnitZ()), -0.99999);
      }
  EXPECT_GT(total, 30);
  EXPECT_EQ(solved, total);
}

TEST(RobotIk, ReachesFullPosesWithYaw) {
  const robot::IkSolver ik(world());
  int k = 0;
  for (double yaw : {-1.2, -0.4, 0.3, 1.0})
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.4, 0.1, 0.05), Eigen::Vector3d(0.55, -0.05, 0.15),
                                    Eigen::Vector3d(0.5, 0.2, 0.1)}) {
      robot::IkRequest req;
      req.target = down_at(p, yaw);
      req.mode = robot::IkTarget::kPose;
      req.q_current = kReady;
      req.rng.s = 100 + static_cast<uint64_t>(k++);
      SCOPED_TRACE(::testing::Message() << "target " << p.transpose() << " yaw " << yaw);
      expect_valid_answer(req, ik.solve(req), ik);
    }
}

TEST(RobotIk, SameSeedSameBits) {
  const robot::IkSolver ik(world());
  robot::IkRequest req;
  // Close to the base and low: DLS from the ready pose runs into the joint limits, so the
  // sampled starts are exercised.
  req.target = down_at({0.2, 0.0, 0.05});
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  req.rng.s = 42;
  const robot::IkResult a = ik.solve(req);
  const robot::IkResult b = ik.solve(req);
  EXPECT_GT(a.starts, 1);
  EXPECT_EQ(std::memcmp(a.q.data(), b.q.data(), sizeof(double) * 7), 0);
  EXPECT_EQ(std::memcmp(&a.clearance, &b.clearance, sizeof(double)), 0);
  EXPECT_EQ(a.rng.s, b.rng.s);
  EXPECT_NE(a.rng.s, req.rng.s);
  EXPECT_EQ(a.iterations, b.iterations);
  // A second solver object (separate world) agrees too.
  robot::CollisionWorld w2(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
  w2.set_board(board());
  const robot::IkSolver ik2(w2);
  const robot::IkResult c = ik2.solve(req);
  EXPECT_EQ(std::memcmp(a.q.data(), c.q.data(), sizeof(double) * 7), 0);
}

TEST(RobotIk, WarmStartStaysNear) {
  const robot::IkSolver ik(world());
  robot::IkRequest req;
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  // A straight line of targets 1 mm apart, each solved from the previous answer (the loop's case).
  const Eigen::Vector3d start = world().kinematics().tcp(kReady).translation();
  for (int i = 1; i <= 100; ++i) {
    req.target = down_at(start + Eigen::Vector3d(0.001 * i, 0.0005 * i, -0.002 * i));
    const robot::IkResult r = ik.solve(req);
    ASSERT_EQ(r.status, robot::IkStatus::kSolved) << i;
    EXPECT_EQ(r.starts, 1);
    EXPECT_LT((r.q - req.q_current).cwiseAbs().maxCoeff(), 0.05) << i;
    req.q_current = r.q;
  }
}

TEST(RobotIk, AHintLandsWhereTheWarmStartCannotAndKeepsTheAnswersTogether) {
  // The arm trails far behind its targets (the warm start, three short DLS steps from it, cannot
  // land): each answer continues from the previous one, the hint, instead of from whichever
  // random start lands nearest (the answers then jumped up to 0.6 rad from one 1 ms tick to the next).
  robot::IkOptions opt;
  opt.max_iterations = 3;
  const robot::IkSolver ik(world(), opt);
  const robot::IkSolver full(world());
  const Eigen::Vector3d p0(0.45, 0.05, 0.30);
  robot::IkRequest req;
  req.mode = robot::IkTarget::kPose;
  req.q_current = kReady;
  req.target = down_at(p0, 0.3);
  const robot::IkResult first = full.solve(req);  // the answer the arm is heading for
  ASSERT_EQ(first.status, robot::IkStatus::kSolved);
  req.q_current = kReady;
  req.q_current[0] += 1.2;  // far behind: beyond 3 x max_step of DLS
  req.q_current[6] -= 1.2;
  req.has_hint = true;
  req.q_hint = first.q;
  robot::Joints previous = first.q;
  for (int i = 1; i <= 50; ++i) {
    req.target = down_at(p0 + Eigen::Vector3d(0.001 * i, -0.001 * i, 0), 0.3 + 0.002 * i);
    const robot::IkResult r = ik.solve(req);
    ASSERT_EQ(r.status, robot::IkStatus::kSolved) << i;
    EXPECT_EQ(r.starts, 2) << i << ": the warm start failed and the hint landed";
    EXPECT_LT((r.q - previous).cwiseAbs().maxCoeff(), 0.02) << i;
    expect_valid_answer(req, r, ik);
    previous = r.q;
    req.q_hint = r.q;
    req.rng = r.rng;
  }
}

TEST(RobotIk, UnreachableReportsWithinTheBound) {
  robot::IkOptions opt;
  const robot::IkSolver ik(world(), opt);
  robot::IkRequest req;
  req.target = down_at({1.5, 0, 0.1});
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  const robot::IkResult r = ik.solve(req);
  EXPECT_EQ(r.status, robot::IkStatus::kUnreachable);
  EXPECT_EQ(r.starts, 1 + opt.max_samples);
  EXPECT_LE(r.iterations, r.starts * opt.max_iterations);
  EXPECT_TRUE(world().kinematics().within_soft_limits(r.q));
  EXPECT_TRUE(r.q.allFinite());
  EXPECT_GT(r.position_error, 0.3);
}

TEST(RobotIk, PoseInsideAPegIsObstructed) {
  const robot::IkSolver ik(world());
  robot::IkRequest req;
  const auto& peg = board().pegs[2];
  req.target = down_at(peg.base + Eigen::Vector3d(0, 0, 0.04));
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  const robot::IkResult r = ik.solve(req);
  EXPECT_EQ(r.status, robot::IkStatus::kObstructed);
  EXPECT_LT(r.clearance, 0.0);
  EXPECT_LT(r.position_error, 1e-5);  // it did reach, it just collides
}

TEST(RobotIk, NonFiniteInputIsRejected) {
  const robot::IkSolver ik(world());
  robot::IkRequest req;
  req.target = down_at({0.5, 0, std::nan("")});
  req.q_current = kReady;
  const robot::IkResult r = ik.solve(req);
  EXPECT_EQ(r.status, robot::IkStatus::kInvalidInput);
  EXPECT_TRUE(r.q == kReady);
}

TEST(RobotIk, RandomTargetsNeverViolateLimits) {
  // Random targets in and beyond the workspace; whatever the status, q stays in the soft limits.
  const robot::IkSolver ik(world());
  robot::RngState g{123};
  for (int c = 0; c < 40; ++c) {
    robot::IkRequest req;
    req.target = down_at({0.1 + 0.9 * robot::next_unit(g), -0.6 + 1.2 * robot::next_unit(g), -0.1 + 0.6 * robot::next_unit(g)},
                         6.0 * robot::next_unit(g));
    req.mode = c % 2 ? robot::IkTarget::kPose : robot::IkTarget::kVerticalGrasp;
    req.q_current = kReady;
    req.rng.s = static_cast<uint64_t>(c);
    const robot::IkResult r = ik.solve(req);
    ASSERT_TRUE(world().kinematics().within_soft_limits(r.q)) << c;
    if (static_cast<int>(r.status) >= 0) {
      EXPECT_LT(r.position_error, 1e-4);
      EXPECT_TRUE(world().is_free(r.q, req.finger));
    }
  }
}

TEST(RobotIk, RngIsTheReferenceSplitMix64) {
  // First outputs of SplitMix64 seeded with 0 (Vigna's reference implementation).
  robot::RngState r{0};
  EXPECT_EQ(robot::next_u64(r), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(robot::next_u64(r), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(robot::next_u64(r), 0x06C45D188009454Full);
}

}  // namespace
