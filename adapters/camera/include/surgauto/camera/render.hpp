#pragma once
// The simulated RGB-D camera: ray casts every pixel analytically through the scene (table plane,
// pegs as capped cylinders, rings as tori, the gripper and extra objects as boxes) into an
// organised cloud and an aligned colour image, then applies the D415-like depth model (stereo
// noise sigma_z = z^2 s / (f B), 1 mm quantisation, missing pixels, minimum range) and colour noise,
// all drawn from a counter-based generator keyed by (seed, pixel): a frame is reproducible bit for
// bit and does not depend on the order pixels are visited.
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "surgauto/camera/frame.hpp"
#include "surgauto/camera/gripper.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::camera {

/// What is in front of the camera: the board plus the robot's gripper and anything else.
struct SimScene {
  scene::Board board;
  std::optional<GripperPose> gripper;  ///< drawn when set
  std::vector<Box> extras;             ///< extra objects (unknown to the task)
};

struct RenderOptions {
  uint64_t seed = 1;            ///< generator seed (use a different one per frame)
  int64_t time_ns = 0;          ///< stamped on the frame
  bool depth_noise = true;      ///< stereo noise on z
  bool quantise = true;         ///< depth in whole millimetres
  double missing_fraction = 0.01;  ///< pixels without depth, drawn at random
  double min_range = 0.16;      ///< closer than this: no depth, m
  double baseline = 0.055;      ///< stereo baseline B, m
  double subpixel = 0.08;       ///< stereo subpixel accuracy s, px
  double colour_noise = 2.0;    ///< sigma of the per-channel colour noise, 0..255 units
  bool no_depth = false;        ///< drop every depth pixel (a failed depth stream)
  /// Render only the pixels a consumer will read (the rest stay without depth and black): a
  /// window [roi_u0, roi_u1) x [roi_v0, roi_v1) (clamped to the image; empty = whole image) and
  /// every stride-th pixel in u and v. A rendered pixel has the same bits as in a full render.
  int roi_u0 = 0, roi_v0 = 0, roi_u1 = 0, roi_v1 = 0;
  int stride = 1;

  /// No noise, no quantisation, nothing missing: the ideal frame (ground-truth tests).
  static RenderOptions ideal() {
    RenderOptions o;
    o.depth_noise = false;
    o.quantise = false;
    o.missing_fraction = 0.0;
    o.colour_noise = 0.0;
    return o;
  }
};

/// Renders one frame of the scene from scene.board.camera. Throws std::invalid_argument on a
/// non-finite or impossible camera model.
Frame render(const SimScene& scene, const RenderOptions& options);

/// The same into a frame the caller keeps (no full-size allocation and fill per frame): a frame
/// whose arrays do not have the camera's size is first resized (every pixel without depth and
/// black); then every pixel of the window and stride grid is written (what it renders, or without
/// depth and black) and the other pixels are left as they were. Those pixels get the bits render()
/// gives them.
void render_into(const SimScene& scene, const RenderOptions& options, Frame& frame);

/// What render_into() keeps from one frame to the next of one camera looking at a mostly still
/// scene: per pixel of one stride grid, the noise-free geometry (whether the ray hits, the depth
/// along the optical axis, shade and paint colour) of the table, pegs and rings. A pixel inside the
/// screen rectangle of the gripper or an extra object is cast anew every frame; one of a ring that
/// moved, appeared or went (its old and new rectangles) is cast anew once; a change of camera,
/// table, pegs or stride starts over. The noise is drawn every frame, so a frame has the bits it has
/// without the cache.
class RenderCache {
 public:
  RenderCache() = default;

 private:
  friend void render_into(const SimScene&, const RenderOptions&, Frame&, RenderCache*);
  bool primed_ = false;
  int stride_ = 0, grid_w_ = 0;
  scene::CameraModel camera_;
  double table_height_ = 0;
  std::vector<scene::Peg> pegs_;
  std::vector<scene::Ring> rings_;
  std::vector<uint8_t> state_;             // per grid pixel: 0 not known, 1 hits nothing, 2 hits
  std::vector<double> z_, shade_;          // of a pixel that hits
  std::vector<std::array<uint8_t, 3>> rgb_;
};

/// render_into() keeping the still scene's geometry in `cache` (null: none): the same bits.
void render_into(const SimScene& scene, const RenderOptions& options, Frame& frame, RenderCache* cache);

/// Colour of the table surface (neutral, low saturation).
inline constexpr std::array<unsigned char, 3> kTableRgb{172, 166, 156};

}  // namespace surgauto::camera
