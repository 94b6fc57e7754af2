// Pose conversions (core/pose.hpp) against closed forms: the task's tool-down orientation, the
// finger heading, libfranka's column-major O_T_EE, the geometry_msgs/Pose layout, and the log /
// exp maps the set-point filter uses.
#include <gtest/gtest.h>

#include <cmath>

#include "surgauto/core/pose.hpp"
#include "surgauto/core/random.hpp"

using namespace surgauto::core;

namespace {

constexpr double kPi = 3.141592653589793;

TEST(Pose, ToolDownIsTheClosedFormRotation) {
  for (double h : {0.0, 0.3, -1.2, kPi / 2, 3.0, -3.1}) {
    const Mat3 r = tool_down(h).toRotationMatrix();
    const double c = std::cos(h), s = std::sin(h);
    EXPECT_NEAR(r(0, 0), -c, 1e-15);
    EXPECT_NEAR(r(1, 0), -s, 1e-15);
    EXPECT_NEAR(r(0, 1), -s, 1e-15);  // tool y, the closing axis: (-sin h, cos h, 0)
    EXPECT_NEAR(r(1, 1), c, 1e-15);
    EXPECT_NEAR(r(2, 2), -1.0, 1e-15);  // tool z straight down
    EXPECT_NEAR(std::remainder(finger_heading(tool_down(h)) - h, 2 * kPi), 0.0, 1e-14) << h;
  }
}

TEST(Pose, FrankaMatrixIsColumnMajorAndRoundTrips) {
  Pose p;
  p.position = Vec3(0.4, -0.1, 0.3);
  p.orientation = Quat(Eigen::AngleAxisd(kPi / 2, Vec3::UnitZ()));  // x -> y, y -> -x
  const auto m = to_franka_o_t_ee(p);
  // Column 0 is the image of x: (0, 1, 0); column 1 of y: (-1, 0, 0); translation in 12..14.
  EXPECT_NEAR(m[0], 0.0, 1e-15);
  EXPECT_NEAR(m[1], 1.0, 1e-15);
  EXPECT_NEAR(m[4], -1.0, 1e-15);
  EXPECT_NEAR(m[5], 0.0, 1e-15);
  EXPECT_EQ(m[12], 0.4);
  EXPECT_EQ(m[13], -0.1);
  EXPECT_EQ(m[14], 0.3);
  EXPECT_EQ(m[3], 0.0);
  EXPECT_EQ(m[15], 1.0);
  SplitMix64 g(7);
  for (int i = 0; i < 1000; ++i) {
    Pose q;
    q.position = Vec3(g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1));
    q.orientation = Quat(g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1)).normalized();
    const Pose back = from_franka_o_t_ee(to_franka_o_t_ee(q));
    EXPECT_EQ(back.position, q.position);
    EXPECT_LT(angle_between(back.orientation, q.orientation), 1e-12);
  }
}

TEST(Pose, PoseMessageHasTheGeometryMsgsLayout) {
  Pose p;
  p.position = Vec3(1, 2, 3);
  p.orientation = Quat(0.5, 0.5, -0.5, 0.5);  // w x y z
  const PoseMsg m = to_pose_msg(p);
  EXPECT_EQ(m.position.x, 1);
  EXPECT_EQ(m.position.z, 3);
  EXPECT_EQ(m.orientation.x, 0.5);
  EXPECT_EQ(m.orientation.y, -0.5);
  EXPECT_EQ(m.orientation.w, 0.5);
  const Pose back = from_pose_msg(m);
  EXPECT_LT(angle_between(back.orientation, p.orientation), 1e-15);
}

TEST(Pose, LogAndExpMapsAreInverse) {
  SplitMix64 g(3);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 axis = Vec3(g.uniform(-1, 1), g.uniform(-1, 1), g.uniform(-1, 1)).normalized();
    const double angle = i < 100 ? g.uniform(0, 1e-9) : g.uniform(0, kPi - 1e-6);
    const Vec3 w = axis * angle;
    const Vec3 back = rotation_vector(quaternion_exp(w));
    EXPECT_LT((back - w).norm(), 1e-12 * (1 + angle)) << angle;
    // The closed form: the rotation by the exp map turns the axis into itself and a perpendicular
    // vector by `angle`.
    const Vec3 perp = axis.unitOrthogonal();
    const Vec3 turned = quaternion_exp(w) * perp;
    EXPECT_NEAR(std::acos(std::clamp(turned.dot(perp), -1.0, 1.0)), angle, 1e-6);
  }
  // The shorter way round: q and -q give the same rotation vector.
  const Quat q = quaternion_exp(Vec3(0, 0, 2.0));
  EXPECT_LT((rotation_vector(Quat(-q.coeffs())) - Vec3(0, 0, 2.0)).norm(), 1e-14);
  EXPECT_NEAR(angle_between(tool_down(0.0), tool_down(0.5)), 0.5, 1e-14);
}

}  // namespace
