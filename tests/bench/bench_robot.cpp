// Robot adapter benchmarks (figures in docs/robot.md): one collision query (pruned, exhaustive,
// free-or-not), collision-free IK warm-started along a carry path (the closed loop's case, one
// target per 10 ms DMP step) and cold from the ready pose for each task pose.
//   build-robot/tests/bench_robot --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "surgauto/robot/ik.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;

namespace {

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

struct Setup {
  robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  scene::Board board = scene::load_board(robot::default_fixtures_dir() + "/scenes/paper.yaml");
  robot::CollisionWorld world{model, robot::load_skip_list(robot::default_skip_list_path(), &model)};
  Setup() { world.set_board(board); }
};
Setup& setup() {
  static Setup s;
  return s;
}

Eigen::Isometry3d down_at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  t.translation() = p;
  return t;
}

// Task poses of the peg-and-ring exercise: above and at each ring's grasp point, above each peg.
std::vector<Eigen::Vector3d> task_points() {
  std::vector<Eigen::Vector3d> out;
  for (const auto& r : setup().board.rings) {
    const Eigen::Vector3d grasp = r.centre + Eigen::Vector3d(0, r.major_radius, 0);  // tube across the fingers
    out.push_back(grasp + Eigen::Vector3d(0, 0, 0.10));
    out.push_back(grasp + Eigen::Vector3d(0, 0, 0.02));
    out.push_back(grasp);
  }
  for (const auto& p : setup().board.pegs) out.push_back(p.base + Eigen::Vector3d(0.03, 0, p.height + 0.06));
  return out;
}

robot::Joints solve_from(const Eigen::Vector3d& p, const robot::Joints& from) {
  const robot::IkSolver ik(setup().world);
  robot::IkRequest req;
  req.target = down_at(p);
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = from;
  return ik.solve(req).q;
}

void BM_CollisionCheck(benchmark::State& state, bool near_table, bool exhaustive) {
  const robot::CollisionWorld& w = setup().world;
  const robot::Joints q = near_table ? solve_from(task_points()[2], kReady) : kReady;
  int pairs = 0;
  for (auto _ : state) {
    const robot::CollisionReport r = exhaustive ? w.check_exhaustive(q, 0.04) : w.check(q, 0.04);
    pairs = r.pairs_checked;
    benchmark::DoNotOptimize(r.min_distance);
  }
  state.counters["narrow_phase_pairs"] = pairs;
  state.counters["pairs"] = w.pair_count();
}
BENCHMARK_CAPTURE(BM_CollisionCheck, ready_pruned, false, false);
BENCHMARK_CAPTURE(BM_CollisionCheck, ready_all_pairs, false, true);
BENCHMARK_CAPTURE(BM_CollisionCheck, at_grasp_pruned, true, false);
BENCHMARK_CAPTURE(BM_CollisionCheck, at_grasp_all_pairs, true, true);

void BM_IsFree(benchmark::State& state) {
  const robot::CollisionWorld& w = setup().world;
  const robot::Joints q = solve_from(task_points()[2], kReady);
  for (auto _ : state) benchmark::DoNotOptimize(w.is_free(q, 0.04));
}
BENCHMARK(BM_IsFree);

// The closed loop's question every 10 ms: from where I am, to a target 2 mm further along a
// carry path (ring grasp point, up, over to the green peg, down to above it).
void BM_IkWarmAlongPath(benchmark::State& state) {
  const robot::IkSolver ik(setup().world);
  const auto pts = task_points();
  const Eigen::Vector3d a = pts[2], b = pts[1] + Eigen::Vector3d(0, 0, 0.1), c = pts[9];
  std::vector<Eigen::Vector3d> path;
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}}) {
    const int n = static_cast<int>((to - from).norm() / 0.002) + 1;
    for (int k = 1; k <= n; ++k) path.push_back(from + (to - from) * (static_cast<double>(k) / n));
  }
  const robot::Joints q_start = solve_from(a, kReady);
  robot::IkRequest req;
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = q_start;
  std::size_t i = 0;
  int64_t solved = 0, total = 0, starts = 0;
  for (auto _ : state) {
    req.target = down_at(path[i]);
    const robot::IkResult r = ik.solve(req);
    solved += r.status == robot::IkStatus::kSolved;
    starts += r.starts;
    ++total;
    req.q_current = r.q;
    if (++i == path.size()) {
      i = 0;
      req.q_current = q_start;
    }
  }
  state.counters["solved_fraction"] = static_cast<double>(solved) / static_cast<double>(total);
  state.counters["starts_per_solve"] = static_cast<double>(starts) / static_cast<double>(total);
  state.counters["path_points"] = static_cast<double>(path.size());
}
BENCHMARK(BM_IkWarmAlongPath);

// Cold: each task pose from the ready pose.
void BM_IkCold(benchmark::State& state) {
  const robot::IkSolver ik(setup().world);
  const Eigen::Vector3d p = task_points()[static_cast<std::size_t>(state.range(0))];
  robot::IkRequest req;
  req.target = down_at(p);
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  robot::IkResult r;
  for (auto _ : state) {
    r = ik.solve(req);
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["solved"] = r.status == robot::IkStatus::kSolved;
  state.counters["starts"] = r.starts;
  state.SetLabel(std::to_string(p.x()).substr(0, 5) + "," + std::to_string(p.y()).substr(0, 5) + "," +
                 std::to_string(p.z()).substr(0, 5));
}
BENCHMARK(BM_IkCold)->DenseRange(0, 11);

}  // namespace

namespace {

// The work bound: a pose inside a peg (every start converges into a collision) and one out of
// reach (no start converges). Both run all 1 + max_samples starts.
void BM_IkWorstCase(benchmark::State& state, bool inside_peg) {
  const robot::IkSolver ik(setup().world);
  robot::IkRequest req;
  req.target = down_at(inside_peg ? Eigen::Vector3d(setup().board.pegs[2].base + Eigen::Vector3d(0, 0, 0.04))
                                  : Eigen::Vector3d(1.5, 0, 0.1));
  req.mode = robot::IkTarget::kVerticalGrasp;
  req.q_current = kReady;
  robot::IkResult r;
  for (auto _ : state) {
    r = ik.solve(req);
    benchmark::DoNotOptimize(r.q.data());
  }
  state.counters["starts"] = r.starts;
  state.counters["iterations"] = r.iterations;
  state.SetLabel(robot::ik_status_name(r.status));
}
BENCHMARK_CAPTURE(BM_IkWorstCase, obstructed, true);
BENCHMARK_CAPTURE(BM_IkWorstCase, unreachable, false);

}  // namespace
