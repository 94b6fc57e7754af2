// The set-point filter (core/safety_filter.hpp): whatever the desired pose does (steps, random
// walks, turns of half a revolution) and whatever the tick's period (250 us .. 20 ms, mixed), the
// finite differences of its output stay within the speed, acceleration and jerk limits, it settles
// on a still target, and a brake from full speed comes to rest within the limits and a distance
// bounded by v^2 / 2a + v a / j.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

#include "setpoint_limits.hpp"
#include "surgauto/core/random.hpp"
#include "surgauto/core/safety_filter.hpp"

using namespace surgauto;
using namespace surgauto::core;

namespace {

int64_t env_int(const char* name, int64_t fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoll(v) : fallback;
}

TEST(SafetyFilter, StartsWhereTheRobotIs) {
  LimitSettings l;
  SafetyFilter f;
  f.configure(l);
  Pose measured{Vec3(0.3, 0.1, 0.2), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()))};
  f.reset(measured);
  f.track(Pose{Vec3(0.5, 0, 0), Quat::Identity()}, 0.0);  // a first tick moves nothing
  EXPECT_EQ(f.pose().position, measured.position);
  EXPECT_LT(angle_between(f.pose().orientation, measured.orientation), 1e-15);
}

TEST(SafetyFilter, StepsOfDesiredPoseStayWithinTheLimitsAndSettle) {
  LimitSettings l;
  SafetyFilter f;
  f.configure(l);
  f.reset(Pose{Vec3::Zero(), tool_down(0.0)});
  const Pose target{Vec3(0.3, -0.2, 0.1), tool_down(3.0)};  // 30 cm and most of a half turn away
  surgauto::testing::SetpointLimits m;
  int64_t t = 0;
  m.add(t, f.pose());
  for (int k = 0; k < 4000; ++k) {
    f.track(target, 0.001);
    t += 1000000;
    m.add(t, f.pose());
  }
  EXPECT_EQ(m.check(l), "");
  EXPECT_LT((f.pose().position - target.position).norm(), 1e-9);
  EXPECT_LT(angle_between(f.pose().orientation, target.orientation), 1e-9);
  EXPECT_GT(m.speed, 0.9 * l.max_speed) << "a long step runs near the speed limit";
}

TEST(SafetyFilter, RandomDesiredPathsAtMixedPeriodsStayWithinTheLimits) {
  // Seeded; SURGAUTO_FILTER_SEED / SURGAUTO_FILTER_CASES to run others or more.
  const uint64_t seed = static_cast<uint64_t>(env_int("SURGAUTO_FILTER_SEED", 1));
  const int cases = static_cast<int>(env_int("SURGAUTO_FILTER_CASES", 40));
  for (int c = 0; c < cases; ++c) {
    SplitMix64 g(seed * 1000 + static_cast<uint64_t>(c));
    LimitSettings l;
    SafetyFilter f;
    f.configure(l);
    f.reset(Pose{Vec3::Zero(), tool_down(0.0)});
    surgauto::testing::SetpointLimits m;
    int64_t t = 0;
    m.add(t, f.pose());
    Pose d{Vec3::Zero(), tool_down(0.0)};
    Vec3 vel = Vec3::Zero();
    for (int k = 0; k < 3000; ++k) {
      // The period: mostly nominal, sometimes a missed cycle or another rate.
      const double u = g.uniform();
      const int64_t period = u < 0.7 ? 1000000 : u < 0.8 ? 250000 : u < 0.9 ? 3000000 : static_cast<int64_t>(g.uniform(1e5, 2e7));
      const double dt = static_cast<double>(period) / 1e9;
      // The desired pose: a random walk of velocity, sometimes a jump of several cm or a turn.
      vel += Vec3(g.normal(), g.normal(), g.normal()) * 0.5 * dt;
      vel = vel.norm() > 0.8 ? Vec3(vel * (0.8 / vel.norm())) : vel;
      d.position += vel * dt;
      if (g.uniform() < 0.002) d.position += Vec3(g.uniform(-0.1, 0.1), g.uniform(-0.1, 0.1), g.uniform(-0.1, 0.1));
      if (g.uniform() < 0.003) d.orientation = tool_down(g.uniform(-3.1, 3.1));
      if (g.uniform() < 0.01) f.brake(dt); else f.track(d, dt);
      t += period;
      m.add(t, f.pose());
    }
    const std::string bad = m.check(l);
    EXPECT_EQ(bad, "") << "case " << c << " (SURGAUTO_FILTER_SEED=" << seed << ")";
  }
}

TEST(SafetyFilter, BrakeFromFullSpeedStopsWithinTheLimitsAndABoundedDistance) {
  for (const int64_t period : {250000, 1000000, 2000000, 4000000}) {
    LimitSettings l;
    SafetyFilter f;
    f.configure(l);
    f.reset(Pose{Vec3::Zero(), tool_down(0.0)});
    const double dt = static_cast<double>(period) / 1e9;
    // Run at speed toward a far target, then brake.
    int64_t t = 0;
    for (int k = 0; k * dt < 0.5; ++k) {
      f.track(Pose{Vec3(2.0, 0, 0), tool_down(0.0)}, dt);
      t += period;
    }
    const double v0 = f.velocity().norm();
    ASSERT_GT(v0, 0.9 * l.max_speed);
    surgauto::testing::SetpointLimits m;
    m.add(t, f.pose());
    const Vec3 from = f.pose().position;
    int steps = 0;
    while (!f.at_rest() && steps < 100000) {
      f.brake(dt);
      t += period;
      m.add(t, f.pose());
      ++steps;
    }
    EXPECT_TRUE(f.at_rest()) << period;
    EXPECT_EQ(m.check(l), "") << period;
    const double bound = v0 * v0 / (2 * l.max_acceleration) + v0 * l.max_acceleration / l.max_jerk + v0 * dt;
    EXPECT_LT((f.pose().position - from).norm(), bound) << period;
    EXPECT_LT(steps * dt, 1.0) << "stops within a second";
  }
}

}  // namespace
