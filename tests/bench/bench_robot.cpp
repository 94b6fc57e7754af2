// Robot adapter benchmarks (figures in docs/robot.md): one collision query (pruned, exhaustive,
// free-or-not), collision-free IK warm-started along a carry path (the closed loop's case, one
// target per 10 ms DMP step) and cold from the ready pose for each task pose; the certified segment
// check against IkSolver's discrete one, and the joint planner around a peg.
//   build-robot/tests/bench_robot --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "mesh_model.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/joint_planner.hpp"
#include "surgauto/scene/board.hpp"

using namespace surgauto;

namespace {

const robot::Joints kReady = (robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234, 0, 1.5707963267949,
                              0.785398163397448).finished();

struct Setup {
  robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  scene::Board board = scene::load_board(robot::default_fixtures_dir() + "/tasks/peg_and_ring/scenes/paper.yaml");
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

namespace {

// The planner's blocked case (tests/unit/test_robot_planner.cpp): the tool 3 cm over the table
// on the circle about the base through the red peg, 0.3 rad before it, tool x radial; the goal
// turns joint 1 by 0.6 rad, so the straight joint segment carries the tool through the peg.
robot::Joints beside_red_peg(double offset, double height) {
  const Eigen::Vector3d peg = setup().board.pegs[0].base;
  const double radius = peg.head<2>().norm(), angle = std::atan2(peg.y(), peg.x()) + offset;
  const robot::IkSolver ik(setup().world);
  robot::IkRequest req;
  req.target = down_at(Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), height));
  req.target.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix() * req.target.linear();
  req.q_current = kReady;
  return ik.solve(req).q;
}

struct Move {
  robot::Joints from, to;
};
// 0: high over the board (free); 1: 3 cm over the table, away from the peg (free); 2: through
// the red peg (blocked).
Move segment_case(int which) {
  if (which == 0) {
    robot::Joints to = kReady;
    to[0] += 0.8;
    to[3] += 0.3;
    return {kReady, to};
  }
  const robot::Joints from = beside_red_peg(-0.3, 0.03);
  robot::Joints to = from;
  to[0] += which == 1 ? -0.4 : 0.6;
  return {from, to};
}

void BM_SegmentCheck(benchmark::State& state, bool certified) {
  const Move m = segment_case(static_cast<int>(state.range(0)));
  const robot::CollisionWorld& w = setup().world;
  const robot::IkSolver ik(w);
  robot::SegmentReport r;
  int free = 0;
  for (auto _ : state) {
    if (certified) {
      r = w.check_segment(m.from, m.to, 0.04);
      free = r.free;
      benchmark::DoNotOptimize(r.min_distance);
    } else {
      free = ik.segment_free(m.from, m.to, 0.04);
      benchmark::DoNotOptimize(free);
    }
  }
  state.counters["free"] = free;
  if (certified) {
    state.counters["configurations"] = r.configurations;
    state.counters["fcl_calls"] = r.pairs_checked;
  } else {  // IkSolver checks every 0.02 rad of the largest joint change
    state.counters["configurations"] = std::ceil((m.to - m.from).cwiseAbs().maxCoeff() / ik.options().segment_resolution);
  }
  state.SetLabel(state.range(0) == 0 ? "high_free" : state.range(0) == 1 ? "low_free" : "through_peg");
}
BENCHMARK_CAPTURE(BM_SegmentCheck, certified, true)->DenseRange(0, 2);
BENCHMARK_CAPTURE(BM_SegmentCheck, discrete_0_02rad, false)->DenseRange(0, 2);

// Plan time for the blocked case (RRT-Connect, certified motion checks, shortcutting, the final
// certification), with no clearance margin and with 5 mm, for a few seeds.
void BM_PlanAroundPeg(benchmark::State& state, double margin) {
  const Move m = segment_case(2);
  robot::PlannerOptions o;
  o.segment.margin = margin;
  const robot::JointPlanner planner(setup().world, o);
  robot::PlanRequest req{m.from, m.to, 0.04, static_cast<uint64_t>(state.range(0))};
  robot::JointPath p;
  for (auto _ : state) {
    p = planner.plan(req);
    benchmark::DoNotOptimize(p.length);
  }
  state.counters["waypoints"] = static_cast<double>(p.waypoints.size());
  state.counters["iterations"] = p.iterations;
  state.counters["segment_checks"] = p.segment_checks;
  state.counters["length_rad"] = p.length;
  state.counters["min_clearance_mm"] = 1e3 * p.min_clearance;
  state.SetLabel(robot::plan_status_name(p.status));
}
BENCHMARK_CAPTURE(BM_PlanAroundPeg, margin_0, 0.0)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlanAroundPeg, margin_5mm, 0.005)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

}  // namespace

// ---- collision meshes against capsules -------------------------------------------------------
// The same Panda with every capsule tessellated (tests/support/mesh_model.hpp: 48 meridians x 12
// bands per cap: 1,154 vertices and 2,304 triangles a capsule; 16 x 4: 130 and 256; finger boxes
// as meshes), checked as
// convex hulls (the default) or as triangles, against the capsule model: one full query, one
// free-or-not query, and the certified segment check.
namespace {

struct MeshSetup {
  int segments, bands;
  testing::MeshModel files;
  robot::RobotModel model;
  std::vector<robot::LinkPair> skip;
  robot::CollisionWorld hull, triangles;
  static robot::WorldOptions as(robot::MeshCollision how) {
    robot::WorldOptions o;
    o.mesh_collision = how;
    return o;
  }
  MeshSetup(int n, int m)
      : segments(n), bands(m),
        files(testing::write_mesh_model(std::string(SURGAUTO_BINARY_DIR) + "/bench_meshes_" + std::to_string(n), {n, m, false})),
        model(robot::load_robot_model(files.urdf)),
        skip(robot::load_skip_list(robot::default_skip_list_path(), &model)),
        hull(model, skip, as(robot::MeshCollision::kConvexHull)),
        triangles(model, skip, as(robot::MeshCollision::kTriangles)) {
    hull.set_board(setup().board);
    triangles.set_board(setup().board);
  }
};
MeshSetup& mesh_setup(int segments) {
  static MeshSetup coarse(16, 4), fine(48, 12);
  return segments == 16 ? coarse : fine;
}

// model: 0 capsules, 1 mesh hulls, 2 mesh triangles; state.range(0): meridians (16 or 48).
const robot::CollisionWorld& world_of(int model, int segments) {
  if (model == 0) return setup().world;
  return model == 1 ? mesh_setup(segments).hull : mesh_setup(segments).triangles;
}

void BM_MeshCheck(benchmark::State& state, int model, bool near_table) {
  const robot::CollisionWorld& w = world_of(model, static_cast<int>(state.range(0)));
  const robot::Joints q = near_table ? solve_from(task_points()[2], kReady) : kReady;
  int pairs = 0;
  for (auto _ : state) {
    const robot::CollisionReport r = w.check(q, 0.04);
    pairs = r.pairs_checked;
    benchmark::DoNotOptimize(r.min_distance);
  }
  state.counters["narrow_phase_pairs"] = pairs;
  state.counters["min_distance_mm"] = 1000 * w.check(q, 0.04).min_distance;
}
BENCHMARK_CAPTURE(BM_MeshCheck, capsules_ready, 0, false)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshCheck, hulls_ready, 1, false)->Arg(16)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshCheck, triangles_ready, 2, false)->Arg(16)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshCheck, capsules_at_grasp, 0, true)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshCheck, hulls_at_grasp, 1, true)->Arg(16)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshCheck, triangles_at_grasp, 2, true)->Arg(16)->Arg(48);

void BM_MeshIsFree(benchmark::State& state, int model) {
  const robot::CollisionWorld& w = world_of(model, static_cast<int>(state.range(0)));
  const robot::Joints q = solve_from(task_points()[2], kReady);
  for (auto _ : state) benchmark::DoNotOptimize(w.is_free(q, 0.04, 0.01));
}
BENCHMARK_CAPTURE(BM_MeshIsFree, capsules, 0)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshIsFree, hulls, 1)->Arg(16)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshIsFree, triangles, 2)->Arg(16)->Arg(48);

void BM_MeshSegment(benchmark::State& state, int model) {
  const robot::CollisionWorld& w = world_of(model, static_cast<int>(state.range(0)));
  const robot::Joints q0 = solve_from(task_points()[0], kReady), q1 = solve_from(task_points()[2], q0);
  robot::SegmentReport r;
  for (auto _ : state) {
    r = w.check_segment(q0, q1, 0.04);
    benchmark::DoNotOptimize(r.min_distance);
  }
  state.counters["free"] = r.free;
  state.counters["configurations"] = r.configurations;
  state.counters["narrow_phase_pairs"] = r.pairs_checked;
}
BENCHMARK_CAPTURE(BM_MeshSegment, capsules, 0)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshSegment, hulls, 1)->Arg(16)->Arg(48);
BENCHMARK_CAPTURE(BM_MeshSegment, triangles, 2)->Arg(16)->Arg(48);

}  // namespace
