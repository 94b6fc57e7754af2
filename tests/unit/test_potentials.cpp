// Superquadric isopotential, static and dynamic potentials: analytic gradients against central
// finite differences, finiteness at/inside the surface, per-action radii; forcing-term basis
// against a direct evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "alloc_guard.hpp"
#include "surgauto/core/forcing_term.hpp"
#include "surgauto/core/obstacle_field.hpp"

using namespace surgauto::core;

namespace {

Superquadric random_shape(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Superquadric q;
  q.centre = Vec3(u(rng), u(rng), u(rng)) * 0.2;
  q.rotation = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
  q.semi_axes = Vec3(0.02 + 0.05 * std::abs(u(rng)), 0.02 + 0.05 * std::abs(u(rng)), 0.03 + 0.05 * std::abs(u(rng)));
  q.n = 1 + static_cast<int>(std::abs(u(rng)) * 2.99);
  q.m = q.n + static_cast<int>(std::abs(u(rng)) * 3.99);
  return q;
}

// A point outside the surface (C in [0.05, 3]).
Vec3 outside_point(const Superquadric& q, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  for (;;) {
    const Vec3 x = q.centre + Vec3(u(rng), u(rng), u(rng)) * 0.15;
    const double c = superquadric_isopotential(q, x);
    if (c > 0.05 && c < 3.0) return x;
  }
}

TEST(Superquadric, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    const Superquadric q = random_shape(rng);
    ASSERT_TRUE(q.valid());
    const Vec3 x = outside_point(q, rng);
    Vec3 g;
    Mat3 H;
    superquadric_isopotential(q, x, &g, &H);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Vec3 e = Vec3::Zero();
      e[i] = h;
      const double fd = (superquadric_isopotential(q, x + e) - superquadric_isopotential(q, x - e)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * (1 + std::abs(fd))) << "trial " << trial << " axis " << i;
      Vec3 gp, gm;
      superquadric_isopotential(q, x + e, &gp);
      superquadric_isopotential(q, x - e, &gm);
      const Vec3 col = (gp - gm) / (2 * h);
      for (int j = 0; j < 3; ++j)
        EXPECT_NEAR(H(j, i), col[j], 1e-5 * (1 + std::abs(col[j]))) << "trial " << trial;
    }
  }
}

TEST(Superquadric, SignMeansOutsideSurfaceInside) {
  Superquadric q = peg_superquadric(Vec3(0.5, 0, 0), 0.08, 0.03);
  EXPECT_LT(superquadric_isopotential(q, Vec3(0.5, 0, 0.05)), 0.0);
  EXPECT_NEAR(superquadric_isopotential(q, Vec3(0.53, 0, q.centre.z())), 0.0, 1e-12);
  EXPECT_GT(superquadric_isopotential(q, Vec3(0.6, 0, 0.05)), 0.0);
  EXPECT_DOUBLE_EQ(superquadric_isopotential(q, q.centre), -1.0);
  Vec3 g;
  Mat3 H;
  superquadric_isopotential(q, q.centre, &g, &H);  // on the axis: the guarded branch
  EXPECT_TRUE(all_finite(g));
  EXPECT_TRUE(all_finite(H));
}

class PotentialGradient : public ::testing::TestWithParam<double> {};

TEST_P(PotentialGradient, StaticAndDynamicForcesAreMinusTheGradient) {
  const double eta = GetParam();
  std::mt19937_64 rng(11 + static_cast<uint64_t>(eta * 10));
  std::uniform_real_distribution<double> u(-1, 1);
  for (const PotentialKind kind : {PotentialKind::kStatic, PotentialKind::kDynamic}) {
    PotentialParams p;
    p.kind = kind;
    p.eta = eta;
    p.beta = 1.0 + std::abs(u(rng)) * 2;
    p.max_force = 1e300;  // no saturation: compare the exact gradient
    for (int trial = 0; trial < 300; ++trial) {
      const Superquadric q = random_shape(rng);
      const Vec3 x = outside_point(q, rng);
      Vec3 g;
      superquadric_isopotential(q, x, &g);
      // velocity pointing at the obstacle (within 60 degrees of -grad C) so the dynamic term acts
      Vec3 vel = -g.normalized() * 0.3 + Vec3(u(rng), u(rng), u(rng)) * 0.1;
      bool clamped = true;
      const Vec3 phi = potential_force(q, p, x, vel, &clamped);
      EXPECT_FALSE(clamped);
      const double h = 1e-7;
      for (int i = 0; i < 3; ++i) {
        Vec3 e = Vec3::Zero();
        e[i] = h;
        const double fd = -(potential_value(q, p, x + e, vel) - potential_value(q, p, x - e, vel)) / (2 * h);
        EXPECT_NEAR(phi[i], fd, 2e-5 * (1 + std::abs(fd)))
            << "kind " << static_cast<int>(kind) << " eta " << eta << " trial " << trial << " axis " << i;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Etas, PotentialGradient, ::testing::Values(0.0, 0.5, 1.0, 2.0, 5.0));

TEST(Potential, FiniteAtAndInsideTheSurface) {
  const Superquadric q = peg_superquadric(Vec3(0.5, 0, 0), 0.08, 0.03);
  for (const PotentialKind kind : {PotentialKind::kStatic, PotentialKind::kDynamic}) {
    PotentialParams p;
    p.kind = kind;
    for (const Vec3& x : {Vec3(0.53, 0, 0.05), Vec3(0.51, 0.005, 0.05), q.centre, Vec3(0.5, 0, 0.1)}) {
      bool clamped = false;
      const Vec3 phi = potential_force(q, p, x, Vec3(-0.2, 0, 0), &clamped);
      EXPECT_TRUE(all_finite(phi));
      EXPECT_TRUE(clamped);
      EXPECT_TRUE(is_finite(potential_value(q, p, x, Vec3(-0.2, 0, 0))));
    }
  }
  // Static force points outward just inside the side surface.
  PotentialParams p;
  const Vec3 phi = potential_force(q, p, Vec3(0.525, 0, 0.05), Vec3::Zero());
  EXPECT_GT(phi.x(), 0.0);
}

TEST(ObstacleField, RadiusFollowsTheActionWithoutReallocation) {
  ObstacleField field;
  Obstacle peg;
  peg.shape = peg_superquadric(Vec3(0.5, 0, 0), 0.08, 0.006);
  peg.radius_by_action[1] = 0.03;  // MoveAndGrasp
  peg.radius_by_action[2] = 0.08;  // CarryAndLeave
  peg.enabled_by_action[3] = false;
  ASSERT_EQ(field.add(peg), Status::kOk);
  const Vec3 x(0.55, 0, 0.04);  // 5 cm from the axis
  if (surgauto::testing::AllocGuard::active()) {
    surgauto::testing::AllocGuard guard;
    field.set_action(1);
    const double c1 = field.min_isopotential(x);
    field.set_action(2);
    const double c2 = field.min_isopotential(x);
    EXPECT_EQ(guard.allocations(), 0);
    EXPECT_GT(c1, 0.0);  // outside the 3 cm potential
    EXPECT_LT(c2, 0.0);  // inside the 8 cm potential
  }
  field.set_action(0);
  EXPECT_DOUBLE_EQ(field.active_shape(0).semi_axes.x(), 0.006);
  field.set_action(3);
  EXPECT_FALSE(field.enabled(0));
  EXPECT_EQ(field.force(x, Vec3::Zero()), Vec3::Zero());
  EXPECT_EQ(field.set_action(kMaxActions), Status::kInvalidInput);
}

TEST(ObstacleField, CapacityAndValidation) {
  ObstacleField field;
  Obstacle o;
  o.shape = peg_superquadric(Vec3(0.5, 0, 0), 0.08, 0.006);
  for (int i = 0; i < kMaxObstacles; ++i) ASSERT_EQ(field.add(o), Status::kOk);
  EXPECT_EQ(field.add(o), Status::kCapacityExceeded);
  ObstacleField f2;
  o.shape.semi_axes.x() = -1;
  EXPECT_EQ(f2.add(o), Status::kInvalidInput);
  o.shape = peg_superquadric(Vec3(0.5, 0, 0), 0.08, 0.006);
  o.shape.m = 0;
  EXPECT_EQ(f2.add(o), Status::kInvalidInput);
}

TEST(ForcingBasis, BandedEvaluationEqualsTheDirectSum) {
  for (const int n : {2, 5, 10, 30, 50, 100}) {
    ForcingBasis basis;
    ASSERT_EQ(basis.configure(n, 3.0), Status::kOk);
    Eigen::Matrix<double, kMaxBasis, kDims> w = Eigen::Matrix<double, kMaxBasis, kDims>::Zero();
    std::mt19937_64 rng(n);
    std::normal_distribution<double> g(0, 1);
    for (int i = 0; i < n; ++i)
      for (int d = 0; d < 3; ++d) w(i, d) = g(rng);
    for (int k = 0; k <= 2000; ++k) {
      const double s = std::exp(-6.0 * k / 2000.0);  // well past the last centre
      long double num[3] = {0, 0, 0}, den = 0;
      for (int i = 0; i < n; ++i) {
        const long double d = s - basis.centre(i);
        const long double psi = std::exp(-static_cast<long double>(basis.width(i)) * d * d);
        den += psi;
        for (int c = 0; c < 3; ++c) num[c] += w(i, c) * psi;
      }
      const Vec3 f = basis.evaluate(s, w);
      for (int c = 0; c < 3; ++c) {
        const double ref = den > 0 ? static_cast<double>(num[c] / den * s) : 0.0;
        EXPECT_NEAR(f[c], ref, 1e-13 * (1 + std::abs(ref))) << "n " << n << " s " << s;
      }
    }
  }
  ForcingBasis b;
  EXPECT_EQ(b.configure(kMaxBasis + 1, 3.0), Status::kCapacityExceeded);
  EXPECT_EQ(b.configure(1, 3.0), Status::kInvalidInput);
}

}  // namespace
