// Camera stage costs, measured separately: rendering a frame, full point-cloud perception of a
// frame, and colour tracking of the held ring. Run: ./dev bench, or
//   build/tests/bench/bench_camera --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <optional>

#include <benchmark/benchmark.h>

#include "surgauto/camera/camera_stage.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "../unit/test_camera_sector.hpp"

using namespace surgauto;
using namespace surgauto::camera;

namespace {

scene::Board board_at(int width) {
  scene::Board b = scene::paper_board();
  if (width == 320) {  // the same view at half the resolution
    b.camera.width = 320;
    b.camera.height = 240;
    b.camera.fx /= 2;
    b.camera.fy /= 2;
    b.camera.cx /= 2;
    b.camera.cy /= 2;
  }
  if (width == 1280) {
    b.camera.width = 1280;
    b.camera.height = 720;
    b.camera.fx = b.camera.fy = 922;
    b.camera.cx = 640;
    b.camera.cy = 360;
  }
  return b;
}

// The paper's board with the gripper carrying the red ring (the closed loop's usual frame).
SimScene carrying(int width) {
  SimScene sim;
  sim.board = board_at(width);
  GripperPose g;
  g.tcp = {0.52, 0.18, 0.14};
  g.opening = 0.012;
  sim.gripper = g;
  sim.board.rings[0].centre = held_ring_centre(g, sim.board.rings[0].major_radius, -1);
  return sim;
}

void BM_Render(benchmark::State& state) {
  const SimScene sim = carrying(static_cast<int>(state.range(0)));
  RenderOptions opt;
  for (auto _ : state) {
    ++opt.seed;
    Frame f = render(sim, opt);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_Render)->Arg(320)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);

// What the closed loop renders (harness/src/camera_feed.cpp): every 2nd pixel in u and v for the
// point-cloud pipeline, and a 215 x 215 window (1.5 x 70 px + 2 each side) around the projected TCP
// for tracking (76 800 and 46 225 rendered pixels).
void BM_RenderStride2(benchmark::State& state) {
  const SimScene sim = carrying(640);
  RenderOptions opt = state.range(0) ? RenderOptions::ideal() : RenderOptions{};
  opt.stride = 2;
  for (auto _ : state) {
    ++opt.seed;
    Frame f = render(sim, opt);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderStride2)->Arg(0)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderStride2)->Name("BM_RenderStride2Ideal")->Arg(1)->Unit(benchmark::kMillisecond);  // no noise: the geometry's share

// The same into a frame kept from one render to the next (what SimulatedCamera does).
void BM_RenderStride2Into(benchmark::State& state) {
  const SimScene sim = carrying(640);
  RenderOptions opt;
  opt.stride = 2;
  Frame f;
  for (auto _ : state) {
    ++opt.seed;
    render_into(sim, opt, f);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderStride2Into)->Unit(benchmark::kMillisecond);

// The same with a RenderCache (the still scene's geometry kept; the gripper and held ring cast
// anew every frame, and moved a little each frame as in the loop).
void BM_RenderStride2Cached(benchmark::State& state) {
  SimScene sim = carrying(640);
  RenderOptions opt;
  opt.stride = 2;
  Frame f;
  RenderCache cache;
  const GripperPose g0 = *sim.gripper;
  int k = 0;
  for (auto _ : state) {
    ++opt.seed;
    sim.gripper->tcp = g0.tcp + Eigen::Vector3d(0.002 * (k % 20), 0, 0);
    sim.board.rings[0].centre = held_ring_centre(*sim.gripper, sim.board.rings[0].major_radius, -1);
    ++k;
    render_into(sim, opt, f, &cache);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderStride2Cached)->Unit(benchmark::kMillisecond);

// What a tracking frame of the loop renders: Perceiver::tracking_box() (the window at the TCP and
// the one under it on the table) at the tracking stride, into a kept frame.
void BM_RenderTrackBox(benchmark::State& state) {
  const SimScene sim = carrying(640);
  PerceptionParams params;
  params.track_stride = static_cast<int>(state.range(0));
  const Perceiver perceiver(sim.board, params);
  RenderOptions opt;
  perceiver.tracking_box(sim.board.camera, sim.gripper->tcp, 0, opt.roi_u0, opt.roi_v0, opt.roi_u1, opt.roi_v1);
  opt.stride = perceiver.track_stride(640);
  state.counters["pixels"] = static_cast<double>((opt.roi_u1 - opt.roi_u0) * (opt.roi_v1 - opt.roi_v0)) /
                             (opt.stride * opt.stride);
  Frame f;
  for (auto _ : state) {
    ++opt.seed;
    render_into(sim, opt, f);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderTrackBox)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_RenderTrackWindow(benchmark::State& state) {
  const SimScene sim = carrying(640);
  double pu = 0, pv = 0;
  project(sim.board.camera, sim.gripper->tcp, pu, pv);
  RenderOptions opt;
  const int half = 107;
  opt.roi_u0 = static_cast<int>(pu) - half;
  opt.roi_u1 = static_cast<int>(pu) + half + 1;
  opt.roi_v0 = static_cast<int>(pv) - half;
  opt.roi_v1 = static_cast<int>(pv) + half + 1;
  for (auto _ : state) {
    ++opt.seed;
    Frame f = render(sim, opt);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderTrackWindow)->Unit(benchmark::kMillisecond);

// The fixed cost of a frame: a one-pixel window (allocating and clearing the full-size frame).
void BM_RenderOnePixel(benchmark::State& state) {
  const SimScene sim = carrying(640);
  RenderOptions opt;
  opt.roi_u0 = 320;
  opt.roi_u1 = 321;
  opt.roi_v0 = 240;
  opt.roi_v1 = 241;
  for (auto _ : state) {
    ++opt.seed;
    Frame f = render(sim, opt);
    benchmark::DoNotOptimize(f.xyz.data());
  }
}
BENCHMARK(BM_RenderOnePixel)->Unit(benchmark::kMicrosecond);

void BM_Perceive(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  SimScene sim;
  sim.board = board_at(width);
  const Frame calib = render(sim, RenderOptions{});
  const SimScene scene = carrying(width);
  const Frame f = render(scene, RenderOptions{});
  Perceiver perceiver(sim.board);
  perceiver.calibrate(calib);
  for (auto _ : state) {
    core::Percept p = perceiver.perceive(f, &*scene.gripper);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_Perceive)->Arg(320)->Arg(640)->Arg(1280)->Unit(benchmark::kMillisecond);

void BM_PerceiveBoardOnly(benchmark::State& state) {  // no gripper: the start-of-task frame
  SimScene sim;
  sim.board = board_at(640);
  const Frame f = render(sim, RenderOptions{});
  Perceiver perceiver(sim.board);
  perceiver.calibrate(f);
  for (auto _ : state) {
    core::Percept p = perceiver.perceive(f);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_PerceiveBoardOnly)->Unit(benchmark::kMillisecond);

// The straightforward pipeline for comparison: VoxelGrid (5 mm) over every pixel instead of the
// pixel stride.
void BM_PerceiveVoxelGrid(benchmark::State& state) {
  SimScene sim;
  sim.board = board_at(640);
  const Frame calib = render(sim, RenderOptions{});
  const SimScene scene = carrying(640);
  const Frame f = render(scene, RenderOptions{});
  PerceptionParams params;
  params.voxel_leaf = 0.005;
  Perceiver perceiver(sim.board, params);
  perceiver.calibrate(calib);
  for (auto _ : state) {
    core::Percept p = perceiver.perceive(f, &*scene.gripper);
    benchmark::DoNotOptimize(p);
  }
}
BENCHMARK(BM_PerceiveVoxelGrid)->Unit(benchmark::kMillisecond);

void BM_Track(benchmark::State& state) {
  const SimScene scene = carrying(static_cast<int>(state.range(0)));
  const Frame f = render(scene, RenderOptions{});
  PerceptionParams params;
  params.track_stride = static_cast<int>(state.range(1));  // 0: the default (2 at 640, 4 at 1280)
  Perceiver perceiver(scene.board, params);
  for (auto _ : state) {
    TrackResult r = perceiver.track(f, scene.gripper->tcp, 0);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_Track)->Args({640, 0})->Args({640, 1})->Args({1280, 0})->Args({1280, 1})->Unit(benchmark::kMicrosecond);

// The simulated camera of the loop (SimulatedCamera::frame: render what is read, perceive or
// track) over a carry of the red ring, full perception on every 6th frame as in paper.yaml; time
// per frame.
void BM_SimulatedCamera(benchmark::State& state) {
  const scene::Board board = board_at(640);
  SimulatedCamera cam(board, 1, 6);
  SceneSnapshot snap;
  snap.ring_count = static_cast<int>(board.rings.size());
  for (int r = 0; r < snap.ring_count; ++r) snap.rings[static_cast<std::size_t>(r)] = board.rings[static_cast<std::size_t>(r)];
  int64_t k = 0;
  core::Percept out;
  for (auto _ : state) {
    GripperPose g;
    g.tcp = {0.40 + 0.004 * static_cast<double>(k % 50), 0.18 - 0.006 * static_cast<double>(k % 50), 0.14};
    g.opening = 0.012;
    snap.time_ns = 33'333'333 * k;
    snap.gripper = g;
    snap.rings[0].centre = held_ring_centre(g, board.rings[0].major_radius, -1);
    snap.track_colour = k == 0 ? core::kColourNone : 0;
    cam.frame(snap, k, out);
    benchmark::DoNotOptimize(out.tracking_valid);
    ++k;
  }
  state.counters["full_frames"] = static_cast<double>(cam.timing().full_frames);
}
BENCHMARK(BM_SimulatedCamera)->Unit(benchmark::kMillisecond);

// The whole camera stage of a 30 Hz loop: full perception every 5th frame, tracking on every
// frame (CameraStage). Time per frame, averaged over the schedule.
void BM_CameraStage30Hz(benchmark::State& state) {
  SimScene board_only;
  board_only.board = board_at(640);
  std::vector<Frame> frames;
  std::vector<GripperPose> poses;
  for (int k = 0; k < 10; ++k) {
    SimScene sim = carrying(640);
    sim.gripper->tcp.x() += 0.005 * k;
    sim.board.rings[0].centre = held_ring_centre(*sim.gripper, sim.board.rings[0].major_radius, -1);
    RenderOptions opt;
    opt.seed = 50 + k;
    opt.time_ns = 33 * k;
    frames.push_back(render(sim, opt));
    poses.push_back(*sim.gripper);
  }
  CameraStage stage(board_only.board, PerceptionParams{}, 5);
  stage.calibrate(render(board_only, RenderOptions{}));
  std::size_t k = 0;
  for (auto _ : state) {
    const core::Percept& p = stage.step(frames[k], &poses[k], 0);
    benchmark::DoNotOptimize(p.tracking_valid);
    k = (k + 1) % frames.size();
  }
}
BENCHMARK(BM_CameraStage30Hz)->Unit(benchmark::kMillisecond);


// Perception over the Monte Carlo sector (test_camera_sector.hpp): 16 cases of seed 1, each a
// random viewpoint (azimuth +-120 deg, elevation 25-90 deg, 0.5-1.0 m) and layout, rendered with
// noise at stride 2 as the loop renders them; one perception per iteration, cycling through them.
void BM_PerceiveSector(benchmark::State& state) {
  struct Item {
    Perceiver perceiver;
    Frame frame;
    std::optional<GripperPose> gripper;
  };
  std::vector<Item> items;
  for (int i = 0; i < 16; ++i) {
    const testing::SectorCase c = testing::sector_case(1, i);
    RenderOptions opt;
    opt.stride = 2;
    opt.seed = 100 + i;
    Item it{Perceiver(c.scene.board), render(c.scene, opt), c.gripper};
    it.perceiver.calibrate(render(c.calib, opt));
    items.push_back(std::move(it));
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Item& it = items[k];
    core::Percept p = it.perceiver.perceive(it.frame, it.gripper ? &*it.gripper : nullptr);
    benchmark::DoNotOptimize(p);
    k = (k + 1) % items.size();
  }
}
BENCHMARK(BM_PerceiveSector)->Unit(benchmark::kMillisecond);

// Tracking over the sector: 16 cases with a held ring, the window the loop renders around the TCP.
void BM_TrackSector(benchmark::State& state) {
  struct Item {
    Perceiver perceiver;
    Frame frame;
    Eigen::Vector3d tcp;
    int colour;
  };
  std::vector<Item> items;
  for (int i = 0; i < 16; ++i) {
    const testing::SectorCase c = testing::sector_case(1, i, {}, true);
    if (!c.gripper) continue;
    int colour = -1;
    for (std::size_t k = 0; k < c.state.size(); ++k)
      if (c.state[k] == testing::RingState::kHeld) colour = static_cast<int>(c.scene.board.rings[k].colour);
    if (colour < 0) continue;
    RenderOptions opt;
    double pu = 0, pv = 0;
    project(c.scene.board.camera, c.gripper->tcp, pu, pv);
    opt.roi_u0 = static_cast<int>(pu) - 107;
    opt.roi_u1 = static_cast<int>(pu) + 108;
    opt.roi_v0 = static_cast<int>(pv) - 107;
    opt.roi_v1 = static_cast<int>(pv) + 108;
    opt.seed = 200 + i;
    items.push_back({Perceiver(c.scene.board), render(c.scene, opt), c.gripper->tcp, colour});
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Item& it = items[k];
    TrackResult r = it.perceiver.track(it.frame, it.tcp, it.colour);
    benchmark::DoNotOptimize(r);
    k = (k + 1) % items.size();
  }
}
BENCHMARK(BM_TrackSector)->Unit(benchmark::kMicrosecond);

}  // namespace
