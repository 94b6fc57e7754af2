#pragma once
// The paper's perception on one RGB-D frame (Sec. III-C): crop to the workspace, subsample,
// RANSAC plane (PCL, fixed seed, single thread), remove the plane, Euclidean clustering (PCL),
// colour id per point from the aligned colour image (HSV), ring/peg classification by shape, ring
// pose from a torus fit with the ring's model, grasp point by the paper's rule (base frame through
// the camera's extrinsics), pegs calibrated once and stored, and colour tracking of the held ring
// against the projected tool centre point (70 px). Output: core::Percept.
//
// Speed: the organised cloud is subsampled by a pixel stride (default 2) instead of a voxel grid,
// RANSAC sees at most ransac_max_points of it, and clustering sees only the points above the plane.
#include <array>
#include <vector>

#include "surgauto/camera/colour_class.hpp"
#include "surgauto/camera/frame.hpp"
#include "surgauto/camera/gripper.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::camera {

struct PerceptionParams {
  int stride = 0;                     ///< take every stride-th pixel in u and v; 0: width / 320
  double voxel_leaf = 0.0;            ///< > 0: VoxelGrid of this leaf over all pixels instead (slower; for comparison)
  double plane_threshold = 0.004;     ///< RANSAC inlier distance, m
  int ransac_max_points = 4000;       ///< points RANSAC sees (evenly taken)
  int ransac_iterations = 200;
  double min_object_height = 0.005;   ///< a point this far above the plane belongs to an object, m
  double cluster_tolerance = 0.008;   ///< Euclidean clustering distance, m
  int min_cluster_points = 12;        ///< smaller clusters are noise
  int min_colour_points = 10;         ///< fewer points of one colour in a cluster are ignored
  double peg_min_height = 0.03;       ///< a peg stands at least this high above the plane, m
  double peg_max_radius = 0.016;      ///< and is at most this wide (from its points' centroid), m
  double ring_max_rms = 0.003;        ///< a ring fit worse than this is not a ring, m
  double partial_coverage = 0.75;     ///< angular coverage below this flags a partial ring
  bool fit_axis = true;               ///< fit the ring's axis tilt (else assume flat)
  double self_filter_margin = 0.006;  ///< gripper boxes inflated by this when removing own points, m
  double peg_filter_margin = 0.005;   ///< calibrated pegs removed with this margin before clustering, m
  ColourThresholds colours;
  // Tracking of the held ring.
  double track_threshold_px = 70.0;   ///< the paper's 70 pixels
  double track_depth_gate = 0.08;     ///< blob pixels farther than this from the TCP are ignored, m
  int track_min_blob_px = 60;         ///< a blob smaller than this is not the ring
};

/// What perception made of each group of points, for the annotated picture.
struct Segment {
  enum Kind { kRing, kPeg, kUnknown };
  Kind kind = kUnknown;
  int colour = -1;                 ///< colour id, -1 for none
  std::vector<std::size_t> pixels; ///< pixel indices (v * width + u) of its points
};
struct Segmentation {
  std::vector<Segment> segments;
  std::vector<std::size_t> table_pixels;  ///< sampled plane inliers
};

struct TrackResult {
  bool in_view = false;   ///< the TCP projects into the image
  bool blob = false;      ///< a blob of the ring's colour was found near the TCP
  bool valid = false;     ///< blob centroid within track_threshold_px of the projected TCP
  double tcp_u = 0, tcp_v = 0;    ///< projected TCP, px
  double blob_u = 0, blob_v = 0;  ///< blob centroid, px
  double distance_px = 0;
  int blob_pixels = 0;
};

class Perceiver {
 public:
  /// The board gives what perception may know beforehand: the ring and peg models (radii), the
  /// colours expected, the workspace box. Positions on the board are never used.
  explicit Perceiver(const scene::Board& board, PerceptionParams params = {});

  /// Perceives a frame and stores the pegs found as the calibration (the paper calibrates the
  /// pegs once at the start). The percept's pegs are those just found.
  core::Percept calibrate(const Frame& frame, Segmentation* segmentation = nullptr);

  /// Perceives a frame. gripper: the robot's gripper pose when known, whose own points are removed
  /// (self-filter). Pegs come from the calibration; without one they are detected in this frame
  /// and kPerceptPegsNotCalibrated is set. Deterministic: the same frame gives the same percept.
  core::Percept perceive(const Frame& frame, const GripperPose* gripper = nullptr,
                         Segmentation* segmentation = nullptr) const;

  /// Tracks the held ring of colour `colour` (0..3) in the colour image: projects tcp (base
  /// frame) into the image, finds the largest blob of that colour near it (pixels with depth far
  /// from the TCP and on calibrated pegs are ignored), valid when its centroid is within
  /// track_threshold_px. Cheap: looks only at a window around the projected TCP.
  TrackResult track(const Frame& frame, const Eigen::Vector3d& tcp, int colour) const;

  /// track() written into a percept: tracked_colour, tracking_valid, tracking_distance_px and
  /// the kPerceptTrackingLost flag.
  void track_into(core::Percept& percept, const Frame& frame, const Eigen::Vector3d& tcp, int colour) const;

  bool calibrated() const noexcept { return calibrated_; }
  const std::array<core::PegPercept, core::kMaxPegs>& pegs() const noexcept { return pegs_; }
  const PerceptionParams& params() const noexcept { return params_; }

 private:
  core::Percept run(const Frame& frame, const GripperPose* gripper, bool use_calibration,
                    Segmentation* segmentation) const;

  PerceptionParams params_;
  std::array<double, 4> ring_major_{}, ring_minor_{}, peg_radius_{};
  std::array<bool, 4> ring_expected_{}, peg_expected_{};
  Eigen::Vector3d ws_min_, ws_max_;
  double table_height_ = 0;
  bool calibrated_ = false;
  std::array<core::PegPercept, core::kMaxPegs> pegs_{};
};

}  // namespace surgauto::camera
