// Forward kinematics and Jacobian of the URDF-loaded chain against the modified-DH table
// (independent: written from panda-and-camera.md, not from the URDF), finite differences, and
// no allocation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "alloc_guard.hpp"
#include "surgauto/core/controller_config.hpp"
#include "surgauto/core/pose.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace {

using namespace surgauto;
const double kPi = 3.14159265358979323846;

const robot::RobotModel& model() {
  static const robot::RobotModel m = robot::load_robot_model(robot::default_urdf_path());
  return m;
}

// Craig's convention: T(i-1 -> i) = RotX(alpha) TransX(a) RotZ(theta) TransZ(d).
Eigen::Isometry3d dh(double a, double d, double alpha, double theta) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.rotate(Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
  t.translate(Eigen::Vector3d(a, 0, 0));
  t.rotate(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, d));
  return t;
}

Eigen::Isometry3d dh_tcp(const robot::Joints& q) {
  const double a[8] = {0, 0, 0, 0.0825, -0.0825, 0, 0.088, 0};
  const double d[8] = {0.333, 0, 0.316, 0, 0.384, 0, 0, 0.107};
  const double al[8] = {0, -kPi / 2, kPi / 2, kPi / 2, -kPi / 2, kPi / 2, kPi / 2, 0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) t = t * dh(a[i], d[i], al[i], i < 7 ? q[i] : 0.0);
  // Hand: flange turned -pi/4 about z; TCP 0.1034 along the hand's z.
  t.rotate(Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ()));
  t.translate(Eigen::Vector3d(0, 0, 0.1034));
  return t;
}

int count_from_env(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

robot::Joints random_q(std::mt19937_64& g, const robot::Kinematics& k) {
  robot::Joints q;
  for (int i = 0; i < 7; ++i) {
    std::uniform_real_distribution<double> u(k.hard_lower()[i], k.hard_upper()[i]);
    q[i] = u(g);
  }
  return q;
}

TEST(RobotKinematics, MatchesTheModifiedDhTable) {
  const robot::Kinematics k(model());
  const int n = count_from_env("SURGAUTO_FK_COUNT", 5000);
  const uint64_t seed = static_cast<uint64_t>(count_from_env("SURGAUTO_FK_SEED", 7));
  std::mt19937_64 g(seed);
  double worst_p = 0, worst_r = 0;
  for (int c = 0; c < n; ++c) {
    const robot::Joints q = random_q(g, k);
    const Eigen::Isometry3d a = k.tcp(q), b = dh_tcp(q);
    const double ep = (a.translation() - b.translation()).norm();
    const double er = (a.linear() - b.linear()).cwiseAbs().maxCoeff();
    worst_p = std::max(worst_p, ep);
    worst_r = std::max(worst_r, er);
    ASSERT_LT(ep, 1e-9) << "case " << c << " q = " << q.transpose();
    ASSERT_LT(er, 1e-9) << "case " << c << " q = " << q.transpose();
  }
  RecordProperty("worst_position_m", std::to_string(worst_p));
}

TEST(RobotKinematics, PublishedFigureAtZero) {
  const robot::Kinematics k(model());
  robot::Frames f;
  k.frames(robot::Joints::Zero(), f);
  // Flange (after the fixed 0.107) at (0.088, 0, 0.926) at q = 0.
  const Eigen::Vector3d flange = f[7] * Eigen::Vector3d(0, 0, 0.107);
  EXPECT_NEAR((flange - Eigen::Vector3d(0.088, 0, 0.926)).norm(), 0, 1e-12);
  EXPECT_NEAR((k.tcp(robot::Joints::Zero()).translation() - Eigen::Vector3d(0.088, 0, 0.926 - 0.1034)).norm(), 0, 1e-12);
}

// The controller's motion.heading_reference is the wrist's middle: with joint 7 at the middle of its
// range and the arm unturned (joints 3 and 5 at 0, the tool pointing straight down), the fingers'
// closing axis points at (azimuth of the tool + heading_reference), from the published DH table (not
// the URDF) over azimuths and reaches. A reference at the ready pose's heading instead (pi, joint 7 at
// pi/4) put the model's wrist room a quarter of a half turn off the joint's: Monte Carlo seed 24122031
// episode 355 turned joint 7 into its limit.
TEST(RobotKinematics, TheHeadingReferenceIsTheWristsMiddle) {
  const robot::Kinematics k(model());
  const double mid7 = 0.5 * (k.hard_lower()[6] + k.hard_upper()[6]);
  EXPECT_NEAR(mid7, 0.0, 1e-9);  // the Panda's joint 7: +-2.8973
  const double ref = core::ControllerSettings{}.motion.heading_reference;
  int cases = 0;
  for (const double azimuth : {-1.6, -0.8, -0.2, 0.0, 0.4, 1.1, 1.9})
    for (const auto& [q2, q4] : {std::pair{-kPi / 4, -3 * kPi / 4}, std::pair{0.3, -2.0}, std::pair{0.7, -1.6}, std::pair{-0.3, -2.8}}) {
      robot::Joints q;
      q << azimuth, q2, 0.0, q4, 0.0, q2 - q4, mid7;
      const Eigen::Isometry3d t = dh_tcp(q);
      ASSERT_NEAR(t.linear().col(2).z(), -1.0, 1e-9) << "the tool points down";
      const double bearing = std::atan2(t.translation().y(), t.translation().x());
      const double h = core::finger_heading(core::Quat(t.linear()));
      EXPECT_NEAR(std::remainder(h - bearing - ref, 2 * kPi), 0.0, 1e-9) << "azimuth " << azimuth << ", q2 " << q2;
      // And joint 7 turns the heading the other way, one for one (what MotionPlan::wrist_way assumes
      // of the wrist's room: ref +- pi is joint 7 at -+pi, beyond its +-2.8973 by 0.24 rad).
      robot::Joints qt = q;
      qt[6] = mid7 + 0.5;
      const double ht = core::finger_heading(core::Quat(dh_tcp(qt).linear()));
      EXPECT_NEAR(std::remainder(ht - h + 0.5, 2 * kPi), 0.0, 1e-9);
      ++cases;
    }
  EXPECT_EQ(cases, 28);
}

TEST(RobotKinematics, JacobianMatchesFiniteDifferences) {
  const robot::Kinematics k(model());
  std::mt19937_64 g(11);
  const double h = 1e-6;
  for (int c = 0; c < 200; ++c) {
    const robot::Joints q = random_q(g, k);
    Eigen::Isometry3d t;
    robot::Jacobian j;
    k.tcp_and_jacobian(q, t, j);
    ASSERT_LT((t.matrix() - k.tcp(q).matrix()).cwiseAbs().maxCoeff(), 1e-15);
    for (int i = 0; i < 7; ++i) {
      robot::Joints qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d tp = k.tcp(qp), tm = k.tcp(qm);
      const Eigen::Vector3d v = (tp.translation() - tm.translation()) / (2 * h);
      const Eigen::AngleAxisd w(tp.linear() * tm.linear().transpose());
      const Eigen::Vector3d omega = w.axis() * w.angle() / (2 * h);
      ASSERT_LT((v - j.block<3, 1>(0, i)).norm(), 1e-7) << "case " << c << " joint " << i;
      ASSERT_LT((omega - j.block<3, 1>(3, i)).norm(), 1e-7) << "case " << c << " joint " << i;
    }
  }
}

TEST(RobotKinematics, NoAllocationPerCall) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting off under sanitizers";
  const robot::Kinematics k(model());
  robot::Joints q = robot::Joints::Constant(0.3);
  Eigen::Isometry3d t;
  robot::Jacobian j;
  double sink = 0;
  surgauto::testing::AllocGuard guard;
  for (int c = 0; c < 1000; ++c) {
    q[c % 7] += 1e-3;
    k.tcp_and_jacobian(q, t, j);
    sink += t.translation().x() + j(0, 0);
  }
  EXPECT_EQ(guard.allocations(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace

namespace {

TEST(RobotKinematics, JointConversionsRoundTrip) {
  surgauto::core::JointVector a{0.1, -0.2, 0.3, -1.4, 0.5, 1.6, -0.7};
  const surgauto::robot::Joints q = surgauto::robot::to_joints(a);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(q[i], a[static_cast<std::size_t>(i)]);
  EXPECT_EQ(surgauto::robot::to_joint_vector(q), a);
}

}  // namespace
