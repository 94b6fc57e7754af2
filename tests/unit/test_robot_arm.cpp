// The simulated arm: limits on every tick, gripper timing, grasp/hold/release/drop, determinism,
// no allocation per tick.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "alloc_guard.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/sim_plant.hpp"
#include "surgauto/robot/simulated_arm.hpp"

namespace {

constexpr int64_t kMs = 1000000;  // the arm steps by nanoseconds

using namespace surgauto;

const robot::RobotModel& model() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}
const robot::Kinematics& kin() {
  static const robot::Kinematics k(model());
  return k;
}
const scene::Board& board() {
  static const scene::Board b = scene::load_board(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenes/paper.yaml");
  return b;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

core::RobotCommand to_command(const robot::Joints& q, core::GripperAction g = core::GripperAction::kNone,
                              double width = 0.08) {
  core::RobotCommand c;
  for (int i = 0; i < 7; ++i) c.q_target[i] = q[i];
  c.gripper = g;
  c.gripper_width = width;
  return c;
}

robot::Joints joints_for(const Eigen::Vector3d& p, const robot::Joints& from) {
  static robot::CollisionWorld empty(model(), {});
  robot::IkOptions opt;
  opt.clearance = -1;
  robot::IkRequest req;
  req.target.setIdentity();
  req.target.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  req.target.translation() = p;
  req.mode = robot::IkTarget::kPose;
  req.q_current = from;
  const robot::IkResult r = robot::IkSolver(empty, opt).solve(req);
  EXPECT_GE(static_cast<int>(r.status), 0);
  return r.q;
}

// Moves until the joints settle (bounded), checking the limits every tick.
void run_to(robot::SimulatedArm& arm, const core::RobotCommand& c, int max_ms, const robot::ArmOptions& o = {}) {
  ASSERT_EQ(arm.command(c), robot::RobotStatus::kOk);
  core::JointVector prev_dq = arm.state().dq;
  for (int t = 0; t < max_ms; ++t) {
    arm.step((1) * kMs);
    const core::RobotState& s = arm.state();
    for (int i = 0; i < 7; ++i) {
      ASSERT_LE(std::abs(s.dq[i]), o.velocity_scale * kin().max_velocity()[i] * (1 + 1e-12)) << t << " " << i;
      ASSERT_LE(std::abs(s.dq[i] - prev_dq[i]) / 0.001,
                o.acceleration_scale * o.max_acceleration[i] * (1 + 1e-9)) << t << " " << i;
      ASSERT_GE(s.q[i], kin().hard_lower()[i]);
      ASSERT_LE(s.q[i], kin().hard_upper()[i]);
    }
    prev_dq = s.dq;
  }
}

TEST(RobotArm, FollowsTargetsWithinLimitsAndArrives) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  // To the soft limits and back: a long motion with every joint moving.
  robot::Joints far = kin().soft_upper();
  run_to(arm, to_command(far), 4000);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm.state().q[i], far[i]) << i;
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm.state().dq[i], 0.0);
  run_to(arm, to_command(kin().soft_lower()), 6000);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm.state().q[i], kin().soft_lower()[i]);
  EXPECT_EQ(arm.state().time_ns, 10000 * kMs);
  // Reported tool pose is FK of the reported joints.
  const Eigen::Isometry3d t = kin().tcp(arm.q());
  EXPECT_EQ((t.translation() - arm.state().tcp_position).norm(), 0.0);
}

TEST(RobotArm, RejectsBadCommands) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  core::RobotCommand c = to_command(kReady);
  c.q_target[3] = std::nan("");
  EXPECT_EQ(arm.command(c), robot::RobotStatus::kRejectedNonFinite);
  c = to_command(kReady);
  c.q_target[3] = 0.5;  // above the joint 4 limits
  EXPECT_EQ(arm.command(c), robot::RobotStatus::kRejectedLimits);
  arm.step((100) * kMs);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm.state().q[i], kReady[i]);
}

TEST(RobotArm, GripperTakesRealisticTime) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  EXPECT_EQ(arm.state().gripper_width, 0.08);
  ASSERT_EQ(arm.command(to_command(kReady, core::GripperAction::kClose)), robot::RobotStatus::kOk);
  arm.step((400) * kMs);  // 0.1 m/s: 40 mm in 0.4 s
  EXPECT_NEAR(arm.state().gripper_width, 0.04, 1e-12);
  arm.step((400) * kMs);
  EXPECT_EQ(arm.state().gripper_width, 0.0);
  EXPECT_FALSE(arm.state().gripper_grasped);  // closed on nothing
  arm.command(to_command(kReady, core::GripperAction::kOpen, 0.05));
  arm.step((1000) * kMs);
  EXPECT_NEAR(arm.state().gripper_width, 0.05, 1e-12);
}

TEST(RobotArm, GraspsHoldsAndReleasesARing) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[1];  // blue, at (0.42, 0, 0.006)... tube centre circle
  // Tool on the tube centre circle on the ring's +y side; the fingers close along tool y = base -y,
  // across the tube.
  const Eigen::Vector3d grasp = ring.centre + Eigen::Vector3d(0, ring.major_radius, 0);
  const Eigen::Vector3d above = grasp + Eigen::Vector3d(0, 0, 0.1);
  const robot::Joints qa = joints_for(above, kReady);
  const robot::Joints qg = joints_for(grasp, qa);
  run_to(arm, to_command(qa), 3000);
  run_to(arm, to_command(qg), 2000);
  EXPECT_LT((arm.state().tcp_position - grasp).norm(), 1e-5);
  ASSERT_EQ(arm.command(to_command(qg, core::GripperAction::kClose)), robot::RobotStatus::kOk);
  arm.step((1000) * kMs);
  EXPECT_TRUE(arm.state().gripper_grasped);
  EXPECT_NEAR(arm.state().gripper_width, 2 * ring.minor_radius, 1e-12);
  EXPECT_EQ(arm.held_ring(), 1);
  // Lift: the ring moves with the hand.
  run_to(arm, to_command(qa), 2000);
  EXPECT_NEAR((arm.rings()[1].centre - (ring.centre + Eigen::Vector3d(0, 0, 0.1))).norm(), 0, 2e-5);
  EXPECT_TRUE(arm.state().gripper_grasped);
  // Open: released, falls flat on the table where it is.
  arm.command(to_command(qa, core::GripperAction::kOpen));
  arm.step((10) * kMs);
  EXPECT_EQ(arm.held_ring(), -1);
  EXPECT_FALSE(arm.state().gripper_grasped);
  EXPECT_NEAR(arm.rings()[1].centre.z(), board().table_height + ring.minor_radius, 1e-15);
  EXPECT_NEAR(arm.rings()[1].centre.x(), ring.centre.x(), 2e-5);
}

TEST(RobotArm, FaultDropsTheRingAndTheGripperReportsIt) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[0];
  const Eigen::Vector3d grasp = ring.centre + Eigen::Vector3d(0, ring.major_radius, 0);
  const robot::Joints qg = joints_for(grasp, kReady);
  run_to(arm, to_command(qg), 4000);
  arm.command(to_command(qg, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  ASSERT_TRUE(arm.state().gripper_grasped);
  const robot::Joints qa = joints_for(grasp + Eigen::Vector3d(0, 0, 0.08), qg);
  run_to(arm, to_command(qa), 2000);
  arm.drop_ring();
  EXPECT_EQ(arm.held_ring(), -1);
  arm.step((200) * kMs);  // fingers close on through the empty gap
  EXPECT_FALSE(arm.state().gripper_grasped);
  EXPECT_EQ(arm.state().gripper_width, 0.0);
  EXPECT_NEAR(arm.rings()[0].centre.z(), ring.minor_radius, 1e-15);
}

TEST(RobotArm, MissingTheRingGraspsNothing) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[0];
  // 2 cm outside the tube: beyond what a finger touching first pushes into the gap (12 mm).
  const robot::Joints q = joints_for(ring.centre + Eigen::Vector3d(0, ring.major_radius + 0.02, 0), kReady);
  run_to(arm, to_command(q), 4000);
  arm.command(to_command(q, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  EXPECT_FALSE(arm.state().gripper_grasped);
  EXPECT_EQ(arm.held_ring(), -1);
  // Above the tube's centre by more than the fingertips reach: closes over it, nothing held.
  robot::SimulatedArm high(kin(), board(), kReady);
  const robot::Joints qh = joints_for(ring.centre + Eigen::Vector3d(0, ring.major_radius, ring.minor_radius + 0.007), kReady);
  run_to(high, to_command(qh), 4000);
  high.command(to_command(qh, core::GripperAction::kClose));
  high.step((1000) * kMs);
  EXPECT_EQ(high.held_ring(), -1);
}

TEST(RobotArm, AFingerTouchingFirstPushesTheTubeBetweenThePads) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[0];
  // 6 mm off radially and 3 mm above the tube's centre (a thin tube under a grasp height clamp).
  const Eigen::Vector3d at = ring.centre + Eigen::Vector3d(0, ring.major_radius + 0.006, 0.003);
  const robot::Joints q = joints_for(at, kReady);
  run_to(arm, to_command(q), 4000);
  arm.command(to_command(q, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  ASSERT_EQ(arm.held_ring(), 0);
  // The ring slid 6 mm toward the TCP: its tube is now centred between the pads.
  EXPECT_NEAR(arm.rings()[0].centre.y(), ring.centre.y() + 0.006, 2e-5);
  EXPECT_NEAR(arm.rings()[0].centre.z(), ring.centre.z(), 1e-12);
}

TEST(RobotArm, TwoArmsSameCommandsSameBytes) {
  robot::SimulatedArm a(kin(), board(), kReady), b(kin(), board(), kReady);
  const robot::Joints q1 = joints_for({0.5, 0.1, 0.1}, kReady);
  for (robot::SimulatedArm* arm : {&a, &b}) {
    arm->command(to_command(q1, core::GripperAction::kClose));
    for (int t = 0; t < 700; ++t) arm->step((1) * kMs);
    arm->command(to_command(kReady, core::GripperAction::kOpen));
    arm->step((900) * kMs);
  }
  const core::RobotState& sa = a.state();
  const core::RobotState& sb = b.state();
  EXPECT_EQ(std::memcmp(sa.q.data(), sb.q.data(), sizeof(sa.q)), 0);
  EXPECT_EQ(std::memcmp(sa.dq.data(), sb.dq.data(), sizeof(sa.dq)), 0);
  EXPECT_EQ(std::memcmp(sa.tcp_position.data(), sb.tcp_position.data(), 3 * sizeof(double)), 0);
  EXPECT_EQ(sa.gripper_width, sb.gripper_width);
  EXPECT_EQ(sa.time_ns, sb.time_ns);
}

TEST(RobotArm, NoAllocationPerStep) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  robot::SimulatedArm arm(kin(), board(), kReady);
  const core::RobotCommand c = to_command(joints_for({0.5, -0.1, 0.05}, kReady), core::GripperAction::kClose);
  robot::RobotInterface& robot_if = arm;  // through the interface a real adapter implements
  surgauto::testing::AllocGuard guard;
  robot_if.command(c);
  for (int t = 0; t < 300; ++t) robot_if.step((10) * kMs);
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_TRUE(core::is_finite(robot_if.state()));
}

}  // namespace

namespace {

// The closed loop's use, end to end: grasp a ring with the simulated arm, tell the collision
// world about it, and lift, carry and lower it over a peg in 2 mm steps by warm-started IK,
// each answer commanded to the arm for 10 ms.
TEST(RobotArm, CarryARingOverAPegWithCollisionFreeIk) {
  robot::CollisionWorld world(model(), robot::load_skip_list(robot::default_skip_list_path(), &model()));
  world.set_board(board());
  const robot::IkSolver ik(world);
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[2];  // green
  const scene::Peg peg = board().pegs[2];     // green
  const Eigen::Vector3d grasp = ring.centre + Eigen::Vector3d(0, ring.major_radius, 0);
  const robot::Joints qg = joints_for(grasp, kReady);
  run_to(arm, to_command(qg), 4000);
  arm.command(to_command(qg, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  ASSERT_TRUE(arm.state().gripper_grasped);
  world.attach_ring(arm.tcp_from_held_ring(), ring.major_radius, ring.minor_radius);

  // Full pose, keeping the grasp orientation: with a free yaw (kVerticalGrasp) the ring, held
  // 3 cm beside the TCP, would swing about the tool axis as the yaw drifts.
  robot::IkRequest req;
  req.mode = robot::IkTarget::kPose;
  req.finger = 0.5 * arm.state().gripper_width;
  req.q_current = arm.q();
  const Eigen::Matrix3d grasp_orientation = kin().tcp(arm.q()).linear();
  auto refused = [&](const Eigen::Vector3d& to) {
    robot::IkRequest r = req;
    r.target.linear() = grasp_orientation;
    r.target.translation() = to;
    return ik.solve(r).status == robot::IkStatus::kObstructed;
  };
  auto go = [&](const Eigen::Vector3d& to, bool expect_ok) {
    const Eigen::Vector3d from = arm.state().tcp_position;
    const int n = static_cast<int>((to - from).norm() / 0.002) + 1;
    for (int k = 1; k <= n; ++k) {
      req.target.setIdentity();
      req.target.linear() = grasp_orientation;
      req.target.translation() = from + (to - from) * (static_cast<double>(k) / n);
      const robot::IkResult r = ik.solve(req);
      if (!expect_ok && r.status != robot::IkStatus::kSolved) return false;
      EXPECT_EQ(r.status, robot::IkStatus::kSolved) << "step " << k << " to " << req.target.translation().transpose();
      if (r.status != robot::IkStatus::kSolved) return false;
      EXPECT_EQ(arm.command(to_command(r.q)), robot::RobotStatus::kOk);
      arm.step((10) * kMs);
      req.q_current = r.q;
    }
    arm.step((500) * kMs);  // settle
    req.q_current = arm.q();
    return true;
  };
  // Up, then over the peg so that the ring's centre is above the peg's axis, then down it.
  const Eigen::Vector3d offset = grasp - ring.centre;  // TCP relative to the ring centre
  ASSERT_TRUE(go(grasp + Eigen::Vector3d(0, 0, 0.12), true));
  ASSERT_TRUE(go(peg.base + offset + Eigen::Vector3d(0, 0, 0.12), true));
  ASSERT_TRUE(go(peg.base + offset + Eigen::Vector3d(0, 0, 0.065), true));
  EXPECT_TRUE(arm.state().gripper_grasped);
  EXPECT_NEAR((arm.rings()[2].centre.head<2>() - peg.base.head<2>()).norm(), 0, 1e-4);
  // Lower, the hand (20 cm wide along the fingers) would reach the peg top: refused. Moving the
  // tube onto the peg instead (ring centre 3 cm off the axis) is refused too.
  EXPECT_TRUE(refused(peg.base + offset + Eigen::Vector3d(0, 0, 0.045)));
  EXPECT_TRUE(refused(peg.base + Eigen::Vector3d(0, 0, 0.065)));
  // Release: the ring drops around the peg onto the table.
  arm.command(to_command(arm.q(), core::GripperAction::kOpen));
  world.detach_ring();
  arm.step((10) * kMs);
  EXPECT_NEAR(arm.rings()[2].centre.z(), board().table_height + ring.minor_radius, 1e-15);
  EXPECT_NEAR((arm.rings()[2].centre.head<2>() - peg.base.head<2>()).norm(), 0, 1e-4);
}

}  // namespace

namespace {

TEST(RobotArm, TubeAlongTheFingersIsNotCaught) {
  // On the ring's +x side the tube runs along base y, i.e. along the closing direction.
  robot::SimulatedArm arm(kin(), board(), kReady);
  const scene::Ring ring = board().rings[1];
  const robot::Joints q = joints_for(ring.centre + Eigen::Vector3d(ring.major_radius, 0, 0), kReady);
  run_to(arm, to_command(q), 4000);
  arm.command(to_command(q, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  EXPECT_FALSE(arm.state().gripper_grasped);
  EXPECT_EQ(arm.held_ring(), -1);
}

}  // namespace

namespace {

TEST(RobotArm, MoveRingOnlyWhenLyingOnTheBoard) {
  robot::SimulatedArm arm(kin(), board(), kReady);
  const Eigen::Vector3d to(0.5, 0.1, board().rings[0].centre.z());
  EXPECT_TRUE(arm.move_ring(0, to));
  EXPECT_EQ(arm.rings()[0].centre, to);
  EXPECT_FALSE(arm.move_ring(7, Eigen::Vector3d(0.5, 0.1, 0.0)));
  EXPECT_FALSE(arm.move_ring(-1, Eigen::Vector3d(0.5, 0.1, 0.0)));
  EXPECT_FALSE(arm.move_ring(1, Eigen::Vector3d(std::nan(""), 0.1, 0.0)));
  // A held ring is not moved.
  const scene::Ring ring = board().rings[1];
  const robot::Joints q = joints_for(ring.centre + Eigen::Vector3d(0, ring.major_radius, 0), kReady);
  run_to(arm, to_command(q), 4000);
  arm.command(to_command(q, core::GripperAction::kClose));
  arm.step((1000) * kMs);
  ASSERT_EQ(arm.held_ring(), 1);
  const Eigen::Vector3d before = arm.rings()[1].centre;
  EXPECT_FALSE(arm.move_ring(1, Eigen::Vector3d(0.6, 0.0, 0.0)));
  EXPECT_EQ(arm.rings()[1].centre, before);
}

}  // namespace

TEST(RobotArm, AFarTargetIsApproachedOnTheStraightJointSegment) {
  // From rest, a target 1.2 rad away at the wrist and less elsewhere: the IK certified the straight
  // joint segment to it free, so the arm must stay on it (each joint on its own, the hand left it
  // by 13 cm and met a peg). On it: q - q0 parallel to the target's offset, at every millisecond.
  robot::SimulatedArm arm(kin(), board(), kReady);
  robot::Joints far = kReady;
  far[6] -= 1.2;
  far[5] += 0.3;
  far[0] += 0.15;
  const robot::Joints d = far - kReady;
  ASSERT_EQ(arm.command(to_command(far)), robot::RobotStatus::kOk);
  double worst = 0;
  for (int t = 0; t < 4000; ++t) {
    arm.step(1 * kMs);
    const robot::Joints e = arm.q() - kReady;
    const double along = e.dot(d) / d.squaredNorm();
    worst = std::max(worst, (e - along * d).cwiseAbs().maxCoeff());
  }
  // Within a milliradian (the discrete braking of the joints leaves 0.3 mrad), against 50 mrad and
  // more each joint on its own (below).
  EXPECT_LT(worst, 1e-3) << "largest joint distance from the segment, rad";
  for (int i = 0; i < 7; ++i) EXPECT_EQ(arm.q()[i], far[i]) << i;
  // Each joint on its own (synchronisation off), the same move leaves the segment.
  robot::ArmOptions own;
  own.synchronize_above = 1e9;
  robot::SimulatedArm free_arm(kin(), board(), kReady, own);
  ASSERT_EQ(free_arm.command(to_command(far)), robot::RobotStatus::kOk);
  double strayed = 0;
  for (int t = 0; t < 4000; ++t) {
    free_arm.step(1 * kMs);
    const robot::Joints e = free_arm.q() - kReady;
    const double along = e.dot(d) / d.squaredNorm();
    strayed = std::max(strayed, (e - along * d).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(strayed, 0.05);
}

TEST(SimPlant, AJointTargetAHairPastASoftLimitIsFollowedSaturated) {
  // An arm braking at its acceleration limit can stop microradians past a soft limit, and a path
  // leaving from there starts with a target as far past it. The arm refuses such a target
  // (SimulatedArm::command); the plant kept sending it, and the robot stood still for good. The
  // plant saturates its targets at the soft limits: the arm follows.
  robot::SimPlant plant(board(), Eigen::Vector3d(0.4, 0.0, 0.3));
  robot::Joints t = plant.q();
  t[0] += 0.2;
  t[6] = kin().soft_upper()[6] + 6e-6;
  robot::SimulatedArm arm(kin(), board(), plant.q());
  EXPECT_EQ(arm.command(to_command(t)), robot::RobotStatus::kRejectedLimits) << "the arm refuses the target as it is";
  for (int k = 0; k < 3000; ++k) {
    plant.command_joints(t, core::GripperAction::kNone, 0.08);
    plant.step(kMs);
  }
  EXPECT_NEAR(plant.q()[0], t[0], 1e-3) << "followed";
  EXPECT_NEAR(plant.q()[6], kin().soft_upper()[6], 1e-3);
  EXPECT_LE(plant.q()[6], kin().soft_upper()[6] + 1e-9) << "saturated at the soft limit";
}
