// Physics world benchmarks (figures in docs/sim.md): one physics step (SimWorld::step of one
// timestep: the ramp, mj_step1, gravity compensation, mj_step2, the rest counters) of the paper's
// board with three rings at rest on the table, and with ring 0 held 3 cm up between the pads;
// by capsules per ring and with noslip on every step or only while a pad touches a ring.
// And the whole scene: the Panda (from the project's URDF) with 3 pegs and 3 rings, holding or
// moving, by capsules per ring and timestep.
//   build/tests/bench_sim --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include <mujoco/mujoco.h>

#include "surgauto/sim/sim_world.hpp"
#include "../unit/test_sim_boards.hpp"

using namespace surgauto;

namespace {

/// Args: capsules per ring, noslip on every step (1) or only while gripping (0), ring 0 held (1).
void BM_PhysicsStep(benchmark::State& state) {
  const auto board = sim::testing::three_rings_at_rest();
  sim::PhysicsSettings s;
  s.ring_capsules = static_cast<int32_t>(state.range(0));
  s.noslip_only_while_gripping = state.range(1) == 0;
  const bool held = state.range(2) != 0;
  sim::SimWorld w(board, s, held ? sim::testing::hand_at_tube(board.rings[0], 0.03) : sim::testing::hand_away());
  if (held) {
    w.set_finger_opening(0.0);
    w.step(0.8);
    w.set_hand_target({w.hand_pose().position + Eigen::Vector3d(0, 0, 0.03), 0.0});
  }
  if (w.step(0.6) != sim::Status::kOk) state.SkipWithError(w.last_error().c_str());
  for (auto _ : state) {
    if (w.step(s.timestep_s) != sim::Status::kOk) state.SkipWithError(w.last_error().c_str());
  }
  state.counters["contacts"] = w.data()->ncon;
  state.counters["rows"] = w.data()->nefc;
  state.counters["stack_max"] = w.data()->maxuse_stack;
}
BENCHMARK(BM_PhysicsStep)
    ->ArgNames({"capsules", "noslip_always", "held"})
    ->ArgsProduct({{8, 12, 16}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// Compiling the world from the board (MJCF text, parse, compile, mjData).
void BM_BuildWorld(benchmark::State& state) {
  const auto board = sim::testing::three_rings_at_rest();
  for (auto _ : state) {
    sim::SimWorld w(board);
    benchmark::DoNotOptimize(w.model());
  }
}
BENCHMARK(BM_BuildWorld)->Unit(benchmark::kMillisecond);

/// The whole scene: the Panda from the project's URDF (its links, joints and collision shapes, the
/// fingers as the pads), the paper's 3 pegs and 3 rings at rest on the table. Args: capsules per
/// ring, timestep (ms), the arm moving (1: joint 1 swinging 0.2 rad at 0.5 Hz over the board, targets
/// set every step; 0: holding the ready pose).
void BM_WholeSceneStep(benchmark::State& state) {
  static const robot::RobotModel panda = robot::load_robot_model(robot::default_urdf_path());
  const auto board = sim::testing::three_rings_at_rest();
  sim::PhysicsSettings s;
  s.ring_capsules = static_cast<int32_t>(state.range(0));
  s.timestep_s = static_cast<double>(state.range(1)) * 1e-3;
  const bool moving = state.range(2) != 0;
  sim::SimWorld w(board, panda, sim::ArmStart{}, s);
  if (w.step(0.6) != sim::Status::kOk) state.SkipWithError(w.last_error().c_str());
  const sim::ArmJoints q0 = sim::ArmStart{}.q;
  int64_t n = 0;
  for (auto _ : state) {
    if (moving) {
      const double t = static_cast<double>(++n) * s.timestep_s, w_rad = 2 * 3.141592653589793 * 0.5;
      sim::ArmJoints q = q0, dq = sim::ArmJoints::Zero();
      q[0] += 0.2 * std::sin(w_rad * t);
      dq[0] = 0.2 * w_rad * std::cos(w_rad * t);
      w.set_joint_targets(q, dq);
    }
    if (w.step(s.timestep_s) != sim::Status::kOk) state.SkipWithError(w.last_error().c_str());
  }
  state.counters["contacts"] = w.data()->ncon;
  state.counters["rows"] = w.data()->nefc;
}
BENCHMARK(BM_WholeSceneStep)
    ->ArgNames({"capsules", "dt_ms", "moving"})
    ->ArgsProduct({{8, 12}, {2, 4}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

/// Compiling the whole scene (the Panda, 3 pegs, 3 rings).
void BM_BuildWholeScene(benchmark::State& state) {
  const robot::RobotModel panda = robot::load_robot_model(robot::default_urdf_path());
  const auto board = sim::testing::three_rings_at_rest();
  for (auto _ : state) {
    sim::SimWorld w(board, panda);
    benchmark::DoNotOptimize(w.model());
  }
}
BENCHMARK(BM_BuildWholeScene)->Unit(benchmark::kMillisecond);

}  // namespace
