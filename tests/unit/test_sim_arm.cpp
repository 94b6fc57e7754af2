// The arm as a dynamic body in the physics world: built from the project's RobotModel (the TCP
// from physics is the project's forward kinematics), held against gravity, tracking a joint
// trajectory, stopped by a peg it is driven into, deterministic, and refusing bad commands.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <mujoco/mujoco.h>

#include "surgauto/robot/kinematics.hpp"
#include "surgauto/sim/sim_world.hpp"
#include "test_sim_boards.hpp"

namespace surgauto::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// The TCP from the physics model against the project's own forward kinematics.
constexpr double kFkTolerance_m = 1e-6;
/// Held at a configuration under gravity for 1 s: the gravity compensation leaves no sag. (Without
/// it, kp 4000 N m/rad sags about 7 mrad under the Panda's ~30 N m of shoulder gravity torque.)
constexpr double kHoldTolerance_rad = 1e-5;
/// A minimum-jerk move of 0.3 rad in 1 s on every joint: the servos' lag (the inertial torque is
/// not fed forward: about M qdd / kp) stays under this.
constexpr double kTrackTolerance_rad = 5e-3;
/// How far an arm geom may sink into a peg it is driven into by a servo 0.3 rad off its target.
constexpr double kMaxPegDepth_m = 0.005;

const robot::RobotModel& panda() {
  static const robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  return model;
}

/// A board with one peg at `peg` (x, y) and no rings.
scene::Board board_with_peg(double x, double y) {
  scene::Board b;
  b.pegs = {testing::peg_at(x, y)};
  return b;
}

ArmJoints ready() { return ArmStart{}.q; }

/// Joints for a TCP at `p` with the ready pose's orientation (tool pointing down), by damped least
/// squares from the ready pose: test set-up, checked by forward kinematics where it is used.
ArmJoints solve_ik(const Eigen::Vector3d& p) {
  const robot::Kinematics k(panda());
  const Eigen::Matrix3d R = k.tcp(ready()).linear();
  ArmJoints q = ready();
  for (int it = 0; it < 500; ++it) {
    Eigen::Isometry3d tcp;
    robot::Jacobian J;
    k.tcp_and_jacobian(q, tcp, J);
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = p - tcp.translation();
    const Eigen::AngleAxisd aa(R * tcp.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    if (e.norm() < 1e-12) break;
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    ArmJoints step = J.transpose() * JJt.ldlt().solve(e);
    if (step.norm() > 0.2) step *= 0.2 / step.norm();
    q += step;
  }
  return q;
}

double max_abs(const ArmJoints& a) { return a.cwiseAbs().maxCoeff(); }

TEST(SimArm, TheModelHasTheRobotsLinksJointsShapesAndActuators) {
  const auto& robot = panda();
  SimWorld w(board_with_peg(0.5, 0.3), robot);
  const mjModel* m = w.model();
  ASSERT_TRUE(w.has_arm());
  // World, 7 links, 2 fingers, nothing else (no rings on this board).
  EXPECT_EQ(m->nbody, 1 + 7 + 2);
  EXPECT_EQ(m->njnt, 7 + 2);
  EXPECT_EQ(m->nq, 9);
  EXPECT_EQ(m->nu, 9);
  // Table, floor, one peg, and one geom per collision shape.
  EXPECT_EQ(m->ngeom, 3 + static_cast<int>(robot.shapes.size()));
  // Hinges with the hard limits, the finger slides 0 .. 4 cm.
  for (int j = 0; j < 7; ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, robot.joints[static_cast<size_t>(j)].name.c_str());
    ASSERT_GE(id, 0);
    EXPECT_EQ(m->jnt_type[id], mjJNT_HINGE);
    EXPECT_EQ(m->jnt_range[2 * id], robot.joints[static_cast<size_t>(j)].hard_lower);
    EXPECT_EQ(m->jnt_range[2 * id + 1], robot.joints[static_cast<size_t>(j)].hard_upper);
  }
  const int finger = mj_name2id(m, mjOBJ_JOINT, "finger_left");
  ASSERT_GE(finger, 0);
  EXPECT_EQ(m->jnt_type[finger], mjJNT_SLIDE);
  EXPECT_EQ(m->jnt_range[2 * finger + 1], 0.04);
  // Arm geoms collide with the world's bodies (contype 1), not with each other.
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0 && m->geom_contype[g] == 1) continue;  // table, floor, peg
    if (m->geom_contype[g] == 1) continue;
    EXPECT_EQ(m->geom_contype[g], 2);
    EXPECT_EQ(m->geom_conaffinity[g], 1);
  }
  // The Panda's links 1-7 and hand weigh about what the real ones do (18 kg).
  double mass = 0;
  for (int b = 1; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_GT(mass, 14.0);
  EXPECT_LT(mass, 22.0);
  std::printf("arm mass %.2f kg\n", mass);
}

TEST(SimArm, TheTcpFromPhysicsIsTheProjectsForwardKinematics) {
  const robot::Kinematics k(panda());
  const std::vector<ArmJoints> configs = {
      ready(),
      (ArmJoints() << 0.3, -0.2, 0.4, -1.8, 0.5, 1.9, -0.6).finished(),
      (ArmJoints() << -1.2, 0.7, -0.9, -2.5, 1.4, 2.8, 2.0).finished(),
      (ArmJoints() << 2.5, 1.5, 2.0, -0.2, -2.5, 0.1, -2.7).finished(),
  };
  for (const auto& q : configs) {
    ArmStart start;
    start.q = q;
    start.opening = 0.03;
    SimWorld w(board_with_peg(0.5, 0.3), panda(), start);
    const ArmState a = w.arm_state();
    const Eigen::Isometry3d fk = k.tcp(q);
    EXPECT_LT((a.tcp.translation() - fk.translation()).norm(), kFkTolerance_m) << q.transpose();
    EXPECT_LT((a.tcp.linear() - fk.linear()).norm(), kFkTolerance_m) << q.transpose();
    EXPECT_EQ(a.q, q);
    EXPECT_NEAR(a.finger_opening, 0.03, 1e-15);
  }
}

TEST(SimArm, HoldsItsConfigurationUnderGravity) {
  ArmStart start;
  start.q = (ArmJoints() << 0.3, 0.4, 0.2, -1.6, 0.1, 2.0, 0.5).finished();
  SimWorld w(board_with_peg(0.5, 0.3), panda(), start);
  const Eigen::Vector3d tcp0 = w.arm_state().tcp.translation();
  // Gravity is acting: the shoulder (joint 2) carries tens of N m, all of it compensated.
  const int shoulder = w.model()->jnt_dofadr[mj_name2id(w.model(), mjOBJ_JOINT, "panda_joint2")];
  ASSERT_EQ(w.step(w.settings().timestep_s), Status::kOk);
  EXPECT_GT(std::abs(w.data()->qfrc_bias[shoulder]), 10.0);
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    ASSERT_EQ(w.step(w.settings().timestep_s), Status::kOk) << w.last_error();
    worst = std::max(worst, max_abs(w.arm_state().q - start.q));
  }
  EXPECT_LT(worst, kHoldTolerance_rad);
  EXPECT_LT((w.arm_state().tcp.translation() - tcp0).norm(), 1e-5);
  std::printf("held: worst joint error %.3g rad\n", worst);
}

/// Tracks a minimum-jerk move of 0.3 rad on every joint in 1 s at the given physics step.
void expect_tracking(double timestep_s) {
  PhysicsSettings settings;
  settings.timestep_s = timestep_s;
  SimWorld w(board_with_peg(0.5, 0.3), panda(), ArmStart{}, settings);
  const ArmJoints q0 = ready();
  const ArmJoints delta = (ArmJoints() << 0.3, 0.3, -0.3, 0.3, 0.3, -0.3, 0.3).finished();
  const double T = 1.0, dt = w.settings().timestep_s;
  double worst = 0;
  const int n = static_cast<int>(std::lround(T / dt));
  for (int k = 1; k <= n + 100; ++k) {
    const double s = std::min(1.0, k * dt / T);
    const double pos = s * s * s * (10 - 15 * s + 6 * s * s), vel = s < 1 ? 30 * s * s * (1 - s) * (1 - s) / T : 0.0;
    const ArmJoints q = q0 + delta * pos, dq = delta * vel;
    ASSERT_EQ(w.set_joint_targets(q, dq), Status::kOk) << w.command_error();
    ASSERT_EQ(w.step(dt), Status::kOk) << w.last_error();
    worst = std::max(worst, max_abs(w.arm_state().q - q));
  }
  EXPECT_LT(worst, kTrackTolerance_rad);
  EXPECT_LT(max_abs(w.arm_state().q - (q0 + delta)), kHoldTolerance_rad * 10);
  // Where it ended, the TCP from physics is the forward kinematics of the measured joints.
  const robot::Kinematics k(panda());
  EXPECT_LT((w.arm_state().tcp.translation() - k.tcp(w.arm_state().q).translation()).norm(), kFkTolerance_m);
  std::printf("tracked at %g ms: worst joint error %.3g rad\n", timestep_s * 1e3, worst);
}

TEST(SimArm, TracksAMinimumJerkJointTrajectory) { expect_tracking(0.002); }
TEST(SimArm, TracksAMinimumJerkJointTrajectoryAtA1msAnd4msStep) {
  expect_tracking(0.001);
  expect_tracking(0.004);
}

TEST(SimArm, IsStoppedByAPegItIsDrivenInto) {
  // The closed fingers 3.5 cm over the table, the peg ahead; joint 1 is driven 0.5 rad round,
  // through the peg (0.25 rad along the arc, 11 cm: the hand reaches 9 cm ahead of its TCP).
  const robot::Kinematics k(panda());
  const ArmJoints qa = solve_ik({0.45, -0.05, 0.035});
  ASSERT_LT((k.tcp(qa).translation() - Eigen::Vector3d(0.45, -0.05, 0.035)).norm(), 1e-9);
  const double tcp_angle0 = std::atan2(-0.05, 0.45), radius = std::hypot(0.45, -0.05);
  const double peg_angle = tcp_angle0 + 0.25;
  ArmStart start;
  start.q = qa;
  start.opening = 0.0;
  SimWorld w(board_with_peg(radius * std::cos(peg_angle), radius * std::sin(peg_angle)), panda(), start);
  const double dt = w.settings().timestep_s;
  double deepest = 0, strongest = 0;
  bool robot_touched_peg = false;
  for (int n = 1; n <= 500; ++n) {
    const double s = std::min(1.0, n * dt / 0.6);
    ArmJoints q = qa, dq = ArmJoints::Zero();
    q[0] += 0.5 * s * s * s * (10 - 15 * s + 6 * s * s);
    dq[0] = s < 1 ? 0.5 * 30 * s * s * (1 - s) * (1 - s) / 0.6 : 0.0;
    ASSERT_EQ(w.set_joint_targets(q, dq), Status::kOk) << w.command_error();
    ASSERT_EQ(w.step(dt), Status::kOk) << w.last_error();
    for (const Contact& c : w.contacts()) {
      const bool robot1 = c.kind1 == BodyKind::kArm || c.kind1 == BodyKind::kPalm || c.kind1 == BodyKind::kPad;
      const bool robot2 = c.kind2 == BodyKind::kArm || c.kind2 == BodyKind::kPalm || c.kind2 == BodyKind::kPad;
      if ((robot1 && c.kind2 == BodyKind::kPeg) || (robot2 && c.kind1 == BodyKind::kPeg)) {
        robot_touched_peg = true;
        deepest = std::max(deepest, c.depth_m);
        strongest = std::max(strongest, c.normal_force_n);
      }
    }
  }
  EXPECT_TRUE(robot_touched_peg);
  EXPECT_GT(deepest, 0.0);
  EXPECT_GT(strongest, 1.0);
  EXPECT_LT(deepest, kMaxPegDepth_m);
  // The hand stopped on the near side of the peg: its TCP's angle about the base's z stays short
  // of the peg's, while the servo's target is 0.25 rad beyond it.
  const Eigen::Vector3d tcp = w.arm_state().tcp.translation();
  EXPECT_LT(std::atan2(tcp.y(), tcp.x()), peg_angle);
  std::printf("peg: deepest %.3g mm, strongest %.3g N, tcp angle %.4f (peg %.4f), joint 1 lag %.3f rad\n",
              deepest * 1e3, strongest, std::atan2(tcp.y(), tcp.x()), peg_angle, qa[0] + 0.5 - w.arm_state().q[0]);
}

/// A script for the determinism test: a joint move with the fingers closing, beside a ring.
std::vector<double> run_script(SimWorld& w) {
  const ArmJoints q0 = ready();
  const double dt = w.settings().timestep_s;
  w.set_finger_opening(0.01);
  for (int n = 1; n <= 400; ++n) {
    const double s = std::min(1.0, n * dt / 0.6);
    const ArmJoints q = q0 + (ArmJoints() << 0.2, 0.3, 0.0, 0.4, 0.0, -0.2, 0.3).finished() * (s * s * (3 - 2 * s));
    EXPECT_EQ(w.set_joint_targets(q, ArmJoints::Zero()), Status::kOk);
    EXPECT_EQ(w.step(dt), Status::kOk) << w.last_error();
  }
  return {w.qpos().begin(), w.qpos().end()};
}

TEST(SimArm, TwoRunsGiveBitIdenticalQpos) {
  const scene::Board board = testing::three_rings_at_rest();
  SimWorld a(board, panda()), b(board, panda());
  const auto qa = run_script(a), qb = run_script(b);
  ASSERT_EQ(qa.size(), qb.size());
  EXPECT_EQ(std::memcmp(qa.data(), qb.data(), qa.size() * sizeof(double)), 0);
  a.reset();
  const auto qa2 = run_script(a);
  EXPECT_EQ(std::memcmp(qa.data(), qa2.data(), qa.size() * sizeof(double)), 0);
  // The arm moved (the script is not a no-op).
  EXPECT_GT(max_abs(a.arm_state().q - ready()), 0.1);
}

TEST(SimArm, BadCommandsAreRefusedWithAClearError) {
  SimWorld w(board_with_peg(0.5, 0.3), panda());
  const ArmJoints q = ready();
  std::vector<double> six(q.data(), q.data() + 6), seven(q.data(), q.data() + 7);
  EXPECT_EQ(w.set_joint_targets(six), Status::kBadSize);
  EXPECT_EQ(w.command_error(), "set_joint_targets: 6 positions, the arm has 7 joints");
  EXPECT_EQ(w.set_joint_targets(seven, six), Status::kBadSize);
  EXPECT_NE(w.command_error().find("6 velocities"), std::string::npos);
  auto nan = seven;
  nan[3] = kNaN;
  EXPECT_EQ(w.set_joint_targets(nan), Status::kNonFiniteCommand);
  EXPECT_NE(w.command_error().find("joint 4 (panda_joint4) target is not finite"), std::string::npos) << w.command_error();
  auto far = seven;
  far[0] = 3.5;
  EXPECT_EQ(w.set_joint_targets(far), Status::kOutOfRange);
  EXPECT_NE(w.command_error().find("panda_joint1"), std::string::npos);
  auto fast = std::vector<double>(7, 0.0);
  fast[1] = 10.0;
  EXPECT_EQ(w.set_joint_targets(seven, fast), Status::kOutOfRange);
  EXPECT_EQ(w.set_hand_target({{0.5, 0, 0.2}, 0}), Status::kWrongWorld);
  // The refused targets were not taken: the arm holds where it was.
  ASSERT_EQ(w.step(0.2), Status::kOk);
  EXPECT_LT(max_abs(w.arm_state().q - q), kHoldTolerance_rad);
  EXPECT_TRUE(w.arm_state().q.allFinite());
  // Joint targets to the free-floating gripper's world.
  SimWorld g(board_with_peg(0.5, 0.3));
  EXPECT_EQ(g.set_joint_targets(seven), Status::kWrongWorld);
  EXPECT_FALSE(g.has_arm());
}

TEST(SimArm, ABadRobotModelOrStartThrowsNamingTheField) {
  auto error_of = [](auto&& f) -> std::string {
    try {
      f();
    } catch (const SimError& e) {
      return e.what();
    }
    return "";
  };
  const scene::Board board = board_with_peg(0.5, 0.3);
  ArmStart start;
  start.q[3] = 0.5;  // beyond joint 4's upper limit
  EXPECT_NE(error_of([&] { SimWorld w(board, panda(), start); }).find("arm start: q[3] (panda_joint4)"), std::string::npos);
  start = {};
  start.q[0] = kNaN;
  EXPECT_NE(error_of([&] { SimWorld w(board, panda(), start); }).find("arm start: q[0]"), std::string::npos);
  start = {};
  start.opening = 0.1;
  EXPECT_NE(error_of([&] { SimWorld w(board, panda(), start); }).find("arm start: opening"), std::string::npos);
  robot::RobotModel one_finger = panda();
  std::erase_if(one_finger.shapes, [](const robot::CollisionShape& c) { return c.link == "panda_rightfinger"; });
  EXPECT_NE(error_of([&] { SimWorld w(board, one_finger); }).find("exactly two finger links"), std::string::npos);
  robot::RobotModel bad_shape = panda();
  bad_shape.shapes[0].radius = kNaN;
  EXPECT_NE(error_of([&] { SimWorld w(board, bad_shape); }).find("shapes[0]"), std::string::npos);
  robot::RobotModel bad_mesh = panda();
  bad_mesh.shapes[0].type = robot::ShapeType::kMesh;
  EXPECT_NE(error_of([&] { SimWorld w(board, bad_mesh); }).find("at least 4 vertices"), std::string::npos);
}

TEST(SimArm, AMeshShapeBecomesItsConvexHull) {
  // Link 7's capsule replaced by a mesh: a cube of 4 cm side (8 vertices, 12 triangles).
  robot::RobotModel model = panda();
  auto mesh = std::make_shared<robot::MeshData>();
  for (int i = 0; i < 8; ++i) mesh->vertices.emplace_back(i & 1 ? 0.02 : -0.02, i & 2 ? 0.02 : -0.02, i & 4 ? 0.02 : -0.02);
  size_t k = 0;
  while (model.shapes[k].moving_frame != 7 || !model.shapes[k].slide_axis.isZero()) ++k;
  model.shapes[k].type = robot::ShapeType::kMesh;
  model.shapes[k].mesh = mesh;
  SimWorld w(board_with_peg(0.5, 0.3), model);
  const mjModel* m = w.model();
  ASSERT_EQ(m->nmesh, 1);
  EXPECT_EQ(m->mesh_vertnum[0], 8);
  const int g = mj_name2id(m, mjOBJ_GEOM, ("arm" + std::to_string(k)).c_str());
  ASSERT_GE(g, 0);
  EXPECT_EQ(m->geom_type[g], mjGEOM_MESH);
  // Its mass is the cube's at the arm's density.
  EXPECT_NEAR(m->geom_size[3 * g], 0.02, 1e-9);  // MuJoCo's half-size of the mesh's inertia box
  ASSERT_EQ(w.step(0.1), Status::kOk) << w.last_error();
}
}  // namespace
}  // namespace surgauto::sim
