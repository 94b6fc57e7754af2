// One time base: the paper's task at 500 Hz, 1 kHz and 2 kHz, in the same physics world, runs the
// same actions in the same order, each beginning at the same time up to the decision quantum of
// full perception, with the same set-point path in time within each (compared at the instants the
// rates share), and places every ring within 1 % (plus that quantum) of the same transfer times; a
// run whose controller misses cycles (2-3 ms ticks) stays on time; the set-point stays within its
// speed, acceleration and jerk limits at every rate.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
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

struct Sample {
  int64_t t = 0;  ///< ns since the action began
  core::Vec3 p;
};
/// One action of the run as the controller's outputs show it: its name, when it began, its set-points.
struct Segment {
  std::string action;
  int64_t start = 0;
  std::vector<Sample> path;
};

struct RateRun {
  RunResult result;
  std::vector<Segment> segments;
  surgauto::testing::SetpointLimits limits;
};

// Every rate steps the same physics world: 0.5 ms steps (one a tick at 2 kHz, two at 1 kHz, four at
// 500 Hz), so what differs between the runs is the controller's rate alone.
constexpr double kPhysicsStep_s = 0.0005;

RateRun run_at(int hz, const std::vector<Fault>& faults = {}) {
  Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  sc.robot_hz = hz;
  sc.faults = faults;
  std::vector<std::string> out;
  RateRun r;
  RunOptions o;
  o.physics_step_s = kPhysicsStep_s;
  r.result = run_scenario(setup(), sc, o, nullptr, &out);
  for (const auto& l : out) {
    const auto s = surgauto::testing::parse_output_line(l);
    if (r.segments.empty() || r.segments.back().action != s.action) r.segments.push_back({s.action, s.time_ns, {}});
    r.segments.back().path.push_back({s.time_ns - r.segments.back().start, s.setpoint.position});
    r.limits.add(s.time_ns, s.setpoint);
  }
  return r;
}

const RateRun& reference() {
  static const RateRun r = run_at(1000);
  return r;
}

// A decision that waits on a full perception (a ring seen placed, seen again after it fell) is
// taken at the first full frame after the event: full_every / camera_hz apart (0.2 s for the paper
// scenario's 30 Hz and every 6th frame). On physics an event shifted by a fraction of a millisecond
// (a ring coming to rest) can land on either side of a full frame, so an action may begin one such
// period earlier or later at another rate; what must not differ is the motion within each action.
double full_perception_period_s() {
  const Scenario sc = load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
  return static_cast<double>(sc.full_perception_every) / sc.camera_hz;
}

// The same actions in the same order, each beginning within 1 % of the run's time plus one full
// perception period of the reference's, and within each the set-point path in time (relative to the
// action's start, at the instants both rates share) within `tolerance`; returns the largest distance.
double compare_actions(const RateRun& r, const RateRun& ref, const std::string& what, double tolerance) {
  EXPECT_EQ(r.segments.size(), ref.segments.size()) << what << ": the same number of actions";
  double worst = 0;
  std::size_t compared = 0, ref_samples = 0;
  const double slack = full_perception_period_s();
  for (std::size_t k = 0; k < std::min(r.segments.size(), ref.segments.size()); ++k) {
    const Segment& a = r.segments[k];
    const Segment& b = ref.segments[k];
    EXPECT_EQ(a.action, b.action) << what << ": action " << k;
    EXPECT_NEAR(core::seconds(a.start), core::seconds(b.start), 0.01 * core::seconds(b.start) + slack) << what << ": " << b.action << " " << k << " begins";
    std::map<int64_t, core::Vec3> at;
    for (const Sample& s : b.path) at[s.t] = s.p;
    double seg_worst = 0;
    int64_t seg_at = 0;
    for (const Sample& s : a.path) {
      const auto it = at.find(s.t);
      if (it == at.end()) continue;
      const double d = (s.p - it->second).norm();
      ++compared;
      if (d > seg_worst) {
        seg_worst = d;
        seg_at = s.t;
      }
    }
    EXPECT_LT(seg_worst, tolerance) << what << ": " << b.action << " " << k << " (begun at " << core::seconds(b.start) << " s): " << seg_worst
                                    << " m apart " << core::seconds(seg_at) << " s into it";
    worst = std::max(worst, seg_worst);
    ref_samples += b.path.size();
  }
  // Not a comparison of nothing: the instants both runs share are a good part of the reference's
  // (every other one at 500 Hz, all at 2 kHz, about 5 in 7 with missed cycles).
  EXPECT_GT(static_cast<double>(compared), 0.3 * static_cast<double>(ref_samples)) << what;
  std::printf("%s: %zu actions, %zu instants compared, largest distance %.2f mm\n", what.c_str(), r.segments.size(), compared, worst * 1e3);
  return worst;
}

class Rates : public ::testing::TestWithParam<int> {};

TEST_P(Rates, SameMotionInEveryActionAndTheSameActionsInTime) {
  const int hz = GetParam();
  const RateRun& ref = reference();
  ASSERT_TRUE(ref.result.success) << ref.result.reason;
  const RateRun r = run_at(hz);
  ASSERT_TRUE(r.result.success) << hz << " Hz: " << r.result.reason;
  const core::LimitSettings limits;
  EXPECT_EQ(r.limits.check(limits), "") << hz << " Hz";
  // Transfers (grasp start to the ring at rest on its peg): within 1 % and the decision quantum.
  for (std::size_t k = 0; k < ref.result.transfer_times.size(); ++k)
    EXPECT_NEAR(r.result.transfer_times[k], ref.result.transfer_times[k], 0.01 * ref.result.transfer_times[k] + full_perception_period_s())
        << hz << " Hz, ring " << k;
  // The DMP runs on the same 10 ms steps at every rate and the set-point filter is discretised at
  // the control rate; arrivals are judged on the measured arm, which reaches a target a tick apart
  // at different rates. What remains is millimetres, not a different path.
  compare_actions(r, ref, std::to_string(hz) + " Hz", 0.004);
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
    EXPECT_NEAR(r.result.transfer_times[k], ref.result.transfer_times[k], 0.01 * ref.result.transfer_times[k] + full_perception_period_s())
        << "ring " << k;
  // Within an action the set-point is where it would have been: a missed cycle's 3 ms tick carries
  // the motion on; a late robot would be centimetres behind.
  compare_actions(r, ref, "missed cycles", 0.004);
  std::size_t ticks = 0, ref_ticks = 0;
  for (const auto& s : r.segments) ticks += s.path.size();
  for (const auto& s : ref.segments) ref_ticks += s.path.size();
  EXPECT_LT(static_cast<double>(ticks), static_cast<double>(ref_ticks) * 0.8) << "about 2 in 7 ticks were missed";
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
