// The simulated camera (simulated_camera.hpp).
#include "surgauto/camera/simulated_camera.hpp"

#include "surgauto/camera/grasp_candidates.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace surgauto::camera {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

SimulatedCamera::SimulatedCamera(const scene::Board& board, uint64_t seed, int full_every, PerceptionParams params)
    : board_(board), seed_(seed), stage_(board, params, full_every) {
  // The strides perception and tracking read at (their "auto" 0 means about 320 columns).
  stride_ = stage_.perceiver().stride(board.camera.width);
  track_stride_ = stage_.perceiver().track_stride(board.camera.width);
  scene_.board = board_;
}

void SimulatedCamera::set_scene(const SceneSnapshot& s) {
  scene_.board.rings.assign(s.rings.begin(), s.rings.begin() + s.ring_count);  // (keeps its capacity)
  scene_.gripper = s.gripper;
}

const Frame& SimulatedCamera::render_grid(const RenderOptions& ro) {
  if (!have_grid_) {
    const auto r0 = Clock::now();
    RenderOptions rs = ro;
    rs.stride = stride_;
    render_into(scene_, rs, grid_, &grid_cache_);  // the same grid every time: every pixel of it is rewritten
    have_grid_ = true;
    timing_.render_s += since(r0);
    ++timing_.full_frames;
  }
  return grid_;
}

const Frame& SimulatedCamera::render_window(const RenderOptions& ro, const SceneSnapshot& s) {
  const auto r0 = Clock::now();
  RenderOptions rw = ro;
  rw.stride = track_stride_;
  if (!stage_.perceiver().tracking_box(board_.camera, s.gripper.tcp, s.track_colour, rw.roi_u0, rw.roi_v0, rw.roi_u1,
                                       rw.roi_v1)) {
    rw.roi_u0 = rw.roi_v0 = 0;
    rw.roi_u1 = rw.roi_v1 = 1;  // out of view: one pixel, nothing to track
  }
  // What the last tracking frame rendered and this one does not goes back to no depth and black.
  const auto& [u0, v0, u1, v1] = window_box_;
  for (int v = v0; v < v1; ++v) {
    if (v < rw.roi_v0 || v >= rw.roi_v1) {
      window_.clear(u0, v, u1, v + 1, track_stride_);
    } else {
      window_.clear(u0, v, std::min(u1, rw.roi_u0), v + 1, track_stride_);
      window_.clear(std::max(u0, rw.roi_u1), v, u1, v + 1, track_stride_);
    }
  }
  render_into(scene_, rw, window_, track_stride_ == stride_ ? &grid_cache_ : &window_cache_);
  window_box_ = {rw.roi_u0, rw.roi_v0, rw.roi_u1, rw.roi_v1};
  timing_.render_s += since(r0);
  return window_;
}

bool SimulatedCamera::frame(const SceneSnapshot& s, int64_t k, core::Percept& out, Frame* full_out) {
  const bool tracking = s.track_colour != core::kColourNone;
  const bool full = !calibrated_ || stage_.full_due();
  if (s.time_ns < 0) return false;
  if (!(full || tracking)) {
    stage_.skip();
    return false;
  }
  set_scene(s);
  RenderOptions ro;
  ro.seed = seed_ * 1000003ull + static_cast<uint64_t>(k);
  ro.time_ns = s.time_ns;
  have_grid_ = false;
  auto full_frame = [&]() -> const Frame& { return render_grid(ro); };
  if (!calibrated_) {
    out = stage_.calibrate(render_grid(ro), &s.gripper);
    calibrated_ = true;
  } else {
    // Tracking reads every track_stride-th pixel of its box: a full frame's grid holds them when
    // that stride is a multiple of the full frames' (the same bits as a window would get).
    const Frame* track_frame = nullptr;
    if (tracking) track_frame = full && track_stride_ % stride_ == 0 ? &render_grid(ro) : &render_window(ro, s);
    const auto p0 = Clock::now();
    const double render_before = timing_.render_s;
    out = tracking ? stage_.step(*track_frame, &s.gripper, s.track_colour, full_frame)
                   : stage_.step(render_grid(ro), &s.gripper, core::kColourNone);
    timing_.perceive_s += since(p0) - (timing_.render_s - render_before);
  }
  add_grasp_candidates(out);  // where the fingers may take each ring (geometry; a robot-side check follows)
  ++timing_.frames;
  if (full_out && have_grid_) *full_out = grid_;
  return true;
}

}  // namespace surgauto::camera
