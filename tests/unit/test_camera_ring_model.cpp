// Model fits and the grasp rule, against closed forms and synthetic exact points.
#include <random>

#include <gtest/gtest.h>

#include "alloc_guard.hpp"
#include "surgauto/camera/percept_json.hpp"
#include "surgauto/camera/ring_model.hpp"
#include "surgauto/core/percept.hpp"
#include "test_camera_layouts.hpp"

using namespace surgauto;
using namespace surgauto::camera;
using Eigen::Vector3d;

TEST(CameraRingModel, GraspRuleMatchesTheClosedFormForFlatRings) {
  std::mt19937_64 gen(1);
  std::uniform_real_distribution<double> ux(0.3, 0.7), uy(-0.2, 0.2);
  for (int i = 0; i < 2000; ++i) {
    const Vector3d c(ux(gen), i % 10 == 0 ? 0.0 : uy(gen), 0.006);
    const Vector3d g = grasp_point(c, Vector3d::UnitZ(), 0.03);
    const Vector3d truth = camera::testing::flat_ring_grasp(c, 0.03);
    ASSERT_LT((g - truth).norm(), 1e-8) << c.transpose();
    EXPECT_NEAR((g - c).norm(), 0.03, 1e-12);  // on the tube's centre circle
  }
  // Hand-checked cases: the paper board's rings.
  EXPECT_LT((grasp_point({0.42, 0.12, 0.006}, Vector3d::UnitZ(), 0.03) - Vector3d(0.42, 0.09, 0.006)).norm(), 1e-8);
  EXPECT_LT((grasp_point({0.42, 0.0, 0.006}, Vector3d::UnitZ(), 0.03) - Vector3d(0.39, 0.0, 0.006)).norm(), 1e-8);
  EXPECT_LT((grasp_point({0.42, -0.12, 0.006}, Vector3d::UnitZ(), 0.03) - Vector3d(0.42, -0.09, 0.006)).norm(), 1e-8);
}

TEST(CameraRingModel, GraspRuleIsContinuousAcrossTheXAxis) {
  // Moving a ring across y = 0 never makes the grasp point jump (the tie goes to the near side).
  Vector3d prev = grasp_point({0.5, -0.05, 0.006}, Vector3d::UnitZ(), 0.03);
  for (int i = 1; i <= 1000; ++i) {
    const Vector3d g = grasp_point({0.5, -0.05 + 1e-4 * i, 0.006}, Vector3d(0.01, -0.02, 1).normalized(), 0.03);
    EXPECT_LT((g - prev).norm(), 0.003) << i;
    prev = g;
  }
}

TEST(CameraRingModel, TorusFitRecoversATiltedRingFromExactPoints) {
  // Points on the upper half of a tilted torus, as a camera above it would see.
  const double R = 0.03, r = 0.006;
  const Vector3d c(0.5, 0.1, 0.04);
  const Vector3d a = Vector3d(0.2, -0.1, 1).normalized();
  const Vector3d u = a.unitOrthogonal(), w = a.cross(u);
  std::vector<Vector3d> pts;
  for (int i = 0; i < 60; ++i)
    for (int j = 0; j < 8; ++j) {
      const double th = 2 * M_PI * i / 60, ph = M_PI * (j + 0.5) / 8;  // tube angle 0..pi: the upper half
      const Vector3d radial = std::cos(th) * u + std::sin(th) * w;
      pts.push_back(c + (R + r * std::cos(ph)) * radial + r * std::sin(ph) * a);
    }
  const TorusFit fit = fit_torus(pts, R, r, true);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.centre - c).norm(), 1e-6);
  EXPECT_GT(fit.axis.dot(a), std::cos(1e-4));
  EXPECT_LT(fit.rms, 1e-7);
  EXPECT_NEAR(angular_coverage(pts, fit.centre, fit.axis), 1.0, 1e-12);
  // Half of the ring hidden: still found, and the coverage says so.
  std::vector<Vector3d> half;
  for (const auto& p : pts)
    if ((p - c).dot(u) > 0) half.push_back(p);
  const TorusFit hf = fit_torus(half, R, r, true);
  EXPECT_LT((hf.centre - c).norm(), 1e-5);
  EXPECT_NEAR(angular_coverage(half, hf.centre, hf.axis), 0.5, 0.07);
}

TEST(CameraRingModel, PegFitFromItsVisibleHalf) {
  const Vector3d base(0.6, -0.1, 0.0), eye(0.95, 0, 0.55);
  const double pr = 0.006, height = 0.08;
  std::vector<Vector3d> pts;
  const Vector3d toward = (eye - base).cwiseProduct(Vector3d(1, 1, 0)).normalized();
  // The part of the side the camera sees: up to the tangents from the eye, a little less than the
  // half facing it (the fit follows each point's ray, so a point the eye cannot see would not fit).
  const double visible = std::acos(pr / (eye - base).head<2>().norm()) - 1e-3;
  for (int i = 0; i < 20; ++i)
    for (int k = 0; k < 15; ++k) {
      const double th = std::atan2(toward.y(), toward.x()) + visible * (k / 7.0 - 1.0);
      pts.push_back(base + Vector3d(pr * std::cos(th), pr * std::sin(th), height * i / 20.0));
    }
  for (int k = 0; k < 10; ++k) pts.push_back(base + Vector3d(0.003 * std::cos(k), 0.003 * std::sin(k), height));
  const PegFit fit = fit_peg(pts, pr, eye);
  ASSERT_TRUE(fit.ok);
  EXPECT_LT((fit.top - (base + Vector3d(0, 0, height))).norm(), 1e-6);
}

TEST(CameraPercept, DefaultsSaySoAndCopiesDoNotAllocate) {
  core::Percept p;
  EXPECT_EQ(p.ring_count(), 0);
  EXPECT_EQ(p.peg_count(), 0);
  EXPECT_EQ(p.tracked_colour, core::kColourNone);
  EXPECT_FALSE(p.tracking_valid);
  for (const auto& r : p.rings) EXPECT_EQ(r.colour, core::kColourNone);
  // Flags are distinct single bits.
  const uint32_t flags[] = {core::kPerceptNoDepth,        core::kPerceptNoTable,        core::kPerceptRingMissing,
                            core::kPerceptPegMissing,     core::kPerceptUnknownObject,  core::kPerceptRingsTouching,
                            core::kPerceptRingPartial,    core::kPerceptTrackingLost,   core::kPerceptNoColour,
                            core::kPerceptPegsNotCalibrated};
  uint32_t all = 0;
  for (uint32_t f : flags) {
    EXPECT_EQ(f & (f - 1), 0u);
    EXPECT_EQ(all & f, 0u);
    all |= f;
  }
  EXPECT_EQ(percept_flag_names(all).find("no_depth"), 0u);
  EXPECT_NE(percept_flag_names(all).find("pegs_not_calibrated"), std::string::npos);
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting off under sanitizers";
  surgauto::testing::AllocGuard guard;
  core::Percept q = p;
  q.rings[2].found = true;
  q.missing |= core::kPerceptTrackingLost;
  const core::Percept r = q;
  EXPECT_EQ(r.ring_count() + (r.has(core::kPerceptTrackingLost) ? 1 : 0), 2);
  EXPECT_EQ(guard.allocations(), 0);
}
