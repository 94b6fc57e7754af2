// The physics world as the world side of the one plant (sim::PhysicsArm behind robot::SimPlant):
// the arm at rest holds its start, the measured state is the physics state's, a pushed ring moves
// by physics and stops against what it meets, the threaded verdict needs rest, faults refuse what
// they cannot do, and two plants stepped alike give the same bytes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/joint_reference.hpp"
#include "surgauto/robot/sim_plant.hpp"
#include "surgauto/sim/physics_arm.hpp"
#include "test_sim_boards.hpp"

namespace surgauto::sim {
namespace {

constexpr int64_t kMs = 1000000;

const robot::RobotModel& panda() {
  static const robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  return model;
}

/// The paper's board with the physics tests' pegs (5 mm, 8 cm), rings flat on the table.
scene::Board board() { return testing::three_rings_at_rest(); }

std::unique_ptr<robot::SimPlant> physics_plant(const scene::Board& b, PhysicsArmOptions o = {}) {
  o.physics.timestep_s = 0.001;  // one step per 1 ms tick, as surgauto run sets it at 1 kHz
  return std::make_unique<robot::SimPlant>(panda(), robot::load_skip_list(robot::default_skip_list_path(), &panda()), b,
                                           Eigen::Vector3d(0.4, 0.0, 0.3), robot::PlantOptions{}, physics_world(panda(), o));
}

void run_ms(robot::SimPlant& p, int ms) {
  core::Pose hold;
  hold.position = p.state().tcp_position;
  hold.orientation = p.state().tcp_orientation;
  for (int i = 0; i < ms; ++i) {
    p.command(hold, core::GripperAction::kNone, 0.08);
    p.step(kMs);
  }
}

TEST(SimPlant, PhysicsWorldIsTheWorldSideAndTheArmHoldsItsStart) {
  auto p = physics_plant(board());
  EXPECT_STREQ(p->arm().world_name(), "physics");
  const Eigen::Vector3d start = p->state().tcp_position;
  EXPECT_NEAR((start - Eigen::Vector3d(0.4, 0.0, 0.3)).norm(), 0.0, 1e-3);
  run_ms(*p, 1000);
  // Held against gravity by the servos and the compensation: the tool has not sagged.
  EXPECT_LT((p->state().tcp_position - start).norm(), 5e-4);
  EXPECT_EQ(p->state().time_ns, 1000 * kMs);
  const auto* arm = dynamic_cast<const PhysicsArm*>(&p->arm());
  ASSERT_NE(arm, nullptr);
  EXPECT_EQ(arm->physics_steps(), 1000);
  // The measured joints are the physics state's, not the reference's.
  const ArmState a = arm->world().arm_state();
  for (int j = 0; j < robot::kJoints; ++j) EXPECT_EQ(p->q()[j], a.q[j]);
  EXPECT_NEAR(p->state().gripper_width, 0.08, 1e-4);
  EXPECT_EQ(p->held_ring(), -1);
  EXPECT_TRUE(arm->fault_text().empty());
}

TEST(SimPlant, ACalibrationSlipMovesTheArmButNotWhatTheRobotReports) {
  // The missed-grasp fault: every set-point offset by 4 cm up. The arm goes there (the physics
  // state's tool rises), while the robot reports its tool where it believes it is: the set-point.
  auto p = physics_plant(board());
  core::Pose hold;
  hold.position = p->state().tcp_position;
  hold.orientation = p->state().tcp_orientation;
  p->set_tool_offset(Eigen::Vector3d(0, 0, 0.04));
  for (int i = 0; i < 1500; ++i) {
    p->command(hold, core::GripperAction::kNone, 0.08);
    p->step(kMs);
  }
  EXPECT_NEAR(p->state().tcp_position.z() - hold.position.z(), 0.04, 1e-3) << "the arm went to the offset set-point";
  EXPECT_NEAR((p->reported_state().tcp_position - hold.position).norm(), 0.0, 1e-3) << "it reports the set-point it was sent";
  p->set_tool_offset(Eigen::Vector3d::Zero());
  EXPECT_EQ(p->reported_state().tcp_position, p->state().tcp_position);
}

TEST(SimPlant, ATickStepsThePhysicsUntilItHasReachedTheTicksTime) {
  PhysicsArmOptions o;
  auto p = std::make_unique<robot::SimPlant>(panda(), robot::load_skip_list(robot::default_skip_list_path(), &panda()), board(),
                                             Eigen::Vector3d(0.4, 0.0, 0.3), robot::PlantOptions{}, physics_world(panda(), o));
  const auto* arm = dynamic_cast<const PhysicsArm*>(&p->arm());
  ASSERT_NE(arm, nullptr);
  ASSERT_EQ(o.physics.timestep_s, 0.002);
  p->step(3 * kMs);  // two 2 ms steps: the physics at 4 ms, the state read at 3 ms
  EXPECT_EQ(arm->physics_steps(), 2);
  EXPECT_EQ(p->state().time_ns, 3 * kMs);
  p->step(1 * kMs);  // the physics is there already: no step
  EXPECT_EQ(arm->physics_steps(), 2);
  EXPECT_EQ(p->state().time_ns, 4 * kMs);
  p->step(4 * kMs);  // two whole steps
  EXPECT_EQ(arm->physics_steps(), 4);
  EXPECT_EQ(p->state().time_ns, 8 * kMs);
}

// A 1 kHz controller over 2 ms physics steps: at the even milliseconds the state is the physics
// step's, the same bytes as a plant ticked every 2 ms; at the odd ones it lies halfway between its
// neighbours, so that the gripper's width, closing, is new at every tick.
TEST(SimPlant, ATickBetweenTwoStepsReadsTheStateInterpolatedAtItsTime) {
  PhysicsArmOptions o;
  ASSERT_EQ(o.physics.timestep_s, 0.002);
  const auto make = [&] {
    return std::make_unique<robot::SimPlant>(panda(), robot::load_skip_list(robot::default_skip_list_path(), &panda()), board(),
                                             Eigen::Vector3d(0.4, 0.0, 0.3), robot::PlantOptions{}, physics_world(panda(), o));
  };
  auto fast = make(), slow = make();
  core::Pose goal;
  goal.position = fast->state().tcp_position + Eigen::Vector3d(0.0, 0.02, -0.02);
  goal.orientation = fast->state().tcp_orientation;
  // One command for both (the gripper closes, the arm moves), then only ticks.
  fast->command(goal, core::GripperAction::kClose, 0.0);
  slow->command(goal, core::GripperAction::kClose, 0.0);
  constexpr int kTicks = 120;
  std::vector<core::RobotState> f(kTicks + 1), s(kTicks + 1);
  f[0] = fast->state();
  for (int ms = 1; ms <= kTicks; ++ms) {
    fast->step(kMs);
    f[static_cast<std::size_t>(ms)] = fast->state();
    if (ms % 2 == 0) {
      slow->step(2 * kMs);
      s[static_cast<std::size_t>(ms)] = slow->state();
      for (std::size_t r = 0; r < fast->rings().size(); ++r) EXPECT_EQ(fast->rings()[r].centre, slow->rings()[r].centre);
    }
  }
  for (int ms = 1; ms <= kTicks; ++ms) {
    const core::RobotState& now = f[static_cast<std::size_t>(ms)];
    EXPECT_EQ(now.time_ns, ms * kMs);
    if (ms > 2) {
      EXPECT_LT(now.gripper_width, f[static_cast<std::size_t>(ms - 1)].gripper_width) << "the width is new at every tick, " << ms << " ms";
    }
    if (ms % 2 == 0) {
      const core::RobotState& e = s[static_cast<std::size_t>(ms)];
      EXPECT_EQ(0, std::memcmp(now.q.data(), e.q.data(), sizeof now.q)) << ms << " ms";
      EXPECT_EQ(0, std::memcmp(now.dq.data(), e.dq.data(), sizeof now.dq)) << ms << " ms";
      EXPECT_EQ(now.tcp_position, e.tcp_position) << ms << " ms";
      EXPECT_EQ(now.gripper_width, e.gripper_width) << ms << " ms";
    } else if (ms < kTicks) {
      const core::RobotState& a = f[static_cast<std::size_t>(ms - 1)];
      const core::RobotState& b = f[static_cast<std::size_t>(ms + 1)];
      for (std::size_t j = 0; j < now.q.size(); ++j) EXPECT_NEAR(now.q[j], 0.5 * (a.q[j] + b.q[j]), 1e-12) << ms << " ms, joint " << j;
      EXPECT_LT((now.tcp_position - 0.5 * (a.tcp_position + b.tcp_position)).norm(), 1e-12) << ms << " ms";
      EXPECT_NEAR(now.gripper_width, 0.5 * (a.gripper_width + b.gripper_width), 1e-12) << ms << " ms";
      EXPECT_LT(now.tcp_orientation.angularDistance(a.tcp_orientation.slerp(0.5, b.tcp_orientation)), 1e-9) << ms << " ms";
    }
  }
  EXPECT_GT(f[0].gripper_width - f[kTicks].gripper_width, 1e-3) << "the fingers closed";
  EXPECT_GT((f[kTicks].tcp_position - f[0].tcp_position).norm(), 1e-4) << "the arm moved";
}

TEST(SimPlant, APushedRingSlidesToWhereItIsPushedAndStaysFlat) {
  auto p = physics_plant(board());
  const Eigen::Vector3d c0 = p->rings()[0].centre;
  const Eigen::Vector3d to = c0 + Eigen::Vector3d(0.0, 0.03, 0.0);
  ASSERT_TRUE(p->move_ring(0, to));
  // Not teleported: it is still where it was right after the push began.
  run_ms(*p, 1);
  EXPECT_LT((p->rings()[0].centre - c0).norm(), 1e-3);
  run_ms(*p, 1500);
  const scene::Ring& r = p->rings()[0];
  EXPECT_LT(std::hypot(r.centre.x() - to.x(), r.centre.y() - to.y()), 2e-3) << r.centre.transpose();
  EXPECT_GT(r.axis.z(), 0.999);  // still lying flat
  EXPECT_NEAR(r.centre.z(), c0.z(), 1e-3);
  // The other rings were not touched.
  EXPECT_LT((p->rings()[1].centre - board().rings[1].centre).norm(), 1e-3);
}

TEST(SimPlant, APushIntoAPegStopsAgainstIt) {
  scene::Board b = testing::one_peg_one_ring({0.5 + 0.03 + 0.006 + 0.005 + 0.01, 0.0, 0.006});  // 1 cm outside the peg
  auto p = physics_plant(b);
  // Pushed toward a centre on the peg's far side: the tube meets the peg and the ring stops there.
  ASSERT_TRUE(p->move_ring(0, {0.5 - 0.02, 0.0, 0.006}));
  run_ms(*p, 1500);
  const double d = std::hypot(p->rings()[0].centre.x() - 0.5, p->rings()[0].centre.y());
  EXPECT_GT(d, 0.03 + 0.006 + 0.005 - 0.002) << "the ring passed through the peg";
}

TEST(SimPlant, ThreadedOnlyWhenAroundItsPegAndAtRest) {
  scene::Board b = testing::one_peg_one_ring({0.5, 0.0, 0.006});  // lying around its peg
  b.rings.push_back(testing::ring_at({0.5, 0.15, 0.006}, scene::Colour::kGreen));
  b.pegs.push_back(testing::peg_at(0.35, 0.15, scene::Colour::kGreen));
  auto p = physics_plant(b);
  run_ms(*p, 100);
  EXPECT_FALSE(p->ring_placed(0)) << "at rest for 0.1 s only";
  run_ms(*p, 600);
  EXPECT_TRUE(p->ring_placed(0));
  EXPECT_FALSE(p->ring_placed(1)) << "the green ring lies 15 cm from its peg";
  EXPECT_EQ(p->rings_on_pegs(), 1);
  EXPECT_TRUE(p->arm().ring_on_peg(0, b.pegs[0]));
  EXPECT_FALSE(p->arm().ring_on_peg(0, b.pegs[1]));
}

TEST(SimPlant, FaultsRefuseWhatTheyCannotDo) {
  auto p = physics_plant(board());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p->move_ring(-1, {0.4, 0.0, 0.006}));
  EXPECT_FALSE(p->move_ring(3, {0.4, 0.0, 0.006}));
  EXPECT_FALSE(p->move_ring(0, {nan, 0.0, 0.006}));
  // Nothing held: a drop changes nothing (the grip keeps its force).
  p->drop_ring();
  run_ms(*p, 50);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_LT((p->rings()[i].centre - board().rings[i].centre).norm(), 1e-3);
}

TEST(SimPlant, TwoPlantsSteppedAlikeGiveTheSameBytes) {
  auto a = physics_plant(board()), b = physics_plant(board());
  for (auto* p : {a.get(), b.get()}) {
    p->move_ring(1, p->rings()[1].centre + Eigen::Vector3d(0.02, 0.0, 0.0));
    run_ms(*p, 300);
  }
  const auto qa = dynamic_cast<const PhysicsArm&>(a->arm()).world().qpos();
  const auto qb = dynamic_cast<const PhysicsArm&>(b->arm()).world().qpos();
  ASSERT_EQ(qa.size(), qb.size());
  EXPECT_EQ(std::memcmp(qa.data(), qb.data(), qa.size() * sizeof(double)), 0);
}

TEST(SimPlant, AJointTargetAHairPastASoftLimitIsFollowedSaturated) {
  // An arm braking at its acceleration limit can stop microradians past a soft limit, and a path
  // leaving from there starts with a target as far past it. The joint reference refuses such a
  // target; the plant kept sending it, and the robot stood still for good. The plant saturates its
  // targets at the soft limits: the arm follows.
  auto p = physics_plant(board());
  const robot::Kinematics& kin = p->world().kinematics();
  robot::Joints t = p->q();
  t[0] += 0.2;
  t[6] = kin.soft_upper()[6] + 6e-6;
  robot::JointReference ref(kin, p->q());
  core::RobotCommand c;
  for (int i = 0; i < 7; ++i) c.q_target[static_cast<std::size_t>(i)] = t[i];
  EXPECT_EQ(ref.command(c), robot::RobotStatus::kRejectedLimits) << "the reference refuses the target as it is";
  for (int k = 0; k < 3000; ++k) {
    p->command_joints(t, core::GripperAction::kNone, 0.08);
    p->step(kMs);
  }
  EXPECT_NEAR(p->q()[0], t[0], 2e-3) << "followed";
  EXPECT_NEAR(p->q()[6], kin.soft_upper()[6], 2e-3) << "to the soft limit";
}

TEST(SimPlant, APlantNeedsAWorld) {
  EXPECT_THROW(robot::SimPlant(panda(), robot::load_skip_list(robot::default_skip_list_path(), &panda()), board(),
                               Eigen::Vector3d(0.4, 0.0, 0.3), robot::PlantOptions{}, robot::PlantArmFactory{}),
               io::InputError);
}

}  // namespace
}  // namespace surgauto::sim
