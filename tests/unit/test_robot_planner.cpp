// The joint-space planner on the paper board: a move whose straight joint segment crosses a peg
// is planned around it (every piece certified, ends exact), the same request gives the same
// bits whatever ran before and on other threads, status codes for each refusal, bounded failure
// for a goal that cannot be reached, and no OMPL output.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/joint_planner.hpp"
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
robot::CollisionWorld make_world(robot::WorldOptions options = {}) {
  robot::CollisionWorld w(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()), options);
  w.set_board(board());
  return w;
}
const robot::CollisionWorld& world() {
  static const robot::CollisionWorld w = make_world();
  return w;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

Eigen::Isometry3d down_at(const Eigen::Vector3d& p, double heading) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::Matrix3d(Eigen::Vector3d(1, -1, -1).asDiagonal());
  t.translation() = p;
  return t;
}

robot::Joints reach(const Eigen::Isometry3d& target, const robot::CollisionWorld& w, robot::IkStatus* status = nullptr) {
  const robot::IkSolver ik(w);
  robot::IkRequest req;
  req.target = target;
  req.q_current = kReady;
  const robot::IkResult res = ik.solve(req);
  if (status) *status = res.status;
  return res.q;
}

// Tool 3 cm over the table on the circle about the base through the red peg, `offset` rad from
// it, tool x radial: turning joint 1 alone carries the tool straight through the peg.
robot::Joints beside_red_peg(double offset, double height = 0.03) {
  const Eigen::Vector3d peg = board().pegs[0].base;
  const double radius = peg.head<2>().norm(), angle = std::atan2(peg.y(), peg.x()) + offset;
  robot::IkStatus s;
  const robot::Joints q =
      reach(down_at(Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), height), angle), world(), &s);
  EXPECT_GE(static_cast<int>(s), 0) << robot::ik_status_name(s);
  return q;
}

// From beside the red peg to the other side of it, the straight segment through the peg.
robot::PlanRequest blocked_request(uint64_t seed) {
  robot::PlanRequest req;
  req.from = beside_red_peg(-0.3);
  req.to = req.from;
  req.to[0] += 0.6;
  req.finger = 0.04;
  req.seed = seed;
  return req;
}

void expect_valid_path(const robot::CollisionWorld& w, const robot::JointPlanner& planner, const robot::PlanRequest& req,
                       const robot::JointPath& p) {
  ASSERT_GE(static_cast<int>(p.status), 0) << robot::plan_status_name(p.status);
  ASSERT_GE(p.waypoints.size(), 2u);
  EXPECT_TRUE(p.waypoints.front() == req.from);  // exact
  EXPECT_TRUE(p.waypoints.back() == req.to);
  double length = 0, bound = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.waypoints.size(); ++k) {
    EXPECT_TRUE(w.kinematics().within_soft_limits(p.waypoints[k])) << k;
    EXPECT_TRUE(w.is_free(p.waypoints[k], req.finger, planner.options().segment.margin)) << k;
    if (k == 0) continue;
    const robot::Joints& a = p.waypoints[k - 1];
    const robot::Joints& b = p.waypoints[k];
    const robot::SegmentReport r = w.check_segment(a, b, req.finger, planner.options().segment);
    ASSERT_TRUE(r.free) << "piece " << k << ": " << robot::segment_status_name(r.status);
    bound = std::min(bound, r.clearance_bound);
    length += (b - a).norm();
    // Independent of the certificate: dense samples (1 mrad) are free.
    const int n = static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / 1e-3));
    for (int s = 1; s < n; ++s) ASSERT_TRUE(w.check(a + (double(s) / n) * (b - a), req.finger).free) << k << " " << s;
  }
  EXPECT_EQ(p.length, length);
  EXPECT_EQ(p.clearance_bound, bound);
  EXPECT_GT(p.clearance_bound, 0.0);
  EXPECT_LE(p.clearance_bound, p.min_clearance);
}

void expect_same(const robot::JointPath& a, const robot::JointPath& b) {
  EXPECT_EQ(a.status, b.status);
  ASSERT_EQ(a.waypoints.size(), b.waypoints.size());
  for (std::size_t k = 0; k < a.waypoints.size(); ++k)
    for (int i = 0; i < 7; ++i) ASSERT_EQ(a.waypoints[k][i], b.waypoints[k][i]) << k << " " << i;  // bits
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.checks, b.checks);
  EXPECT_EQ(a.segment_checks, b.segment_checks);
  EXPECT_EQ(a.length, b.length);
  EXPECT_EQ(a.min_clearance, b.min_clearance);
  EXPECT_EQ(a.clearance_bound, b.clearance_bound);
}

TEST(RobotPlanner, PlansAroundAPegTheStraightMoveWouldCross) {
  const robot::PlanRequest req = blocked_request(7);
  ASSERT_TRUE(world().is_free(req.from, req.finger));
  ASSERT_TRUE(world().is_free(req.to, req.finger));
  EXPECT_FALSE(world().check_segment(req.from, req.to, req.finger).free);
  EXPECT_FALSE(robot::IkSolver(world()).segment_free(req.from, req.to, req.finger));
  const robot::JointPlanner planner(world());
  const robot::JointPath p = planner.plan(req);
  ASSERT_EQ(p.status, robot::PlanStatus::kPlanned) << robot::plan_status_name(p.status);
  expect_valid_path(world(), planner, req, p);
  EXPECT_GT(p.waypoints.size(), 2u);
  EXPECT_GT(p.length, (req.to - req.from).norm());
  EXPECT_GT(p.iterations, 0);
  EXPECT_LE(p.iterations, planner.options().max_iterations);
  RecordProperty("waypoints", std::to_string(p.waypoints.size()));
  RecordProperty("iterations", std::to_string(p.iterations));
  RecordProperty("length_rad", std::to_string(p.length));
  RecordProperty("straight_rad", std::to_string((req.to - req.from).norm()));
}

TEST(RobotPlanner, PlansWhileHoldingARingThatWouldHitThePeg) {
  // The same move a little higher with a ring held 3 cm beyond the TCP: the ring alone would
  // sweep through the peg. attach_ring recomputes the reach bounds the certificate uses.
  robot::CollisionWorld w = make_world();
  Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
  tcp_from_ring.translation() = Eigen::Vector3d(0.03, 0, 0);
  w.attach_ring(tcp_from_ring, 0.03, 0.006);
  robot::PlanRequest req;
  req.from = beside_red_peg(-0.3, 0.05);
  req.to = req.from;
  req.to[0] += 0.6;
  req.finger = 0.006;  // closed on the tube
  ASSERT_TRUE(w.is_free(req.from, req.finger));
  ASSERT_TRUE(w.is_free(req.to, req.finger));
  ASSERT_FALSE(w.check_segment(req.from, req.to, req.finger).free);
  const robot::JointPlanner planner(w);
  const robot::JointPath p = planner.plan(req);
  ASSERT_EQ(p.status, robot::PlanStatus::kPlanned) << robot::plan_status_name(p.status);
  expect_valid_path(w, planner, req, p);
}

TEST(RobotPlanner, SameRequestGivesTheSameBitsWhateverRanBeforeOrBeside) {
  const robot::JointPlanner planner(world());
  const robot::PlanRequest req = blocked_request(11);
  const robot::JointPath first = planner.plan(req);
  ASSERT_EQ(first.status, robot::PlanStatus::kPlanned);
  // Other plans in between (other seeds, the reverse move).
  robot::PlanRequest other = req;
  other.seed = 12;
  (void)planner.plan(other);
  std::swap(other.from, other.to);
  (void)planner.plan(other);
  expect_same(first, planner.plan(req));
  // A plan on another thread (its own world) while this one plans again.
  robot::JointPath beside, here;
  std::thread t([&] {
    const robot::CollisionWorld w = make_world();
    beside = robot::JointPlanner(w).plan(req);
  });
  here = planner.plan(req);
  t.join();
  expect_same(first, here);
  expect_same(first, beside);
  // Different seeds: different searches (the paths may still agree after shortcutting).
  int differ = 0;
  for (uint64_t seed : {1, 2, 3, 4}) {
    robot::PlanRequest r = req;
    r.seed = seed;
    const robot::JointPath p = planner.plan(r);
    ASSERT_EQ(p.status, robot::PlanStatus::kPlanned) << seed;
    differ += p.iterations != first.iterations || p.waypoints.size() != first.waypoints.size() ||
              p.length != first.length;
  }
  EXPECT_GT(differ, 0);
}

TEST(RobotPlanner, DirectWhenTheStraightMoveIsCertifiedFree) {
  const robot::JointPlanner planner(world());
  robot::PlanRequest req;
  req.from = kReady;
  req.to = kReady;
  req.to[0] += 0.8;
  req.to[3] += 0.3;
  const robot::JointPath p = planner.plan(req);
  ASSERT_EQ(p.status, robot::PlanStatus::kDirect) << robot::plan_status_name(p.status);
  ASSERT_EQ(p.waypoints.size(), 2u);
  expect_valid_path(world(), planner, req, p);
  EXPECT_EQ(p.iterations, 0);
  EXPECT_EQ(p.segment_checks, 1);
}

TEST(RobotPlanner, StartOrGoalInCollisionIsReported) {
  const robot::JointPlanner planner(world());
  const robot::PlanRequest ok = blocked_request(3);
  robot::Joints in_peg = ok.from;
  in_peg[0] += 0.3;  // the tool on the peg's axis
  ASSERT_FALSE(world().is_free(in_peg, 0.04));
  robot::PlanRequest req = ok;
  req.from = in_peg;
  robot::JointPath p = planner.plan(req);
  EXPECT_EQ(p.status, robot::PlanStatus::kStartInCollision);
  EXPECT_TRUE(p.waypoints.empty());
  req = ok;
  req.to = in_peg;
  p = planner.plan(req);
  EXPECT_EQ(p.status, robot::PlanStatus::kGoalInCollision);
  EXPECT_TRUE(p.waypoints.empty());
  // Free but closer than the clearance asked for: the fingers are 2.5 cm over the table.
  robot::PlannerOptions o;
  o.segment.margin = 0.03;
  EXPECT_EQ(robot::JointPlanner(world(), o).plan(ok).status, robot::PlanStatus::kStartInCollision);
}

TEST(RobotPlanner, InvalidInputIsRejected) {
  const robot::JointPlanner planner(world());
  const robot::PlanRequest ok = blocked_request(3);
  auto status = [&](const robot::PlanRequest& r, const robot::PlannerOptions& o = {}) {
    return robot::JointPlanner(world(), o).plan(r).status;
  };
  robot::PlanRequest r = ok;
  r.to[2] = std::nan("");
  EXPECT_EQ(status(r), robot::PlanStatus::kInvalidInput);
  r = ok;
  r.from[0] = world().kinematics().soft_upper()[0] + 0.01;
  EXPECT_EQ(status(r), robot::PlanStatus::kInvalidInput);
  r = ok;
  r.finger = world().finger_max() + 0.001;
  EXPECT_EQ(status(r), robot::PlanStatus::kInvalidInput);
  robot::PlannerOptions o;
  o.max_iterations = 0;
  EXPECT_EQ(status(ok, o), robot::PlanStatus::kInvalidInput);
  o = {};
  o.range = 0;
  EXPECT_EQ(status(ok, o), robot::PlanStatus::kInvalidInput);
  o = {};
  o.max_seconds = std::nan("");
  EXPECT_EQ(status(ok, o), robot::PlanStatus::kInvalidInput);
  EXPECT_STREQ(robot::plan_status_name(robot::PlanStatus::kInvalidInput), "invalid_input");
}

TEST(RobotPlanner, UnreachableGoalFailsWithinTheBudget) {
  // A world where the arm up to link 5 may pass through the table, the wrist and hand may not:
  // a goal with the hand under the table (the table reaches beyond the arm) cannot be joined to
  // one above it.
  robot::WorldOptions wo;
  wo.table_exempt_links = {"panda_link0", "panda_link1", "panda_link2", "panda_link3", "panda_link4", "panda_link5"};
  const robot::CollisionWorld w = make_world(wo);
  robot::Joints goal;
  bool found = false;
  for (double z = -0.30; z > -0.60 && !found; z -= 0.02) {
    robot::IkStatus s;
    goal = reach(down_at(Eigen::Vector3d(0.45, 0.0, z), 0.0), w, &s);
    found = static_cast<int>(s) >= 0;
  }
  ASSERT_TRUE(found);
  ASSERT_LT(w.kinematics().tcp(goal).translation().z(), -0.25);
  robot::PlannerOptions o;
  o.max_iterations = 1500;
  const robot::JointPlanner planner(w, o);
  robot::PlanRequest req;
  req.from = kReady;
  req.to = goal;
  const auto t0 = std::chrono::steady_clock::now();
  const robot::JointPath p = planner.plan(req);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(p.status, robot::PlanStatus::kNoPathWithinBudget) << robot::plan_status_name(p.status);
  EXPECT_TRUE(p.waypoints.empty());
  EXPECT_LE(p.iterations, o.max_iterations);
  EXPECT_LE(p.checks, o.max_checks);
  EXPECT_TRUE(p.iterations == o.max_iterations || p.checks == o.max_checks);
  EXPECT_LT(seconds, o.max_seconds);
  RecordProperty("seconds", std::to_string(seconds));
  RecordProperty("iterations", std::to_string(p.iterations));
  RecordProperty("checks", std::to_string(p.checks));
  const robot::JointPath again = planner.plan(req);  // the budget is deterministic too
  EXPECT_EQ(again.iterations, p.iterations);
  EXPECT_EQ(again.checks, p.checks);
}

TEST(RobotPlanner, TheWallClockCapOnlyReportsFailure) {
  robot::PlannerOptions o;
  o.max_seconds = 1e-9;
  const robot::JointPath p = robot::JointPlanner(world(), o).plan(blocked_request(7));
  EXPECT_EQ(p.status, robot::PlanStatus::kTimedOut);
  EXPECT_TRUE(p.waypoints.empty());
}

TEST(RobotPlanner, OmplPrintsNothing) {
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const robot::JointPath p = robot::JointPlanner(world()).plan(blocked_request(5));
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(p.status, robot::PlanStatus::kPlanned);
  EXPECT_EQ(out, "");
  EXPECT_EQ(err, "");
}

}  // namespace
