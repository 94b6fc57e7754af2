// The joint reference the physics arm's servos track (robot::JointReference): the velocity and
// acceleration limits on every sub-step, arrival, bad targets refused, a far target followed on the
// straight joint segment, determinism, no allocation per step.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "alloc_guard.hpp"
#include "surgauto/robot/joint_reference.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace {

constexpr int64_t kMs = 1000000;  // the reference steps by nanoseconds

using namespace surgauto;

const robot::RobotModel& model() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}
const robot::Kinematics& kin() {
  static const robot::Kinematics k(model());
  return k;
}

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

core::RobotCommand to_command(const robot::Joints& q) {
  core::RobotCommand c;
  for (int i = 0; i < 7; ++i) c.q_target[static_cast<std::size_t>(i)] = q[i];
  return c;
}

// Moves for max_ms, checking the limits every millisecond (speeds from the reference, accelerations
// as their change per millisecond).
void run_to(robot::JointReference& ref, const core::RobotCommand& c, int max_ms, const robot::ArmOptions& o = {}) {
  ASSERT_EQ(ref.command(c), robot::RobotStatus::kOk);
  robot::Joints prev_dq = ref.dq();
  for (int t = 0; t < max_ms; ++t) {
    ref.step(kMs);
    for (int i = 0; i < 7; ++i) {
      ASSERT_LE(std::abs(ref.dq()[i]), o.velocity_scale * kin().max_velocity()[i] * (1 + 1e-12)) << t << " " << i;
      ASSERT_LE(std::abs(ref.dq()[i] - prev_dq[i]) / 0.001, o.acceleration_scale * o.max_acceleration[i] * (1 + 1e-9)) << t << " " << i;
      ASSERT_GE(ref.q()[i], kin().hard_lower()[i]);
      ASSERT_LE(ref.q()[i], kin().hard_upper()[i]);
    }
    prev_dq = ref.dq();
  }
}

TEST(JointReference, FollowsTargetsWithinLimitsAndArrives) {
  robot::JointReference ref(kin(), kReady);
  // To the soft limits and back: a long motion with every joint moving.
  const robot::Joints far = kin().soft_upper();
  run_to(ref, to_command(far), 4000);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(ref.q()[i], far[i]) << i;
  for (int i = 0; i < 7; ++i) EXPECT_EQ(ref.dq()[i], 0.0);
  run_to(ref, to_command(kin().soft_lower()), 6000);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(ref.q()[i], kin().soft_lower()[i]);
}

TEST(JointReference, RejectsBadCommandsAndKeepsItsTarget) {
  robot::JointReference ref(kin(), kReady);
  core::RobotCommand c = to_command(kReady);
  c.q_target[3] = std::nan("");
  EXPECT_EQ(ref.command(c), robot::RobotStatus::kRejectedNonFinite);
  c = to_command(kReady);
  c.gripper_width = INFINITY;  // any field of the command
  EXPECT_EQ(ref.command(c), robot::RobotStatus::kRejectedNonFinite);
  c = to_command(kReady);
  c.q_target[3] = 0.5;  // above the joint 4 limits
  EXPECT_EQ(ref.command(c), robot::RobotStatus::kRejectedLimits);
  ref.step(100 * kMs);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(ref.q()[i], kReady[i]);
  EXPECT_EQ(ref.target(), kReady);
}

TEST(JointReference, AFarTargetIsApproachedOnTheStraightJointSegment) {
  // From rest, a target 1.2 rad away at the wrist and less elsewhere: the IK certified the straight
  // joint segment to it free, so the arm must stay on it (each joint on its own, the hand left it
  // by 13 cm and met a peg). On it: q - q0 parallel to the target's offset, at every millisecond.
  robot::Joints far = kReady;
  far[6] -= 1.2;
  far[5] += 0.3;
  far[0] += 0.15;
  const robot::Joints d = far - kReady;
  const auto worst_stray = [&](robot::JointReference& ref) {
    EXPECT_EQ(ref.command(to_command(far)), robot::RobotStatus::kOk);
    double worst = 0;
    for (int t = 0; t < 4000; ++t) {
      ref.step(kMs);
      const robot::Joints e = ref.q() - kReady;
      const double along = e.dot(d) / d.squaredNorm();
      worst = std::max(worst, (e - along * d).cwiseAbs().maxCoeff());
    }
    return worst;
  };
  robot::JointReference ref(kin(), kReady);
  // Within a milliradian (the discrete braking of the joints leaves 0.3 mrad), against 50 mrad and
  // more each joint on its own (below).
  EXPECT_LT(worst_stray(ref), 1e-3) << "largest joint distance from the segment, rad";
  for (int i = 0; i < 7; ++i) EXPECT_EQ(ref.q()[i], far[i]) << i;
  robot::ArmOptions own;
  own.synchronize_above = 1e9;  // each joint on its own
  robot::JointReference free_ref(kin(), kReady, own);
  EXPECT_GT(worst_stray(free_ref), 0.05);
}

TEST(JointReference, ATickLongerThanASubStepIsIntegratedInEqualSubSteps) {
  // 10 ms in one call and ten 1 ms calls: the same sub-steps, the same bytes.
  robot::Joints t = kReady;
  t[0] += 0.3;
  robot::JointReference a(kin(), kReady), b(kin(), kReady);
  ASSERT_EQ(a.command(to_command(t)), robot::RobotStatus::kOk);
  ASSERT_EQ(b.command(to_command(t)), robot::RobotStatus::kOk);
  for (int k = 0; k < 50; ++k) {
    a.step(10 * kMs);
    for (int j = 0; j < 10; ++j) b.step(kMs);
  }
  EXPECT_EQ(std::memcmp(a.q().data(), b.q().data(), sizeof(double) * 7), 0);
  EXPECT_EQ(std::memcmp(a.dq().data(), b.dq().data(), sizeof(double) * 7), 0);
  EXPECT_GT(a.q()[0], kReady[0] + 0.1) << "it moved";
}

TEST(JointReference, NoAllocationPerStep) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  robot::JointReference ref(kin(), kReady);
  robot::Joints t = kReady;
  t[1] += 0.4;
  t[6] -= 1.0;
  const core::RobotCommand c = to_command(t);
  surgauto::testing::AllocGuard guard;
  ref.command(c);
  for (int k = 0; k < 300; ++k) ref.step(10 * kMs);
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_TRUE(ref.q().allFinite());
}

}  // namespace
