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
  // The stride perception reads (its "auto" 0 means about 320 columns: perceive.cpp).
  stride_ = params.stride > 0 ? params.stride : std::max(1, (board.camera.width + 160) / 320);
}

SimScene SimulatedCamera::scene_of(const SceneSnapshot& s) const {
  SimScene scene;
  scene.board = board_;
  scene.board.rings.assign(s.rings.begin(), s.rings.begin() + s.ring_count);
  scene.gripper = s.gripper;
  return scene;
}

bool SimulatedCamera::frame(const SceneSnapshot& s, int64_t k, core::Percept& out, Frame* full_out) {
  const bool tracking = s.track_colour != core::kColourNone;
  const bool full = !calibrated_ || stage_.full_due();
  if (s.time_ns < 0) return false;
  if (!(full || tracking)) {
    stage_.skip();
    return false;
  }
  const SimScene scene = scene_of(s);
  RenderOptions ro;
  ro.seed = seed_ * 1000003ull + static_cast<uint64_t>(k);
  ro.time_ns = s.time_ns;
  Frame stride_frame, window;
  bool have_stride = false;
  auto render_stride = [&]() -> const Frame& {
    if (!have_stride) {
      const auto r0 = Clock::now();
      RenderOptions rs = ro;
      rs.stride = stride_;
      stride_frame = render(scene, rs);
      have_stride = true;
      timing_.render_s += since(r0);
      ++timing_.full_frames;
    }
    return stride_frame;
  };
  if (!calibrated_) {
    out = stage_.calibrate(render_stride(), &s.gripper);
    calibrated_ = true;
  } else {
    if (tracking) {
      // The window tracking reads around the projected TCP, at full resolution.
      // What tracking reads (the perceiver says which pixels), at full resolution.
      RenderOptions rw = ro;
      if (!stage_.perceiver().tracking_box(board_.camera, s.gripper.tcp, s.track_colour, rw.roi_u0, rw.roi_v0, rw.roi_u1,
                                           rw.roi_v1)) {
        rw.roi_u0 = rw.roi_v0 = 0;
        rw.roi_u1 = rw.roi_v1 = 1;  // out of view: one pixel, nothing to track
      }
      const auto r0 = Clock::now();
      window = render(scene, rw);
      timing_.render_s += since(r0);
    }
    const auto p0 = Clock::now();
    const double render_before = timing_.render_s;
    out = tracking ? stage_.step(window, &s.gripper, s.track_colour, render_stride)
                   : stage_.step(render_stride(), &s.gripper, core::kColourNone);
    timing_.perceive_s += since(p0) - (timing_.render_s - render_before);
  }
  add_grasp_candidates(out);  // where the fingers may take each ring (geometry; a robot-side check follows)
  ++timing_.frames;
  if (full_out && have_stride) *full_out = stride_frame;
  return true;
}

}  // namespace surgauto::camera
