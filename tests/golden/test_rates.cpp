// One time base: the paper's task at 500 Hz, 1 kHz and 2 kHz follows the same set-point path in
// time (compared at the instants the rates share) and places every ring within 1 % of the same
// transfer times; a run whose controller misses cycles (2-3 ms ticks) stays on time; the set-point
// stays within its speed, acceleration and jerk limits at every rate.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "output_lines.hpp"
#include "scenario.hpp"
#include "setpoint_limits.hpp"
#include "simulation.hpp"

using namespace surgauto;
using namespace surgauto::harness;

namespace {

const LoopSetup& setup() {
  static const LoopSetup s = load_setup(harness::default_task_dir(SURGAUTO_FIXTURES_DIR), SURGAUTO_FIXTURES_DIR);
  return s;
}

struct RateRun {
  RunResult result;
  std::map<int64_t, core::Pose> path;  ///< set-point by time, every tick
  surgauto::testing::SetpointLimits limits;
};

RateRun run_at(int hz, const std::vector<Fault>& faults = {}) {
  Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  sc.robot_hz = hz;
  sc.faults = faults;
  std::vector<std::string> out;
  RateRun r;
  r.result = run_scenario(setup(), sc, RunOptions{}, nullptr, &out);
  for (const auto& l : out) {
    const auto s = surgauto::testing::parse_output_line(l);
    r.path[s.time_ns] = s.setpoint;
    r.limits.add(s.time_ns, s.setpoint);
  }
  return r;
}

const RateRun& reference() {
  static const RateRun r = run_at(1000);
  return r;
}

double largest_gap(const RateRun& a, const RateRun& b, int64_t* at) {
  double worst = 0;
  for (const auto& [t, p] : a.path) {
    const auto it = b.path.find(t);
    if (it == b.path.end()) continue;
    const double d = (p.position - it->second.position).norm();
    if (d > worst) {
      worst = d;
      *at = t;
    }
  }
  return worst;
}

class Rates : public ::testing::TestWithParam<int> {};

TEST_P(Rates, SamePathInTimeAndTransferTimesWithinOnePercent) {
  const int hz = GetParam();
  const RateRun& ref = reference();
  ASSERT_TRUE(ref.result.success) << ref.result.reason;
  const RateRun r = run_at(hz);
  ASSERT_TRUE(r.result.success) << hz << " Hz: " << r.result.reason;
  const core::LimitSettings limits;
  EXPECT_EQ(r.limits.check(limits), "") << hz << " Hz";
  for (std::size_t k = 0; k < ref.result.transfer_times.size(); ++k)
    EXPECT_NEAR(r.result.transfer_times[k], ref.result.transfer_times[k], 0.01 * ref.result.transfer_times[k])
        << hz << " Hz, ring " << k;
  int64_t at = 0;
  const double gap = largest_gap(r, ref, &at);
  // The DMP runs on the same 10 ms steps at every rate and the set-point filter is discretised at
  // the control rate; arrivals are judged on the measured arm, which the simulated arm (integrated
  // in 1 ms sub-steps) reaches a tick apart. What remains is millimetres, not a different path.
  EXPECT_LT(gap, 0.004) << hz << " Hz: largest distance " << gap << " m at t = " << core::seconds(at) << " s";
  // Shared instants: every 2 ms for 500 Hz, every ms for 2 kHz.
  EXPECT_GT(r.path.size(), 1000u);
}
INSTANTIATE_TEST_SUITE_P(Paper, Rates, ::testing::Values(500, 2000));

TEST(Rates, MissedCyclesKeepTheMotionOnTime) {
  // Every 7th cycle, 2 cycles in a row are missed (the next tick says 3 ms), all through the task.
  Fault f;
  f.kind = FaultKind::kMissedCycles;
  f.from = 0;
  f.to = 100;
  f.every = 7;
  f.length = 2;
  const RateRun r = run_at(1000, {f});
  ASSERT_TRUE(r.result.success) << r.result.reason;
  const RateRun& ref = reference();
  for (std::size_t k = 0; k < ref.result.transfer_times.size(); ++k)
    EXPECT_NEAR(r.result.transfer_times[k], ref.result.transfer_times[k], 0.01 * ref.result.transfer_times[k]) << "ring " << k;
  EXPECT_LT(r.result.ticks, ref.result.ticks * 0.8) << "about 2 in 7 ticks were missed";
  const core::LimitSettings limits;
  EXPECT_EQ(r.limits.check(limits), "");
}

TEST(Rates, ScenarioRatesOutsideTheControllersRangeAreRefused) {
  const std::string board =
      "board:\n  pegs: [{colour: red, base: [0.5, 0.2]}]\n  rings: [{colour: red, centre: [0.4, 0.1]}]\n";
  EXPECT_NO_THROW(parse_scenario(board + "rates: {robot_hz: 250}\n", "s.yaml"));
  EXPECT_NO_THROW(parse_scenario(board + "rates: {robot_hz: 4000}\n", "s.yaml"));
  EXPECT_THROW(parse_scenario(board + "rates: {robot_hz: 5000}\n", "s.yaml"), std::exception);
}

}  // namespace
