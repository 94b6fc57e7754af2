#pragma once
// Boards and scripts shared by the physics world's tests and benchmark.
#include "surgauto/scene/board.hpp"
#include "surgauto/sim/sim_world.hpp"

namespace surgauto::sim::testing {

inline constexpr double kMajor = 0.03, kMinor = 0.006, kPegRadius = 0.005, kPegHeight = 0.08;

inline scene::Peg peg_at(double x, double y, scene::Colour c = scene::Colour::kRed) {
  scene::Peg p;
  p.colour = c;
  p.base = {x, y, 0.0};
  p.radius = kPegRadius;
  p.height = kPegHeight;
  return p;
}

inline scene::Ring ring_at(const Eigen::Vector3d& centre, scene::Colour c = scene::Colour::kRed) {
  scene::Ring r;
  r.colour = c;
  r.centre = centre;
  r.major_radius = kMajor;
  r.minor_radius = kMinor;
  return r;
}

/// One red peg at (0.5, 0) and one red ring at `centre`.
inline scene::Board one_peg_one_ring(const Eigen::Vector3d& centre) {
  scene::Board b;
  b.pegs = {peg_at(0.5, 0.0)};
  b.rings = {ring_at(centre)};
  return b;
}

/// A hand out of the way of everything on the board.
inline HandStart hand_away() {
  HandStart h;
  h.position = {0.3, -0.25, 0.3};
  return h;
}

/// Three rings lying flat on the table beside their pegs (the paper's layout, R 3 cm, r 6 mm).
inline scene::Board three_rings_at_rest() {
  scene::Board b = scene::paper_board();
  for (auto& p : b.pegs) {
    p.radius = kPegRadius;
    p.height = kPegHeight;
  }
  for (auto& r : b.rings) {
    r.major_radius = kMajor;
    r.minor_radius = kMinor;
    r.centre.z() = kMinor;
  }
  return b;
}

/// Where the hand straddles ring 0's tube at its +y side (pads closing along y), just off the table.
inline HandStart hand_at_tube(const scene::Ring& r, double opening) {
  HandStart h;
  h.position = {r.centre.x(), r.centre.y() + r.major_radius, r.centre.z() - r.minor_radius + 0.011};
  h.opening = opening;
  return h;
}

}  // namespace surgauto::sim::testing
