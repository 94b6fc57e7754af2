#pragma once
// Private to the camera adapter: the depth noise model and the "is this point on a known object"
// tests that perception and tracking share. A depth camera's error lies along the pixel's ray
// (the pixel direction is exact, the range is not), so a point is taken to be on a known object
// (the gripper, a calibrated peg) when the point moved along its own ray by up to k sigma of its
// range meets the object inflated by a small margin. A fixed margin in metres is not enough: the
// D415's range noise grows with the square of the depth (about 1 mm at 0.65 m, 3.7 mm at 1.25 m).
#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "surgauto/camera/gripper.hpp"

namespace surgauto::camera::detail {

/// Sigma of the depth (camera z) of a stereo camera at depth z: sigma_z = z^2 s / (f B), combined
/// with the rounding to the depth step (uniform: step / sqrt(12)).
struct DepthNoise {
  double per_z2 = 0.0;  ///< s / (f B), 1/m
  double step = 0.0;    ///< depth quantum, m
  double sigma_z(double z) const noexcept {
    const double s = per_z2 * z * z;
    return std::sqrt(s * s + step * step / 12.0);
  }
  /// Sigma of the range along the ray of a point at camera depth z and range `range`.
  double sigma_range(double z, double range) const noexcept { return z > 0 ? sigma_z(z) * range / z : 0.0; }
};

/// Whether the segment [p - h d, p + h d] (d unit) meets the box (centre, unit axes as columns,
/// half extents) inflated by margin: slab clipping in the box frame.
inline bool segment_meets_box(const Eigen::Vector3d& p, const Eigen::Vector3d& d, double h, const Box& b, double margin) {
  const Eigen::Vector3d lp = b.axes.transpose() * (p - b.centre);
  const Eigen::Vector3d ld = b.axes.transpose() * d;
  double t0 = -h, t1 = h;
  for (int k = 0; k < 3; ++k) {
    const double e = b.half[k] + margin;
    if (std::abs(ld[k]) < 1e-15) {
      if (std::abs(lp[k]) > e) return false;
      continue;
    }
    double ta = (-e - lp[k]) / ld[k], tb = (e - lp[k]) / ld[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Whether the segment [p - h d, p + h d] (d unit) meets the solid vertical cylinder of axis
/// (cx, cy), radius `radius`, between heights z0 and z1.
inline bool segment_meets_cylinder(const Eigen::Vector3d& p, const Eigen::Vector3d& d, double h, double cx, double cy,
                                   double radius, double z0, double z1) {
  double t0 = -h, t1 = h;
  // Slab z0 <= z <= z1.
  if (std::abs(d.z()) < 1e-15) {
    if (p.z() < z0 || p.z() > z1) return false;
  } else {
    double ta = (z0 - p.z()) / d.z(), tb = (z1 - p.z()) / d.z();
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  // Inside the infinite cylinder: a t^2 + 2 b t + c <= 0.
  const double ox = p.x() - cx, oy = p.y() - cy;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = ox * d.x() + oy * d.y();
  const double c = ox * ox + oy * oy - radius * radius;
  if (a < 1e-15) return c <= 0;
  const double disc = b * b - a * c;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  return std::max(t0, (-b - s) / a) <= std::min(t1, (-b + s) / a);
}

}  // namespace surgauto::camera::detail
