#pragma once
// The simulated camera of every loop (surgauto run, montecarlo, both examples): the D415 ray-cast
// renderer feeding the CameraStage (full point-cloud perception on every full_every-th frame and
// when tracking is lost, colour tracking of the held ring on every frame). Only the pixels a frame
// is read at are rendered: every stride-th pixel when a full perception runs, every
// track_stride-th pixel of the tracking box around the projected TCP when tracking (a frame with
// both renders the stride grid once, which holds the tracking pixels), into two frames kept from
// frame to frame (no full-size allocation or fill per frame; a rendered pixel has the same bits as
// in a full render, and a pixel not rendered for this frame holds no depth and black). The
// geometry of what stands still is kept between frames (RenderCache). The first frame calibrates
// the pegs.
#include <array>
#include <cstdint>

#include "surgauto/camera/camera_stage.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::camera {

/// What the camera needs to know about the world at one instant (fixed size: copied between
/// threads without allocating).
struct SceneSnapshot {
  int64_t time_ns = -1;  ///< time of the snapshot, ns (-1: none yet)
  int ring_count = 0;
  std::array<scene::Ring, core::kMaxRings> rings{};
  GripperPose gripper{};
  int32_t track_colour = core::kColourNone;  ///< what the controller asks the camera to track
};

/// Wall time spent per stage, for the loop's timing report.
struct CameraTiming {
  double render_s = 0, perceive_s = 0;
  int64_t frames = 0, full_frames = 0;
};

class SimulatedCamera {
 public:
  /// board: the static scene (table, pegs, camera model; the rings come with each snapshot).
  /// seed: frame k's noise is drawn from (seed, k) only.
  SimulatedCamera(const scene::Board& board, uint64_t seed, int full_every, PerceptionParams params = {});

  /// Frame k at the snapshot's instant. False (and `out` untouched) when the frame carries
  /// nothing new: no full perception due and nothing to track. full_out, when given, receives
  /// the full-perception frame (stride pixels) when one was rendered (pictures).
  bool frame(const SceneSnapshot& snapshot, int64_t frame_index, core::Percept& out, Frame* full_out = nullptr);

  const Perceiver& perceiver() const noexcept { return stage_.perceiver(); }
  const CameraStage& stage() const noexcept { return stage_; }
  const CameraTiming& timing() const noexcept { return timing_; }
  /// The pixel stride of full-perception frames, and of tracking frames.
  int stride() const noexcept { return stride_; }
  int track_stride() const noexcept { return track_stride_; }

 private:
  void set_scene(const SceneSnapshot& s);
  const Frame& render_grid(const RenderOptions& ro);
  const Frame& render_window(const RenderOptions& ro, const SceneSnapshot& s);

  scene::Board board_;
  uint64_t seed_;
  CameraStage stage_;
  int stride_ = 1, track_stride_ = 1;
  bool calibrated_ = false;
  CameraTiming timing_;
  SimScene scene_;                 // the board with the snapshot's rings and gripper
  Frame grid_;                     // the stride grid of the last full frame
  Frame window_;                   // the tracking box of the last tracking frame
  RenderCache grid_cache_, window_cache_;  // the still scene's geometry (one for both at one stride)
  bool have_grid_ = false;         // grid_ holds this frame's render
  std::array<int, 4> window_box_{0, 0, 0, 0};  // what window_ holds: u0, v0, u1, v1
};

}  // namespace surgauto::camera
