#pragma once
// Model fits behind perception, pure Eigen: a torus of known radii fitted to a ring's cloud
// points (Levenberg-Marquardt on centre and axis tilt, started from an algebraic circle fit so that
// a partial arc still converges, then refined with a robust loss so that a few points of something
// else, e.g. of the ring's own peg, do not pull it), the paper's grasp-point rule on the fitted
// ring, and a peg (known radius, vertical) fitted to its points along their rays. All positions in
// the robot base frame.
#include <array>
#include <vector>

#include <Eigen/Core>

namespace surgauto::camera {

struct TorusFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double rms = 0.0;             ///< rms distance of the points to the fitted torus surface, m
  double inlier_rms = 0.0;      ///< the same over the inliers, m
  double inlier_fraction = 0;   ///< fraction of the points within 3 sigma of the surface
  bool ok = false;
};

/// Fits a torus of major radius R and minor radius r to pts. With fit_axis false the axis stays +z.
/// The axis is parametrised as normalise(a, b, 1): rings lying flat or tilted up to ~60 degrees.
/// sigma: per point, the scale of its error (m; e.g. its range noise); empty: 1 mm for all. After
/// the least-squares fit, a Cauchy-weighted refinement (scale 2.5 sigma) discounts outliers.
/// eye: the camera position, when known: more starts for a short arc seen from the side.
TorusFit fit_torus(const std::vector<Eigen::Vector3d>& pts, double major_radius, double minor_radius, bool fit_axis,
                   const std::vector<double>& sigma = {}, const Eigen::Vector3d* eye = nullptr);

/// Fraction of 16 equal angular sectors around the ring's axis that hold at least one point:
/// 1 for a ring seen whole, about 0.5 for a half-hidden one.
double angular_coverage(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& axis);

/// The 16 sectors of angular_coverage: sector k spans the angles [-pi + k pi / 8, -pi + (k + 1) pi / 8)
/// from u = axis.unitOrthogonal() toward axis x u; true where a point lies.
std::array<bool, 16> angular_sectors(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& centre,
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

/// Fits a vertical capped cylinder of the given radius standing on z = base_z to the points a
/// camera at `eye` saw of it, by maximum likelihood along the rays: each pixel's direction is exact
/// and its range is off by noise of sigma range_sigma[i], so the model's axis (x, y) and top height
/// minimise the robust (Huber) sum of (measured range - range at which the pixel's ray meets the
/// model) / sigma, and of the distance by which a pixel's ray misses the model. This uses the cap
/// and the side alike, from any viewpoint (a top view sees mostly the cap, a low one mostly the
/// side), is unbiased under range noise, and is not pulled by a partly hidden side, unlike a circle
/// fit of the points in the table plane. Started from the points' moments (Nelder-Mead, which does
/// not mind the cost's kinks where a ray starts to miss). range_sigma empty: 1 mm for all.
/// free_pts: points of the pixels next to the peg's that saw past it (range sigma free_sigma): the
/// model may not stop their rays more than 3 sigma short, which bounds the top from above when
/// the top face holds few samples.
PegFit fit_peg(const std::vector<Eigen::Vector3d>& pts, const std::vector<double>& range_sigma, double peg_radius,
               double base_z, const Eigen::Vector3d& eye, const std::vector<Eigen::Vector3d>& free_pts = {},
               const std::vector<double>& free_sigma = {});

/// The same with 1 mm for every point and the base at the lowest point.
PegFit fit_peg(const std::vector<Eigen::Vector3d>& pts, double peg_radius, const Eigen::Vector3d& eye);

}  // namespace surgauto::camera
