#pragma once
// Model fits behind perception, pure Eigen: a torus of known radii fitted to a ring's cloud
// points (Levenberg-Marquardt on centre and axis tilt, started from an algebraic circle fit so that
// a partial arc still converges), the paper's grasp-point rule on the fitted ring, and a peg (known
// radius, vertical) fitted to its points. All positions in the robot base frame.
#include <vector>

#include <Eigen/Core>

namespace surgauto::camera {

struct TorusFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double rms = 0.0;  ///< rms distance of the points to the fitted torus surface, m
  bool ok = false;
};

/// Fits a torus of major radius R and minor radius r to pts. With fit_axis false the axis stays +z.
/// The axis is parametrised as normalise(a, b, 1): rings lying flat or tilted up to ~60 degrees.
TorusFit fit_torus(const std::vector<Eigen::Vector3d>& pts, double major_radius, double minor_radius,
                   bool fit_axis);

/// Fraction of 16 equal angular sectors around the ring's axis that hold at least one point:
/// 1 for a ring seen whole, about 0.5 for a half-hidden one.
double angular_coverage(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& axis);

/// The grasp point (the paper: "using the model of the ring and considering the minimum distance
/// to the x-axis from the robot base frame"): the point of the tube's centre circle (centre, axis,
/// major radius) nearest to the base x-axis measured in the table plane, i.e. with the smallest
/// |y|. When the circle crosses y = 0 there are two such points; the one nearer the robot (smaller
/// x) is taken, so the choice is continuous as the ring moves.
Eigen::Vector3d grasp_point(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis, double major_radius);

struct PegFit {
  Eigen::Vector3d top = Eigen::Vector3d::Zero();  ///< centre of the top face
  bool ok = false;
};

/// Fits a vertical peg of the given radius to its points: the top from the highest band of points,
/// the axis from a circle fit of known radius to the side points. eye: camera position (base frame),
/// used only to start the circle fit on the far side of the visible half.
PegFit fit_peg(const std::vector<Eigen::Vector3d>& pts, double peg_radius, const Eigen::Vector3d& eye);

}  // namespace surgauto::camera
