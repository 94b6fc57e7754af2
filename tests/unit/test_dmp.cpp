// DMP learning and rollout: closed form, order of accuracy, reproduction, stop rule, goal change,
// obstacles, allocation-free stepping, determinism, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "alloc_guard.hpp"
#include "surgauto/core/dmp_learning.hpp"
#include "surgauto/core/dmp_rollout.hpp"

using namespace surgauto::core;

namespace {

DmpModel zero_model(int basis = 20) {
  DmpModel m;
  DmpParams p;
  p.basis_count = basis;
  EXPECT_EQ(m.configure(p), Status::kOk);
  return m;
}

// Closed form of eq. 1 with f = 0, phi = 0, v(0) = 0, per axis. With e = x - g, w = sqrt(K)/tau,
// l = alpha/tau, Delta = g - x0:  e'' + 2 w e' + w^2 e = -w^2 Delta exp(-l t).
double closed_form(double t, double x0, double g, double K, double alpha, double tau) {
  const double w = std::sqrt(K) / tau, l = alpha / tau, delta = g - x0;
  const double P = -w * w * delta / ((w - l) * (w - l));
  const double A = -delta - P;
  const double B = l * P + w * A;
  return g + (A + B * t) * std::exp(-w * t) + P * std::exp(-l * t);
}

double max_error_vs_closed_form(double dt, double t_end) {
  const DmpModel m = zero_model();
  DmpRollout r;
  RolloutConfig c;
  c.dt = dt;
  c.max_duration_factor = 10;
  EXPECT_EQ(r.configure(m, c), Status::kOk);
  const Vec3 x0(0.1, -0.2, 0.3), g(0.5, 0.1, 0.05);
  const double tau = 1.0;
  // Tolerance tiny so the stop rule does not end the comparison early.
  DmpModel m2 = m;
  m2.params.tolerance = 1e-9;
  EXPECT_EQ(r.configure(m2, c), Status::kOk);
  EXPECT_EQ(r.start(x0, g, tau), Status::kOk);
  double err = 0;
  const auto n = static_cast<int64_t>(std::llround(t_end / dt));
  for (int64_t k = 0; k < n; ++k) {
    EXPECT_TRUE(is_ok(r.step()));
    const double t = r.time();
    for (int i = 0; i < 3; ++i)
      err = std::max(err, std::abs(r.position()[i] - closed_form(t, x0[i], g[i], 1050.0, 3.0, tau)));
  }
  return err;
}

TEST(DmpRollout, ZeroForcingMatchesClosedForm) {
  const double err = max_error_vs_closed_form(0.01, 1.0);
  // RK4 at w dt = 0.32: the bound is the method's, confirmed by the order test below.
  EXPECT_LT(err, 2e-5);
}

TEST(DmpRollout, FourthOrderHalvingDtShrinksErrorSixteenfold) {
  // Asymptotic regime (w dt <= 0.16): the ratio of a 4th-order method tends to 2^4 = 16; a
  // 3rd-order one (the ERKStep FSAL trap) would give 8. At the paper's 10 ms (w dt = 0.32) the
  // ratio is still pre-asymptotic, around 19.
  const double e1 = max_error_vs_closed_form(0.005, 1.0);
  const double e2 = max_error_vs_closed_form(0.0025, 1.0);
  const double e3 = max_error_vs_closed_form(0.00125, 1.0);
  EXPECT_GT(e1 / e2, 14.5) << e1 << " " << e2;
  EXPECT_LT(e1 / e2, 18.0) << e1 << " " << e2;
  EXPECT_GT(e2 / e3, 15.0) << e2 << " " << e3;
  EXPECT_LT(e2 / e3, 17.0) << e2 << " " << e3;
  const double e0 = max_error_vs_closed_form(0.01, 1.0);
  EXPECT_GT(e0 / e1, 14.0) << e0 << " " << e1;
  EXPECT_LT(e0 / e1, 24.0) << e0 << " " << e1;
}

// A smooth, human-like demonstration: minimum-jerk from a to b with a lift bump in z.
struct Demo {
  std::vector<double> t, x;
};
Demo make_demo(const Vec3& a, const Vec3& b, double T, double lift, double rate = 200.0, double phase_skew = 0.0) {
  Demo d;
  const int n = static_cast<int>(std::round(T * rate)) + 1;
  for (int k = 0; k < n; ++k) {
    const double t = T * k / (n - 1);
    double u = t / T;
    u = u + phase_skew * u * (1 - u);  // speed variability
    const double mj = 10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5);
    Vec3 p = a + (b - a) * mj;
    p.z() += lift * 16 * u * u * (1 - u) * (1 - u);
    d.t.push_back(t);
    for (int i = 0; i < 3; ++i) d.x.push_back(p[i]);
  }
  return d;
}

TEST(DmpLearning, ReproducesItsDemonstrationWithinOneMillimetreRms) {
  const Demo demo = make_demo({0.4, 0.1, 0.05}, {0.6, -0.1, 0.1}, 2.0, 0.08);
  DmpModel m;
  DmpParams p;
  p.basis_count = 50;
  ASSERT_EQ(m.configure(p), Status::kOk);
  const DemonstrationView v{demo.t.data(), demo.x.data(), static_cast<int>(demo.t.size())};
  LearnReport rep;
  ASSERT_EQ(learn(m, {&v, 1}, &rep), Status::kOk);
  DmpRollout r;
  RolloutConfig c;
  c.dt = 0.005;  // on the demonstration's grid
  ASSERT_EQ(r.configure(m, c), Status::kOk);
  const Vec3 x0(demo.x[0], demo.x[1], demo.x[2]);
  const std::size_t last = demo.t.size() - 1;
  const Vec3 g(demo.x[3 * last], demo.x[3 * last + 1], demo.x[3 * last + 2]);
  ASSERT_EQ(r.start(x0, g, 2.0), Status::kOk);
  double se = 0;
  int count = 0;
  for (std::size_t k = 1; k < demo.t.size(); ++k) {
    const Status s = r.step();
    if (s == Status::kConverged) break;
    ASSERT_EQ(s, Status::kOk);
    const Vec3 ref(demo.x[3 * k], demo.x[3 * k + 1], demo.x[3 * k + 2]);
    se += (r.position() - ref).squaredNorm();
    ++count;
  }
  ASSERT_GT(count, 100);
  const double rms = std::sqrt(se / count);
  EXPECT_LT(rms, 1e-3) << "fit rms " << rep.fit_rms;
}

TEST(DmpLearning, ManyDemonstrationsGiveTheirCommonShapeNotTheLast) {
  // 15 demonstrations of one gesture with different starts, goals, durations and lift heights
  // (8 cm +- 2 cm). The learned DMP replayed for a new movement lifts by about the mean, not by
  // the last demonstration's lift.
  std::vector<Demo> demos;
  std::vector<DemonstrationView> views;
  for (int i = 0; i < 15; ++i) {
    const double lift = 0.06 + 0.04 * i / 14.0;  // last one: 0.10
    const Vec3 a(0.4 + 0.01 * i, 0.1 - 0.01 * i, 0.05);
    const Vec3 b = a + Vec3(0.2 + 0.005 * i, -0.2 + 0.004 * i, 0.0);
    demos.push_back(make_demo(a, b, 1.5 + 0.1 * i, lift * (b - a).norm() / 0.2828, 100.0, 0.1 * ((i % 3) - 1)));
  }
  for (auto& d : demos) views.push_back({d.t.data(), d.x.data(), static_cast<int>(d.t.size())});
  DmpModel m;
  ASSERT_EQ(m.configure(DmpParams{}), Status::kOk);
  ASSERT_EQ(learn(m, views), Status::kOk);
  EXPECT_EQ(m.demo_count, 15);
  DmpRollout r;
  ASSERT_EQ(r.configure(m), Status::kOk);
  const Vec3 x0(0.45, 0.05, 0.05), g(0.65, -0.15, 0.05);  // |d| = 0.2828: lift scale 1
  ASSERT_EQ(r.start(x0, g, 2.0), Status::kOk);
  double zmax = 0;
  while (r.step() == Status::kOk) zmax = std::max(zmax, r.position().z() - 0.05);
  EXPECT_NEAR(zmax, 0.08, 0.01);  // mean lift, far from the last demo's 0.10
}

TEST(DmpRollout, StopRuleFiresAtFivePercent) {
  const DmpModel m = zero_model();
  DmpRollout r;
  ASSERT_EQ(r.configure(m), Status::kOk);
  const Vec3 x0(0, 0, 0), g(0.3, 0.0, 0.0);
  ASSERT_EQ(r.start(x0, g, 1.0), Status::kOk);
  double prev = (r.position() - g).norm();
  Status s = Status::kOk;
  while (s == Status::kOk) {
    prev = (r.position() - g).norm();
    s = r.step();
  }
  ASSERT_EQ(s, Status::kConverged);
  EXPECT_LE((r.position() - g).norm(), 0.05 * 0.3);
  EXPECT_GT(prev, 0.05 * 0.3);
  EXPECT_EQ(r.step(), Status::kConverged);  // holds once converged
}

TEST(DmpRollout, StartEqualsGoalIsConvergedWithoutDivision) {
  const DmpModel m = zero_model();
  DmpRollout r;
  ASSERT_EQ(r.configure(m), Status::kOk);
  const Vec3 x0(0.2, 0.2, 0.2);
  EXPECT_EQ(r.start(x0, x0, 1.0), Status::kConverged);
  EXPECT_EQ(r.step(), Status::kConverged);
  EXPECT_TRUE(all_finite(r.position()));
  EXPECT_EQ(r.position(), x0);
}

TEST(DmpRollout, GoalChangeConvergesWithoutOvershoot) {
  const Demo demo = make_demo({0.4, 0.1, 0.05}, {0.6, -0.1, 0.05}, 2.0, 0.05);
  DmpModel m;
  ASSERT_EQ(m.configure(DmpParams{}), Status::kOk);
  const DemonstrationView v{demo.t.data(), demo.x.data(), static_cast<int>(demo.t.size())};
  ASSERT_EQ(learn(m, {&v, 1}), Status::kOk);
  for (const Vec3& shift : {Vec3(0.05, 0.03, 0.0), Vec3(-0.06, 0.0, 0.0), Vec3(0.0, -0.08, 0.02)}) {
    DmpRollout r;
    ASSERT_EQ(r.configure(m), Status::kOk);
    const Vec3 x0(0.4, 0.1, 0.05), g(0.6, -0.1, 0.05);
    ASSERT_EQ(r.start(x0, g, 2.0), Status::kOk);
    for (int k = 0; k < 80; ++k) ASSERT_EQ(r.step(), Status::kOk);
    const Vec3 g2 = g + shift;
    const Vec3 from = r.position();
    ASSERT_EQ(r.set_goal(g2), Status::kOk);
    const Vec3 dir = (g2 - from).normalized();
    double overshoot = 0, max_jump = 0;
    Vec3 prev = r.position();
    Status s = Status::kOk;
    while (s == Status::kOk) {
      s = r.step();
      overshoot = std::max(overshoot, (r.position() - g2).dot(dir));
      max_jump = std::max(max_jump, (r.position() - prev).norm());
      prev = r.position();
    }
    EXPECT_EQ(s, Status::kConverged);
    EXPECT_LE((r.position() - g2).norm(), 0.05 * (g2 - x0).norm());
    EXPECT_LE(overshoot, 0.05 * (g2 - x0).norm()) << shift.transpose();
    EXPECT_LT(max_jump, 0.01);  // continuous: < 1 cm per 10 ms step
  }
}

TEST(DmpRollout, PegOnTheStraightPathIsAvoided) {
  const DmpModel m = zero_model();  // straight-line DMP: the worst case for a peg in the way
  const Vec3 x0(0.35, 0.0, 0.03), g(0.65, 0.0, 0.03);
  for (const double radius : {0.03, 0.08}) {
    for (const PotentialKind kind : {PotentialKind::kStatic, PotentialKind::kDynamic}) {
      ObstacleField field;
      Obstacle peg;
      peg.shape = peg_superquadric(Vec3(0.5, 0.004, 0.0), 0.08, radius);
      ASSERT_EQ(field.add(peg), Status::kOk);
      PotentialParams pp;
      pp.kind = kind;
      ASSERT_EQ(field.set_params(pp), Status::kOk);
      DmpRollout r;
      ASSERT_EQ(r.configure(m), Status::kOk);
      ASSERT_EQ(r.start(x0, g, 2.0), Status::kOk);
      double cmin = INFINITY, deflection = 0;
      Status s = Status::kOk;
      while (s == Status::kOk) {
        s = r.step(&field);
        cmin = std::min(cmin, field.min_isopotential(r.position()));
        deflection = std::max(deflection, std::abs(r.position().y() - 0.004));
      }
      EXPECT_EQ(s, Status::kConverged) << "radius " << radius << " kind " << static_cast<int>(kind);
      EXPECT_GT(cmin, 0.0) << "radius " << radius << " kind " << static_cast<int>(kind);
      EXPECT_GT(deflection, radius);
    }
  }
}

TEST(DmpRollout, StartInsideAnObstacleReportsAndStaysFinite) {
  const DmpModel m = zero_model();
  ObstacleField field;
  Obstacle o;
  o.shape = peg_superquadric(Vec3(0.5, 0.0, 0.0), 0.08, 0.03);
  ASSERT_EQ(field.add(o), Status::kOk);
  DmpRollout r;
  ASSERT_EQ(r.configure(m), Status::kOk);
  ASSERT_EQ(r.start(Vec3(0.5, 0.01, 0.04), Vec3(0.7, 0.0, 0.04), 1.0), Status::kOk);
  const Status s = r.step(&field);
  EXPECT_EQ(s, Status::kInsideObstacle);
  // Bounded force, no leap: from rest, |dx| <= dt^2/2 (K|g - x| + K|g - x0| + max_force) / tau^2
  // = 0.5e-4 (210 + 210 + 500) = 4.6 cm.
  EXPECT_LT((r.position() - Vec3(0.5, 0.01, 0.04)).norm(), 0.046);
  EXPECT_NE(r.clamped_mask(), 0u);
  EXPECT_TRUE(all_finite(r.position()));
  EXPECT_TRUE(all_finite(r.velocity()));
}

TEST(DmpRollout, SteppingAllocatesNothing) {
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const Demo demo = make_demo({0.4, 0.1, 0.05}, {0.6, -0.1, 0.1}, 2.0, 0.08);
  DmpModel m;
  ASSERT_EQ(m.configure(DmpParams{}), Status::kOk);
  const DemonstrationView v{demo.t.data(), demo.x.data(), static_cast<int>(demo.t.size())};
  ASSERT_EQ(learn(m, {&v, 1}), Status::kOk);
  ObstacleField field;
  for (int i = 0; i < 3; ++i) {
    Obstacle o;
    o.shape = peg_superquadric(Vec3(0.5 + 0.05 * i, -0.1 + 0.1 * i, 0.0), 0.08, 0.006);
    o.radius_by_action[0] = 0.03;
    o.radius_by_action[1] = 0.08;
    ASSERT_EQ(field.add(o), Status::kOk);
  }
  DmpRollout r;
  ASSERT_EQ(r.configure(m), Status::kOk);
  int64_t allocations = 0;
  {
    surgauto::testing::AllocGuard guard;
    for (int rep = 0; rep < 3; ++rep) {
      field.set_action(rep % 2);
      r.start(Vec3(0.4, 0.1, 0.05), Vec3(0.6, -0.1, 0.1), 2.0);
      for (int k = 0; k < 300; ++k) {
        if (k == 100) r.set_goal(Vec3(0.62, -0.08, 0.1));
        if (r.step(&field) == Status::kConverged) break;
      }
    }
    allocations = guard.allocations();
  }
  EXPECT_EQ(allocations, 0);
}

TEST(DmpRollout, GuardSeesAllocations) {
  // The guard itself must be able to fail: configure() allocates (SUNDIALS set-up).
  if (!surgauto::testing::AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers";
  const DmpModel m = zero_model();
  DmpRollout r;
  surgauto::testing::AllocGuard guard;
  ASSERT_EQ(r.configure(m), Status::kOk);
  EXPECT_GT(guard.allocations(), 0);
}

std::vector<double> record(DmpRollout& r, const ObstacleField* field) {
  std::vector<double> out;
  r.start(Vec3(0.4, 0.1, 0.05), Vec3(0.6, -0.1, 0.1), 1.7);
  for (int k = 0; k < 400; ++k) {
    if (k == 50) r.set_goal(Vec3(0.58, -0.12, 0.12));
    const Status s = r.step(field);
    for (int i = 0; i < 3; ++i) {
      out.push_back(r.position()[i]);
      out.push_back(r.velocity()[i]);
    }
    if (s != Status::kOk && s != Status::kInsideObstacle) break;
  }
  return out;
}

TEST(DmpRollout, SameInputsSameBitsSideBySideAndAfterRestart) {
  const Demo demo = make_demo({0.4, 0.1, 0.05}, {0.6, -0.1, 0.1}, 2.0, 0.08);
  DmpModel m;
  ASSERT_EQ(m.configure(DmpParams{}), Status::kOk);
  const DemonstrationView v{demo.t.data(), demo.x.data(), static_cast<int>(demo.t.size())};
  ASSERT_EQ(learn(m, {&v, 1}), Status::kOk);
  ObstacleField field;
  Obstacle o;
  o.shape = peg_superquadric(Vec3(0.5, 0.0, 0.0), 0.08, 0.03);
  ASSERT_EQ(field.add(o), Status::kOk);
  DmpRollout a, b;
  ASSERT_EQ(a.configure(m), Status::kOk);
  ASSERT_EQ(b.configure(m), Status::kOk);
  const auto ra = record(a, &field);
  const auto rb = record(b, &field);
  const auto ra2 = record(a, &field);  // the same object after a restart
  ASSERT_EQ(ra.size(), rb.size());
  ASSERT_EQ(ra.size(), ra2.size());
  EXPECT_EQ(std::memcmp(ra.data(), rb.data(), ra.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(ra.data(), ra2.data(), ra.size() * sizeof(double)), 0);
}

TEST(DmpRollout, RejectsBadInput) {
  const DmpModel m = zero_model();
  DmpRollout r;
  EXPECT_EQ(r.step(), Status::kNotConfigured);
  ASSERT_EQ(r.configure(m), Status::kOk);
  EXPECT_EQ(r.step(), Status::kNotStarted);
  const double nan = std::nan("");
  EXPECT_EQ(r.start(Vec3(nan, 0, 0), Vec3(1, 0, 0), 1.0), Status::kInvalidInput);
  EXPECT_EQ(r.start(Vec3(0, 0, 0), Vec3(1, 0, 0), 0.0), Status::kInvalidInput);
  EXPECT_EQ(r.start(Vec3(0, 0, 0), Vec3(1, 0, 0), -1.0), Status::kInvalidInput);
  ASSERT_EQ(r.start(Vec3(0, 0, 0), Vec3(0.1, 0, 0), 1.0), Status::kOk);
  EXPECT_EQ(r.set_goal(Vec3(0, nan, 0)), Status::kInvalidInput);
  EXPECT_EQ(r.goal(), Vec3(0.1, 0, 0));  // unchanged
  RolloutConfig bad;
  bad.dt = 0;
  DmpRollout r2;
  EXPECT_EQ(r2.configure(m, bad), Status::kInvalidInput);
  DmpModel unconfigured;
  EXPECT_EQ(r2.configure(unconfigured), Status::kNotConfigured);
}

TEST(DmpRollout, StepLimitEndsARolloutThatCannotConverge) {
  DmpModel m = zero_model();
  m.params.tolerance = 1e-12;  // unreachable within the cap
  DmpRollout r;
  RolloutConfig c;
  c.max_duration_factor = 1.0;
  ASSERT_EQ(r.configure(m, c), Status::kOk);
  ASSERT_EQ(r.start(Vec3::Zero(), Vec3(0.3, 0, 0), 1.0), Status::kOk);
  Status s = Status::kOk;
  int n = 0;
  while (s == Status::kOk) { s = r.step(); ++n; }
  EXPECT_EQ(s, Status::kStepLimit);
  EXPECT_EQ(n, 100);
  EXPECT_EQ(r.step(), Status::kStepLimit);
}

TEST(DmpModel, ConfigureRejectsOutOfRangeParameters) {
  DmpModel m;
  DmpParams p;
  p.basis_count = kMaxBasis + 1;
  EXPECT_EQ(m.configure(p), Status::kCapacityExceeded);
  p.basis_count = kMaxBasis;
  EXPECT_EQ(m.configure(p), Status::kOk);
  p.basis_count = 1;
  EXPECT_EQ(m.configure(p), Status::kInvalidInput);
  p = DmpParams{};
  p.alpha = -1;
  EXPECT_EQ(m.configure(p), Status::kInvalidInput);
  p = DmpParams{};
  p.stiffness = Vec3(1050, 1000, 1050);  // anisotropic K breaks the similarity map
  EXPECT_EQ(m.configure(p), Status::kInvalidInput);
  p.invariance = Invariance::kNone;
  EXPECT_EQ(m.configure(p), Status::kOk);
}

TEST(DmpLearning, RejectsBadDemonstrations) {
  DmpModel m;
  ASSERT_EQ(m.configure(DmpParams{}), Status::kOk);
  const double t1[] = {0.0};
  const double x1[] = {0, 0, 0};
  DemonstrationView one{t1, x1, 1};
  LearnReport rep;
  EXPECT_EQ(learn(m, {&one, 1}, &rep), Status::kInvalidInput);
  EXPECT_EQ(rep.bad_demo, 0);
  const double t3[] = {0.0, 0.1, 0.1};
  const double x3[] = {0, 0, 0, 1, 1, 1, 2, 2, 2};
  DemonstrationView flat{t3, x3, 3};
  EXPECT_EQ(learn(m, {&flat, 1}, &rep), Status::kInvalidInput);
  EXPECT_EQ(rep.bad_sample, 2);
  const double t4[] = {0.0, 0.1, 0.2};
  const double x4[] = {0, 0, 0, 1, std::nan(""), 1, 2, 2, 2};
  DemonstrationView nan{t4, x4, 3};
  EXPECT_EQ(learn(m, {&nan, 1}, &rep), Status::kInvalidInput);
  EXPECT_EQ(rep.bad_sample, 1);
  const double x5[] = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  DemonstrationView still{t4, x5, 3};
  EXPECT_EQ(learn(m, {&still, 1}, &rep), Status::kInvalidInput);
  // Two samples is the minimum and works.
  const double t2[] = {0.0, 1.0};
  const double x2[] = {0, 0, 0, 1, 0, 0};
  DemonstrationView two{t2, x2, 2};
  EXPECT_EQ(learn(m, {&two, 1}, &rep), Status::kOk);
}

}  // namespace
