#pragma once
// Shared by the camera tests: random board layouts that the camera sees whole, and the ground
// truth computed independently of perception (closed forms for flat rings).
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include "surgauto/camera/frame.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::camera::testing {

/// The paper's grasp rule for a flat ring, in closed form: the point of the tube's centre circle
/// with the smallest |y|; when the circle crosses y = 0, the crossing with the smaller x.
inline Eigen::Vector3d flat_ring_grasp(const Eigen::Vector3d& c, double R) {
  if (std::abs(c.y()) >= R) return {c.x(), c.y() - std::copysign(R, c.y()), c.z()};
  return {c.x() - std::sqrt(R * R - c.y() * c.y()), 0.0, c.z()};
}

inline bool fully_in_image(const scene::CameraModel& cam, const Eigen::Vector3d& p, double radius, double margin_px) {
  for (int k = 0; k < 8; ++k) {
    const double th = k * M_PI / 4;
    for (double dz : {0.0, 0.012, 0.08}) {
      double u, v;
      if (!project(cam, p + Eigen::Vector3d(radius * std::cos(th), radius * std::sin(th), dz), u, v)) return false;
      if (u < margin_px || v < margin_px || u > cam.width - 1 - margin_px || v > cam.height - 1 - margin_px) return false;
    }
  }
  return true;
}

/// A random layout: 3 pegs and 3 rings (red, green, blue; yellow too when four is true), rings
/// lying flat and apart from each other and from the pegs, all in view. Seeded, reproducible.
inline scene::Board random_board(uint64_t seed, bool four = false) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> ux(0.33, 0.66), uy(-0.2, 0.2);
  scene::Board b = scene::paper_board();
  b.pegs.clear();
  b.rings.clear();
  const int n = four ? 4 : 3;
  const double R = 0.03, r = 0.006, pr = 0.006;
  for (int attempt = 0; attempt < 100000 && static_cast<int>(b.pegs.size()) < n; ++attempt) {
    const Eigen::Vector3d p(ux(gen), uy(gen), 0.0);
    bool ok = fully_in_image(b.camera, p, pr, 10);
    for (const auto& q : b.pegs) ok = ok && (q.base - p).norm() > 0.05;
    if (!ok) continue;
    scene::Peg peg;
    peg.colour = static_cast<scene::Colour>(b.pegs.size());
    peg.base = p;
    b.pegs.push_back(peg);
  }
  for (int attempt = 0; attempt < 100000 && static_cast<int>(b.rings.size()) < n; ++attempt) {
    const Eigen::Vector3d c(ux(gen), uy(gen), r);
    bool ok = fully_in_image(b.camera, c, R + r, 10);
    for (const auto& q : b.rings) ok = ok && (q.centre - c).norm() > 2 * (R + r) + 0.015;
    for (const auto& q : b.pegs) ok = ok && (q.base - c).head<2>().norm() > R + r + pr + 0.02;
    if (!ok) continue;
    scene::Ring ring;
    ring.colour = static_cast<scene::Colour>(b.rings.size());
    ring.centre = c;
    b.rings.push_back(ring);
  }
  return b;
}

inline std::string board_text(const scene::Board& b) {
  std::string s;
  for (const auto& r : b.rings)
    s += std::string(" ring ") + scene::colour_name(r.colour) + " (" + std::to_string(r.centre.x()) + ", " +
         std::to_string(r.centre.y()) + ")";
  for (const auto& p : b.pegs)
    s += std::string(" peg ") + scene::colour_name(p.colour) + " (" + std::to_string(p.base.x()) + ", " +
         std::to_string(p.base.y()) + ")";
  return s;
}

}  // namespace surgauto::camera::testing
