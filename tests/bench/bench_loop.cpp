// The core's tick, Controller::step, fed the inputs of a whole recorded session
// (fixtures/tasks/peg_and_ring/sessions/paper.session.txt.zst: the paper's task, 3 rings, every tick at 1 kHz).
//
//   BM_SessionTick   -- every tick of the session timed on its own (manual time: the sum of the
//                       step times); counters give the per-tick distribution over all iterations:
//                       median, p99, p99.9 and max in ns, overall and for the ticks in the DMP phase.
//   BM_DmpPhaseTick  -- the tick at 1 kHz in a steady DMP phase: the longest stretch of the session
//                       in MotionPhase::kDmp stepped over and over (the core is reset and replayed
//                       to the stretch's start, untimed, when the stretch runs out); one DMP
//                       integration step every 10 ms (kDmpStepNs), interpolation in between.
// The per-tick timer (steady_clock, vDSO) costs about 20-30 ns per reading pair and is included.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <map>

#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/core/safety_filter.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/session/session.hpp"
#include "surgauto/core/controller.hpp"

namespace {

using namespace surgauto;
using Clock = std::chrono::steady_clock;

struct Recorded {
  core::ControllerConfig config;
  std::vector<core::ControllerInput> inputs;
  std::vector<core::MotionPhase> phase;  ///< per tick, from an untimed replay
  std::vector<uint8_t> changed;          ///< per tick: its action or phase differs from the tick before's
  core::Status final_status = core::Status::kNotConfigured;
  std::size_t dmp_begin = 0, dmp_end = 0;  ///< the longest run of ticks in the DMP phase
  std::string error;
};

Recorded record(int hz) {
    Recorded x;
    try {
      // 1 kHz: the golden session; other rates: the same task recorded closed loop at that rate.
      session::Session s;
      if (hz == 1000) {
        const std::string path = std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/sessions/paper.session.txt.zst";
        s = session::parse_session(session::read_text(path), path);
      } else {
        harness::Scenario sc = harness::load_scenario(std::string(SURGAUTO_FIXTURES_DIR) + "/tasks/peg_and_ring/scenarios/paper.yaml");
        sc.robot_hz = hz;
        harness::run_scenario(harness::load_setup(harness::default_task_dir(SURGAUTO_FIXTURES_DIR), SURGAUTO_FIXTURES_DIR), sc, harness::RunOptions{}, &s);
      }
      x.config = session::controller_config_from_session(s);
      x.inputs.resize(s.ticks.size());
      for (std::size_t i = 0; i < s.ticks.size(); ++i) x.inputs[i] = session::input_of(s, s.ticks[i]);  // as replay_session does
      core::Controller c;
      if (c.configure(x.config) != core::Status::kOk) throw std::runtime_error("configuration rejected");
      core::ControllerOutput o;
      std::size_t run = 0;
      for (std::size_t i = 0; i < x.inputs.size(); ++i) {
        const core::ControllerOutput before = o;
        c.step(x.inputs[i], o);
        x.phase.push_back(o.phase);
        x.changed.push_back(i > 0 && (o.phase != before.phase || o.action != before.action) ? 1 : 0);
        run = o.phase == core::MotionPhase::kDmp ? run + 1 : 0;
        if (run > x.dmp_end - x.dmp_begin) {
          x.dmp_begin = i + 1 - run;
          x.dmp_end = i + 1;
        }
      }
      x.final_status = o.status;
    } catch (const std::exception& e) {
      x.error = e.what();
    }
    return x;
}

const Recorded& recorded(int hz = 1000) {
  static std::map<int, Recorded> cache;
  auto it = cache.find(hz);
  if (it == cache.end()) it = cache.emplace(hz, record(hz)).first;
  return it->second;
}

double percentile(const std::vector<int32_t>& sorted, double q) {
  if (sorted.empty()) return 0;
  const auto i = static_cast<std::size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5);
  return sorted[std::min(i, sorted.size() - 1)];
}

void distribution(benchmark::State& state, std::vector<int32_t>& v, const std::string& prefix) {
  std::sort(v.begin(), v.end());
  state.counters[prefix + "median_ns"] = percentile(v, 0.5);
  state.counters[prefix + "p99_ns"] = percentile(v, 0.99);
  state.counters[prefix + "p99.9_ns"] = percentile(v, 0.999);
  state.counters[prefix + "max_ns"] = v.empty() ? 0 : v.back();
}

void BM_SessionTick(benchmark::State& state) {
  const Recorded& r = recorded(static_cast<int>(state.range(0)));
  if (!r.error.empty()) {
    state.SkipWithError(r.error.c_str());
    return;
  }
  if (r.final_status != core::Status::kTaskDone) {
    state.SkipWithError("the recorded session does not replay to kTaskDone");
    return;
  }
  core::Controller c;
  c.configure(r.config);
  core::ControllerOutput o;
  std::vector<int32_t> all, dmp;
  all.reserve(r.inputs.size() * 16);
  dmp.reserve(r.inputs.size() * 8);
  std::vector<int32_t> ns(r.inputs.size());
  for (auto _ : state) {
    c.reset();
    double total = 0;
    for (std::size_t i = 0; i < r.inputs.size(); ++i) {
      const auto t0 = Clock::now();
      c.step(r.inputs[i], o);
      const auto t1 = Clock::now();
      ns[i] = static_cast<int32_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(t1 - t0).count());
      total += std::chrono::duration<double>(t1 - t0).count();
    }
    benchmark::DoNotOptimize(o);
    if (o.status != core::Status::kTaskDone) {
      state.SkipWithError("reset() + replay did not reach kTaskDone");
      return;
    }
    state.SetIterationTime(total);
    all.insert(all.end(), ns.begin(), ns.end());
    for (std::size_t i = 0; i < ns.size(); ++i)
      if (r.phase[i] == core::MotionPhase::kDmp) dmp.push_back(ns[i]);
  }
  state.counters["ticks"] = static_cast<double>(r.inputs.size());
  // What the slowest 0.1 % of ticks were doing (the last pass's times): in the DMP phase (one tick in
  // 10 ms integrates a DMP step), or where the action or phase changed (a decision: a new rollout,
  // a plan).
  {
    std::vector<int32_t> sorted = ns;
    std::sort(sorted.begin(), sorted.end());
    const double cut = percentile(sorted, 0.999);
    double tail = 0, in_dmp = 0, at_change = 0, new_frame = 0, new_scene = 0;
    for (std::size_t i = 0; i < ns.size(); ++i) {
      if (ns[i] < cut) continue;
      ++tail;
      in_dmp += r.phase[i] == core::MotionPhase::kDmp ? 1 : 0;
      at_change += r.changed[i];
      const core::Percept& p = r.inputs[i].percept;
      const core::Percept* q = i > 0 ? &r.inputs[i - 1].percept : nullptr;
      new_frame += q == nullptr || p.time_ns != q->time_ns ? 1 : 0;             // a camera frame came in
      new_scene += q == nullptr || p.scene_time_ns != q->scene_time_ns ? 1 : 0;  // a full perception did
    }
    state.counters["tail_in_dmp_phase"] = tail > 0 ? in_dmp / tail : 0;
    state.counters["tail_at_a_change"] = tail > 0 ? at_change / tail : 0;
    state.counters["tail_with_a_new_frame"] = tail > 0 ? new_frame / tail : 0;
    state.counters["tail_with_a_new_scene"] = tail > 0 ? new_scene / tail : 0;
  }
  distribution(state, all, "");
  distribution(state, dmp, "dmp_");
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(r.inputs.size()));
}
BENCHMARK(BM_SessionTick)->ArgName("hz")->Arg(1000)->Arg(250)->Arg(500)->Arg(2000)->Arg(4000)->UseManualTime()->Unit(benchmark::kMillisecond);

void BM_DmpPhaseTick(benchmark::State& state) {
  const Recorded& r = recorded();
  if (!r.error.empty() || r.dmp_end <= r.dmp_begin) {
    state.SkipWithError(r.error.empty() ? "no DMP phase in the session" : r.error.c_str());
    return;
  }
  core::Controller c;
  c.configure(r.config);
  core::ControllerOutput o;
  auto rewind = [&] {
    c.reset();
    for (std::size_t i = 0; i < r.dmp_begin; ++i) c.step(r.inputs[i], o);
  };
  rewind();
  std::size_t i = r.dmp_begin;
  for (auto _ : state) {
    if (i == r.dmp_end) {
      state.PauseTiming();
      rewind();
      i = r.dmp_begin;
      state.ResumeTiming();
    }
    c.step(r.inputs[i++], o);
    benchmark::DoNotOptimize(o);
  }
  state.counters["stretch_ticks"] = static_cast<double>(r.dmp_end - r.dmp_begin);
  state.counters["dmp_step_ms"] = static_cast<double>(core::kDmpStepNs) / 1e6;
}
BENCHMARK(BM_DmpPhaseTick)->Unit(benchmark::kNanosecond);

}  // namespace

namespace {

// The safe-stop profile (not a timing: the figures are the counters). The set-point filter at the
// given rate runs toward a far goal until it moves at `speed` (mm/s, the range argument), then
// brakes: distance and time to rest, and the largest deceleration and jerk on the way, with the
// default limits (4 m/s^2, 400 m/s^3).
void BM_SafeStopProfile(benchmark::State& state) {
  const double speed = static_cast<double>(state.range(0)) / 1000.0;
  const int hz = static_cast<int>(state.range(1));
  core::LimitSettings l;
  double distance = 0, time = 0, decel = 0, jerk = 0;
  for (auto _ : state) {
    core::SafetyFilter f;
    f.configure(l);
    f.reset(core::Pose{core::Vec3::Zero(), core::tool_down(0.0)});
    const double dt = 1.0 / hz;
    // Accelerate by tracking a goal that moves at `speed`, so the filter settles at that speed.
    core::Pose goal{core::Vec3::Zero(), core::tool_down(0.0)};
    for (int k = 0; k < 2 * hz; ++k) {
      goal.position.x() += speed * dt;
      f.track(goal, dt);
    }
    const core::Vec3 from = f.pose().position;
    core::Vec3 a_prev = f.acceleration();
    int steps = 0;
    decel = jerk = 0;
    while (!f.at_rest() && steps < 100 * hz) {
      f.brake(dt);
      decel = std::max(decel, f.acceleration().norm());
      jerk = std::max(jerk, (f.acceleration() - a_prev).norm() / dt);
      a_prev = f.acceleration();
      ++steps;
    }
    distance = (f.pose().position - from).norm();
    time = steps * dt;
    benchmark::DoNotOptimize(distance);
  }
  state.counters["stop_mm"] = distance * 1000;
  state.counters["stop_ms"] = time * 1000;
  state.counters["peak_decel_m_s2"] = decel;
  state.counters["peak_jerk_m_s3"] = jerk;
}
BENCHMARK(BM_SafeStopProfile)->ArgNames({"mm_s", "hz"})->Args({100, 1000})->Args({250, 1000})->Args({475, 1000})->Args({475, 250})->Args({475, 4000})->Iterations(1);

}  // namespace
