#pragma once
// The paper's perception on one RGB-D frame (Sec. III-C): crop to the workspace, subsample,
// RANSAC plane (PCL, fixed seed, single thread), remove the plane, colour id per point from the
// aligned colour image (HSV), Euclidean clustering per colour (PCL), ring/peg classification by shape, ring
// pose from a torus fit with the ring's model, grasp point by the paper's rule (base frame through
// the camera's extrinsics), pegs calibrated once and stored, and colour tracking of the held ring
// against the tool centre point (the paper's 70 px, as the 7.4 cm it is at 0.65 m, judged in 3-D).
// Output: core::Percept.
//
// Thresholds are in metres or follow the depth noise model, not in pixels or point counts, so that
// the verdicts do not depend on the viewpoint (docs/camera.md, "From any viewpoint").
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
  // The camera's depth noise (the D415 model, docs/camera.md): sigma_z = z^2 s / (f B), rounded to
  // the depth step. Margins a noisy point must not cross grow with it: a point is taken to lie on
  // a known object (gripper, calibrated peg) when, moved along its ray by up to noise_sigmas sigma
  // of its range, it meets the object inflated by the margin; an uncoloured point is an object only
  // above min_object_height and noise_sigmas sigma.
  double stereo_subpixel = 0.08;      ///< s, px
  double stereo_baseline = 0.055;     ///< B, m
  double depth_step = 0.001;          ///< depth quantum, m
  double noise_sigmas = 3.0;
  double min_object_height = 0.005;   ///< an uncoloured point this far above the plane belongs to an object, m
  double cluster_tolerance = 0.008;   ///< Euclidean clustering distance, at least, m
  double cluster_spacings = 3.0;      ///< and at least this many sample spacings at the group's farthest depth
  double min_group_area = 4e-5;       ///< groups covering less (m^2, seen from the camera) are noise: 9 samples at 0.65 m, stride 2
  double peg_min_height = 0.03;       ///< a peg stands at least this high above the plane (or 60 % of the board's shortest peg, if less), m
  double peg_max_radius = 0.016;      ///< and is at most this wide (from its points' centroid), m
  double ring_max_rms = 0.003;        ///< a ring's inlier rms is at most this plus 1.5 times its points' mean range sigma, m
  double ring_min_inliers = 0.7;      ///< and this fraction of its points lies within noise_sigmas sigma of the torus
  double partial_coverage = 0.75;     ///< angular coverage below this flags a partial ring
  /// A ring the image border cuts is reported only when its points cover at least this much of
  /// its circle (angular coverage about the fitted centre): with a fifth of it and less, the fit of
  /// the part in view was up to 4 cm off (docs/camera.md, "Rings the image border cuts").
  /// Above 1: never reported. Its sectors outside the image do not make it `partial`.
  double border_min_coverage = 0.5;
  bool fit_axis = true;               ///< fit the ring's axis tilt (else assume flat)
  double self_filter_margin = 0.006;  ///< gripper boxes inflated by this when removing own points, m
  double peg_filter_margin = 0.004;   ///< calibrated pegs inflated by this when removing their points, m
  double peg_match_distance = 0.05;   ///< farthest a found peg of a colour several pegs share may be from the board's, m
  ColourThresholds colours;
  // Tracking of the held ring, judged in 3-D: the paper's 70 px between the projected TCP and the
  // blob centroid meant 7.4 cm at 0.65 m but 4.6 cm at 1.05 m and 11 cm at 0.4 m.
  double track_threshold_m = 0.074;   ///< the paper's 70 px at 0.65 m, fx 615: blob (3-D, from depth) to TCP, m
  double track_threshold_px = 70.0;   ///< the paper's figure, kept for the window: at 0.65 m track() reads 1.5x this around the TCP (track_window_px)
  double track_depth_gate = 0.08;     ///< blob pixels farther than this from the TCP are ignored, m
  double track_min_blob_area = 6.7e-5;  ///< a blob covering less (m^2, at its depth) is not the ring: 60 px at 0.65 m
  /// Tracking reads every track_stride-th pixel in u and v (the pixels whose u and v are multiples
  /// of it, as `stride`); each read pixel stands for track_stride^2 pixels of the blob's area, and
  /// blobs are 8-connected between read neighbours. 0: the perception stride (width / 320 when
  /// that is 0; 1 with the voxel grid).
  int track_stride = 0;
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
  bool valid = false;     ///< the blob's 3-D position within track_threshold_m of the TCP
  double tcp_u = 0, tcp_v = 0;    ///< projected TCP, px
  double blob_u = 0, blob_v = 0;  ///< blob centroid, px
  double distance_px = 0;         ///< blob centroid to projected TCP, px (informative: the paper's measure)
  double distance_m = 0;          ///< blob's 3-D position (mean of its points with depth) to the TCP, m
  Eigen::Vector3d blob_centre = Eigen::Vector3d::Zero();  ///< that position (base frame)
  int blob_pixels = 0;            ///< pixels the blob stands for (read pixels times track_stride^2)
  int blob_depth_pixels = 0;      ///< read pixels of the blob with depth; 0: judged on the image alone (see track())
  bool seen_elsewhere = false;    ///< no blob near the TCP, but one of the colour beyond the depth gate (fallen)
  int empty_probes = 0;           ///< no blob: fewest probes of a ring hanging at the TCP seen empty (see track())
  bool hidden = false;            ///< valid with no blob: the ring can hang at the TCP hidden by the gripper
};

class Perceiver {
 public:
  /// The board gives what perception may know beforehand: the ring and peg models (radii), the
  /// colours expected, the workspace box, and which slot each peg takes (scene::peg_slots). Positions
  /// on the board are used for one thing only: to tell apart pegs of one colour, each found peg
  /// taking the slot of the board's peg of its colour nearest to it (within half the distance
  /// between the two nearest pegs of that colour, and at most peg_match_distance).
  explicit Perceiver(const scene::Board& board, PerceptionParams params = {});

  /// Perceives a frame and stores the pegs found as the calibration (the paper calibrates the
  /// pegs once at the start). The percept's pegs are those just found.
  /// Calling it again adds the pegs a frame shows that the calibration lacks (calibrated ones stay).
  core::Percept calibrate(const Frame& frame, Segmentation* segmentation = nullptr, const GripperPose* gripper = nullptr);
  /// Every peg the board expects is calibrated.
  bool calibration_complete() const noexcept {
    for (int c = 0; c < core::kMaxPegs; ++c)
      if (peg_expected_[static_cast<std::size_t>(c)] && !pegs_[static_cast<std::size_t>(c)].found) return false;
    return calibrated_;
  }

  /// Perceives a frame. gripper: the robot's gripper pose when known, whose own points are removed
  /// (self-filter). Pegs come from the calibration; without one they are detected in this frame
  /// and kPerceptPegsNotCalibrated is set. Deterministic: the same frame gives the same percept.
  core::Percept perceive(const Frame& frame, const GripperPose* gripper = nullptr,
                         Segmentation* segmentation = nullptr) const;

  /// Tracks the held ring of colour `colour` (0..3): projects tcp (base frame) into the image,
  /// finds the largest 8-connected blob of that colour in a window around it (pixels whose 3-D
  /// point is farther than track_depth_gate from the TCP or on a calibrated peg are ignored; so
  /// are blobs covering less than track_min_blob_area at their depth), and judges it in 3-D:
  /// valid when the mean of its points with depth is within track_threshold_m of the TCP (or the
  /// ring's reach 2R + r, if more; a blob
  /// without any depth, with no depth stream, is judged in the image against the same distance
  /// seen at the TCP's depth). Without a blob: lost when the colour is seen beyond the depth gate
  /// (fallen); else still valid (`hidden`) when a ring can hang at the TCP (flat, its tube between
  /// the fingers) with at most one of 32 probes round it seen empty (the view reaching beyond it):
  /// the gripper hides it. Cheap: reads only every track_stride-th pixel of tracking_box() (a probe
  /// outside it says nothing).
  TrackResult track(const Frame& frame, const Eigen::Vector3d& tcp, int colour) const;

  /// The same knowing the gripper's pose: the ring can hang only along the closing axis (either
  /// way), instead of at any heading about the TCP, so fewer falls go unnoticed under the hand.
  TrackResult track(const Frame& frame, const GripperPose& gripper, int colour) const;

  /// track() written into a percept: tracked_colour, tracking_valid, tracking_distance_px and
  /// the kPerceptTrackingLost flag.
  void track_into(core::Percept& percept, const Frame& frame, const Eigen::Vector3d& tcp, int colour) const;
  void track_into(core::Percept& percept, const Frame& frame, const GripperPose& gripper, int colour) const;

  /// Half-size (px) of the square window around the projected TCP that track() reads: 1.5 times
  /// the threshold distance seen at the TCP's depth (105 px at 0.65 m). 0 when behind the camera.
  /// The pixels track() reads for a TCP (a box [u0, u1) x [v0, v1), clamped to the image): the
  /// window around the projected TCP and the one around the point under it on the table (where a
  /// falling ring goes). False when the TCP does not project into the image. What a simulated
  /// camera renders for a tracking frame.
  bool tracking_box(const scene::CameraModel& camera, const Eigen::Vector3d& tcp, int colour, int& u0, int& v0, int& u1,
                    int& v1) const;
  static double track_window_px(const scene::CameraModel& camera, const Eigen::Vector3d& tcp,
                                const PerceptionParams& params);

  /// The pixel stride perceive() reads a frame of this width at, and the one track() reads at
  /// (what a simulated camera renders).
  int stride(int width) const noexcept;
  int track_stride(int width) const noexcept;

  bool calibrated() const noexcept { return calibrated_; }
  const std::array<core::PegPercept, core::kMaxPegs>& pegs() const noexcept { return pegs_; }
  const PerceptionParams& params() const noexcept { return params_; }

 private:
  core::Percept run(const Frame& frame, const GripperPose* gripper, bool use_calibration,
                    Segmentation* segmentation) const;
  TrackResult track_impl(const Frame& frame, const Eigen::Vector3d& tcp, const Eigen::Vector3d* closing_axis,
                         int colour) const;
  static void write_track(core::Percept& percept, const TrackResult& result, int colour);

  PerceptionParams params_;
  std::array<double, core::kColourCount> ring_major_{}, ring_minor_{};
  std::array<bool, core::kColourCount> ring_expected_{};
  std::array<double, core::kMaxPegs> peg_radius_{};
  std::array<bool, core::kMaxPegs> peg_expected_{};
  std::array<int, core::kMaxPegs> peg_colour_{};               // colour of the board's peg in each slot (-1: none)
  std::array<Eigen::Vector2d, core::kMaxPegs> peg_nominal_{};  // where the board puts it (x, y)
  std::array<double, core::kColourCount> peg_match_{};        // how far a found peg of a shared colour may be from its slot's
  std::array<int, core::kColourCount> colour_slot_{};         // slot of the colour's one peg; -1 none expected; -2 shared
  Eigen::Vector3d ws_min_, ws_max_;  // the workspace, widened in the table plane by the largest ring
  double table_height_ = 0;
  bool calibrated_ = false;
  std::array<core::PegPercept, core::kMaxPegs> pegs_{};
};

}  // namespace surgauto::camera
