#pragma once
// Shared by the camera sector tests and bench_camera: random viewpoints over the sector of the
// hemisphere the Monte Carlo runs draw from, and random layouts seen from them (pegs and rings of
// random sizes anywhere in view inside the workspace; rings flat, threaded on their peg, beside it,
// or held in the gripper), with the ground truth the checks need (visible fraction of each object
// from the renderer itself, the grasp point in closed form). Every case is a pure function of
// (seed, index), so a failure prints the two numbers and the case can be replayed alone.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "surgauto/camera/frame.hpp"
#include "surgauto/camera/gripper.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/scene/board.hpp"
#include "test_camera_layouts.hpp"

namespace surgauto::camera::testing {

/// The sector of viewpoints: azimuth from +x about the board centre (the robot base is at
/// azimuth 180 deg), elevation above the table, distance from the board centre, in these ranges.
struct Sector {
  double azimuth_deg_max = 120.0;
  double elevation_deg_min = 25.0, elevation_deg_max = 90.0;
  double distance_min = 0.5, distance_max = 1.0;
};

struct Viewpoint {
  double azimuth_deg = 0, elevation_deg = 45, distance = 0.7;
  Eigen::Vector3d eye = Eigen::Vector3d::Zero();
};

inline const Eigen::Vector3d kBoardCentre{0.5, 0.0, 0.0};

inline Viewpoint viewpoint_at(double azimuth_deg, double elevation_deg, double distance) {
  Viewpoint v{azimuth_deg, elevation_deg, distance, Eigen::Vector3d::Zero()};
  const double az = azimuth_deg * M_PI / 180, el = elevation_deg * M_PI / 180;
  v.eye = kBoardCentre + distance * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  return v;
}

/// The D415 colour camera (640x480, fx = fy = 615) at the viewpoint, looking at the board centre.
inline scene::CameraModel d415_at(const Viewpoint& v) {
  scene::CameraModel cam;
  cam.base_from_camera = scene::look_at(v.eye, kBoardCentre);
  return cam;
}

/// A viewpoint drawn from the sector: uniform in azimuth, elevation and distance, and one case in
/// four on the sector's edges and corners (the extremes are where thresholds tuned to one
/// distance or one angle break).
inline Viewpoint random_viewpoint(std::mt19937_64& gen, const Sector& s = {}) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  double az = s.azimuth_deg_max * (2 * u01(gen) - 1);
  double el = s.elevation_deg_min + (s.elevation_deg_max - s.elevation_deg_min) * u01(gen);
  double d = s.distance_min + (s.distance_max - s.distance_min) * u01(gen);
  if (u01(gen) < 0.25) {
    const int corner = static_cast<int>(u01(gen) * 8);
    if (corner & 1) az = u01(gen) < 0.5 ? -s.azimuth_deg_max : s.azimuth_deg_max;
    el = corner & 2 ? s.elevation_deg_max : s.elevation_deg_min;
    d = corner & 4 ? s.distance_max : s.distance_min;
  }
  return viewpoint_at(az, el, d);
}

enum class RingState { kFlat, kThreaded, kBeside, kHeld };
inline const char* state_name(RingState s) {
  switch (s) {
    case RingState::kFlat: return "flat";
    case RingState::kThreaded: return "threaded";
    case RingState::kBeside: return "beside";
    case RingState::kHeld: return "held";
  }
  return "?";
}

struct SectorCase {
  uint64_t seed = 0;
  int index = 0;
  Viewpoint view;
  SimScene calib;  ///< the start of the task: pegs and the rings lying flat away from them, no gripper
  SimScene scene;  ///< the frame to perceive: every ring in its state, the gripper when there is one
  std::vector<RingState> state;  ///< per scene.board.rings entry
  std::vector<double> offset;    ///< threaded / beside: ring centre to peg axis in the table plane, m
  std::optional<GripperPose> gripper;
};

/// The seed of case `index` of a run with seed `seed`: splitmix64 of both (independent cases).
inline uint64_t case_seed(uint64_t seed, int index) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) + 0x632BE59BD9B4E019ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace detail {

inline bool peg_in_view(const scene::CameraModel& cam, const scene::Peg& p, double margin_px) {
  for (double dz : {0.0, p.height})
    for (int k = 0; k < 8; ++k) {
      const double th = k * M_PI / 4;
      double u, v;
      if (!project(cam, p.base + Eigen::Vector3d(p.radius * std::cos(th), p.radius * std::sin(th), dz), u, v)) return false;
      if (u < margin_px || v < margin_px || u > cam.width - 1 - margin_px || v > cam.height - 1 - margin_px) return false;
    }
  return true;
}

inline bool ring_in_view(const scene::CameraModel& cam, const Eigen::Vector3d& c, double R, double r, double margin_px) {
  for (int k = 0; k < 16; ++k) {
    const double th = k * M_PI / 8;
    for (double dz : {-r, r}) {
      double u, v;
      if (!project(cam, c + Eigen::Vector3d((R + r) * std::cos(th), (R + r) * std::sin(th), dz), u, v)) return false;
      if (u < margin_px || v < margin_px || u > cam.width - 1 - margin_px || v > cam.height - 1 - margin_px) return false;
    }
  }
  return true;
}

inline bool in_workspace(const scene::Board& b, const Eigen::Vector3d& p) {
  return p.x() >= b.workspace_min.x() && p.x() <= b.workspace_max.x() && p.y() >= b.workspace_min.y() &&
         p.y() <= b.workspace_max.y();
}

// Whether the gripper's boxes (inflated by margin) touch a peg or a ring of the board.
inline bool gripper_collides(const GripperPose& g, const scene::Board& b, double margin) {
  for (const auto& p : b.pegs)
    for (double z = 0; z <= p.height; z += 0.005)
      for (int k = 0; k < 8; ++k) {
        const double th = k * M_PI / 4;
        if (inside_gripper(g, p.base + Eigen::Vector3d(p.radius * std::cos(th), p.radius * std::sin(th), z), margin))
          return true;
      }
  for (const auto& r : b.rings)
    for (int k = 0; k < 32; ++k) {
      const double th = k * M_PI / 16;
      if (inside_gripper(g, r.centre + r.major_radius * Eigen::Vector3d(std::cos(th), std::sin(th), 0), margin + r.minor_radius))
        return true;
    }
  return false;
}

}  // namespace detail

/// Case `index` of the run `seed`: a viewpoint of the sector and a layout in its view.
///  - 1 to 4 colours, each a peg (height 6-10 cm, radius 6 mm) and a ring (major radius 3 cm
///    +-15 %, tube radius 6 mm +-20 %), all inside the workspace and wholly in the image;
///  - separations (table plane, centres): peg-peg >= 8 cm, ring-ring >= 7 cm (and the tubes apart),
///    ring-peg >= 8 cm except a ring and its own peg;
///  - each ring flat on the table (about half), threaded on its own peg (lying at its foot, centre
///    within 8 mm of the peg's axis), beside its own peg (centre 2-3 cm from the axis when the peg
///    then still passes through the hole, else lying just outside the peg), or, in about 40 % of the
///    cases, one ring held in the gripper at 12-22 cm (fingers around its tube);
///  - in about 20 % of the others an open gripper hovers over the board (occluding what is below).
inline SectorCase sector_case(uint64_t seed, int index, const Sector& sector = {}, bool force_hold = false) {
  SectorCase c;
  c.seed = seed;
  c.index = index;
  std::mt19937_64 gen(case_seed(seed, index));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto uni = [&](double a, double b) { return a + (b - a) * u01(gen); };
  c.view = random_viewpoint(gen, sector);
  scene::Board b = scene::paper_board();
  b.pegs.clear();
  b.rings.clear();
  b.camera = d415_at(c.view);
  const int colours = 3 + (u01(gen) < 0.5 ? 1 : 0);
  const double x0 = b.workspace_min.x(), x1 = b.workspace_max.x(), y0 = b.workspace_min.y(), y1 = b.workspace_max.y();

  // Pegs.
  for (int col = 0; col < colours; ++col) {
    for (int attempt = 0; attempt < 2000; ++attempt) {
      scene::Peg p;
      p.colour = static_cast<scene::Colour>(col);
      p.base = {uni(x0, x1), uni(y0, y1), b.table_height};
      p.height = uni(0.06, 0.10);
      bool ok = detail::peg_in_view(b.camera, p, 12);
      for (const auto& q : b.pegs) ok = ok && (q.base - p.base).head<2>().norm() >= 0.08;
      if (!ok) continue;
      b.pegs.push_back(p);
      break;
    }
  }
  // Ring states: one ring may go to the gripper.
  const bool hold = u01(gen) < 0.4 || force_hold;
  const int held_colour = hold ? static_cast<int>(u01(gen) * colours) : -1;
  auto ring_ok = [&](const scene::Ring& r, int own_peg_colour) {
    if (!detail::in_workspace(b, r.centre) || !detail::ring_in_view(b.camera, r.centre, r.major_radius, r.minor_radius, 12))
      return false;
    for (const auto& q : b.rings) {
      const double d = (q.centre - r.centre).head<2>().norm();
      if (d < std::max(0.07, q.major_radius + q.minor_radius + r.major_radius + r.minor_radius + 0.002)) return false;
    }
    for (const auto& p : b.pegs) {
      if (static_cast<int>(p.colour) == own_peg_colour) continue;
      const double d = (p.base - r.centre).head<2>().norm();
      if (d < std::max(0.08, r.major_radius + r.minor_radius + p.radius + 0.002)) return false;
    }
    return true;
  };
  std::vector<scene::Ring> held;
  for (int col = 0; col < colours; ++col) {
    scene::Ring ring;
    ring.colour = static_cast<scene::Colour>(col);
    ring.major_radius = 0.03 * uni(0.85, 1.15);
    ring.minor_radius = 0.006 * uni(0.8, 1.2);
    const double R = ring.major_radius, r = ring.minor_radius;
    const scene::Peg* own = nullptr;
    for (const auto& p : b.pegs)
      if (static_cast<int>(p.colour) == col) own = &p;
    RingState st = RingState::kFlat;
    const double pick = u01(gen);
    if (col == held_colour) st = RingState::kHeld;
    else if (own && pick < 0.3) st = RingState::kThreaded;
    else if (own && pick < 0.5) st = RingState::kBeside;
    if (st == RingState::kHeld) {
      held.push_back(ring);
      continue;
    }
    bool placed = false;
    double offset = 0;
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      if (st == RingState::kFlat) {
        ring.centre = {uni(x0, x1), uni(y0, y1), b.table_height + r};
        placed = ring_ok(ring, -1);
        // The start of the task (calibration frame) must not hide a ring near a peg.
      } else {
        const double th = uni(-M_PI, M_PI);
        if (st == RingState::kThreaded) {
          offset = uni(0.0, std::min(0.008, R - r - own->radius - 0.0005));
        } else {
          offset = uni(0.020, 0.030);
          if (offset + own->radius > R - r - 0.0005) offset = R + r + own->radius + uni(0.001, 0.010);
        }
        ring.centre = own->base + Eigen::Vector3d(offset * std::cos(th), offset * std::sin(th), r);
        placed = ring_ok(ring, col);
      }
    }
    if (!placed && st != RingState::kFlat) {  // no room by its peg from this view: lie flat
      st = RingState::kFlat;
      for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
        ring.centre = {uni(x0, x1), uni(y0, y1), b.table_height + r};
        placed = ring_ok(ring, -1);
      }
    }
    if (!placed) continue;
    b.rings.push_back(ring);
    c.state.push_back(st);
    c.offset.push_back(st == RingState::kFlat ? 0.0 : offset);
  }
  // The gripper: holding a ring, or hovering open over the board.
  const bool hover = held.empty() && u01(gen) < 0.2;
  for (int attempt = 0; attempt < 2000 && (!held.empty() || hover); ++attempt) {
    GripperPose g;
    g.yaw = uni(-M_PI, M_PI);
    if (!held.empty()) {
      scene::Ring ring = held.front();
      g.opening = 2 * ring.minor_radius;
      g.tcp = {uni(x0, x1), uni(y0, y1), b.table_height + uni(0.12, 0.22)};
      ring.centre = held_ring_centre(g, ring.major_radius, -1);
      double u, v;
      if (!ring_ok(ring, -1) || !project(b.camera, g.tcp, u, v) || u < 12 || v < 12 || u > b.camera.width - 13 ||
          v > b.camera.height - 13)
        continue;
      if (detail::gripper_collides(g, b, 0.005)) continue;
      // The camera must not be inside the gripper's column.
      if (inside_gripper(g, c.view.eye, 0.05)) continue;
      b.rings.push_back(ring);
      c.state.push_back(RingState::kHeld);
      c.offset.push_back(0.0);
      c.gripper = g;
      break;
    }
    g.opening = 0.08;
    g.tcp = {uni(x0, x1), uni(y0, y1), b.table_height + uni(0.03, 0.20)};
    double u, v;
    if (!project(b.camera, g.tcp, u, v) || u < 0 || v < 0 || u > b.camera.width - 1 || v > b.camera.height - 1) continue;
    if (detail::gripper_collides(g, b, 0.005) || inside_gripper(g, c.view.eye, 0.05)) continue;
    c.gripper = g;
    break;
  }
  c.scene.board = b;
  c.scene.gripper = c.gripper;
  c.calib.board = b;
  c.calib.board.rings.clear();
  for (std::size_t k = 0; k < b.rings.size(); ++k)
    if (c.state[k] == RingState::kFlat) c.calib.board.rings.push_back(b.rings[k]);
  return c;
}

inline std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b, c, d);
  return buf;
}

/// The case in words: how to replay it, the viewpoint, every object with its state.
inline std::string case_text(const SectorCase& c) {
  std::string s = "case " + std::to_string(c.index) + " of seed " + std::to_string(c.seed) +
                  " (replay: SURGAUTO_CAMERA_SECTOR_SEED=" + std::to_string(c.seed) +
                  " SURGAUTO_CAMERA_SECTOR_FIRST=" + std::to_string(c.index) + " SURGAUTO_CAMERA_SECTOR_CASES=1)\n";
  s += fmt("  view: azimuth %.1f deg, elevation %.1f deg, distance %.3f m", c.view.azimuth_deg, c.view.elevation_deg,
           c.view.distance) +
       fmt(", eye (%.4f, %.4f, %.4f)\n", c.view.eye.x(), c.view.eye.y(), c.view.eye.z());
  for (const auto& p : c.scene.board.pegs)
    s += std::string("  peg  ") + scene::colour_name(p.colour) +
         fmt(" base (%.4f, %.4f) height %.4f\n", p.base.x(), p.base.y(), p.height);
  for (std::size_t k = 0; k < c.scene.board.rings.size(); ++k) {
    const auto& r = c.scene.board.rings[k];
    s += std::string("  ring ") + scene::colour_name(r.colour) + " " + state_name(c.state[k]) +
         fmt(" centre (%.4f, %.4f, %.4f)", r.centre.x(), r.centre.y(), r.centre.z()) +
         fmt(" R %.4f r %.4f", r.major_radius, r.minor_radius) +
         (c.state[k] == RingState::kThreaded || c.state[k] == RingState::kBeside ? fmt(" offset %.4f", c.offset[k]) : "") + "\n";
  }
  if (c.gripper)
    s += fmt("  gripper tcp (%.4f, %.4f, %.4f) yaw %.4f", c.gripper->tcp.x(), c.gripper->tcp.y(), c.gripper->tcp.z(),
             c.gripper->yaw) +
         fmt(" opening %.4f\n", c.gripper->opening);
  return s;
}

/// Fraction of a ring's surface pixels (at the given stride) that are not hidden by anything else:
/// pixels of the scene's frame on the ring's surface over those of a frame with the ring alone.
inline double ring_visible_fraction(const SimScene& scene, std::size_t ring, int stride) {
  const auto& cam = scene.board.camera;
  const auto& rg = scene.board.rings[ring];
  RenderOptions opt = RenderOptions::ideal();
  opt.stride = stride;
  // Only the ring's rectangle (+ a margin) is rendered.
  int u0 = cam.width, u1 = 0, v0 = cam.height, v1 = 0;
  for (int k = 0; k < 16; ++k)
    for (double dz : {-rg.minor_radius, rg.minor_radius}) {
      const double th = k * M_PI / 8, rr = rg.major_radius + rg.minor_radius;
      double u, v;
      if (!project(cam, rg.centre + Eigen::Vector3d(rr * std::cos(th), rr * std::sin(th), dz), u, v)) continue;
      u0 = std::min(u0, static_cast<int>(u) - 3);
      u1 = std::max(u1, static_cast<int>(u) + 4);
      v0 = std::min(v0, static_cast<int>(v) - 3);
      v1 = std::max(v1, static_cast<int>(v) + 4);
    }
  opt.roi_u0 = std::max(0, u0);
  opt.roi_u1 = std::min(cam.width, u1);
  opt.roi_v0 = std::max(0, v0);
  opt.roi_v1 = std::min(cam.height, v1);
  SimScene alone;
  alone.board = scene.board;
  alone.board.pegs.clear();
  alone.board.rings = {rg};
  const Frame all = render(scene, opt), one = render(alone, opt);
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Eigen::Vector3d eye = cam.base_from_camera.translation();
  const Eigen::Vector3d a = rg.axis.normalized();
  auto on_ring = [&](const Frame& f, std::size_t i) {
    if (!f.has_depth(i)) return false;
    const Eigen::Vector3d p = rot * Eigen::Vector3d(f.xyz[3 * i], f.xyz[3 * i + 1], f.xyz[3 * i + 2]) + eye;
    const Eigen::Vector3d q = p - rg.centre;
    const double h = q.dot(a), rho = (q - h * a).norm();
    return std::abs(std::hypot(rho - rg.major_radius, h) - rg.minor_radius) < 2e-5;
  };
  int n_all = 0, n_one = 0;
  for (std::size_t i = 0; i < all.pixels(); ++i) {
    n_all += on_ring(all, i) ? 1 : 0;
    n_one += on_ring(one, i) ? 1 : 0;
  }
  return n_one > 0 ? static_cast<double>(n_all) / n_one : 0.0;
}

/// Area (m^2, each pixel (z / f)^2 at its depth) of the ring's pixels visible in the frame the options
/// render (their window and stride), noise off.
inline double ring_visible_area(const SimScene& scene, std::size_t ring, RenderOptions opt) {
  const auto& cam = scene.board.camera;
  const auto& rg = scene.board.rings[ring];
  opt.depth_noise = false;
  opt.quantise = false;
  opt.missing_fraction = 0.0;
  const Frame f = render(scene, opt);
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Eigen::Vector3d eye = cam.base_from_camera.translation();
  const Eigen::Vector3d a = rg.axis.normalized();
  const double focal = 0.5 * (cam.fx + cam.fy);
  double area = 0;
  for (std::size_t i = 0; i < f.pixels(); ++i) {
    if (!f.has_depth(i)) continue;
    const Eigen::Vector3d pc(f.xyz[3 * i], f.xyz[3 * i + 1], f.xyz[3 * i + 2]);
    const Eigen::Vector3d q = rot * pc + eye - rg.centre;
    const double h = q.dot(a), rho = (q - h * a).norm();
    if (std::abs(std::hypot(rho - rg.major_radius, h) - rg.minor_radius) < 2e-5) area += (pc.z() / focal) * (pc.z() / focal);
  }
  return area;
}

/// Fraction of a peg's top face pixels (full resolution) not hidden by anything else in the scene.
inline double peg_top_visible_fraction(const SimScene& scene, std::size_t peg) {
  const auto& cam = scene.board.camera;
  const auto& pg = scene.board.pegs[peg];
  const Eigen::Vector3d top = pg.base + Eigen::Vector3d(0, 0, pg.height);
  double uc, vc;
  if (!project(cam, top, uc, vc)) return 0.0;
  RenderOptions opt = RenderOptions::ideal();
  opt.roi_u0 = std::max(0, static_cast<int>(uc) - 40);
  opt.roi_u1 = std::min(cam.width, static_cast<int>(uc) + 41);
  opt.roi_v0 = std::max(0, static_cast<int>(vc) - 40);
  opt.roi_v1 = std::min(cam.height, static_cast<int>(vc) + 41);
  SimScene alone;
  alone.board = scene.board;
  alone.board.rings.clear();
  alone.board.pegs = {pg};
  const Frame all = render(scene, opt), one = render(alone, opt);
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Eigen::Vector3d eye = cam.base_from_camera.translation();
  auto on_top = [&](const Frame& f, std::size_t i) {
    if (!f.has_depth(i)) return false;
    const Eigen::Vector3d p = rot * Eigen::Vector3d(f.xyz[3 * i], f.xyz[3 * i + 1], f.xyz[3 * i + 2]) + eye;
    return std::abs(p.z() - top.z()) < 2e-5 && (p - top).head<2>().norm() <= pg.radius + 1e-6;
  };
  int n_all = 0, n_one = 0;
  for (std::size_t i = 0; i < all.pixels(); ++i) {
    n_all += on_top(all, i) ? 1 : 0;
    n_one += on_top(one, i) ? 1 : 0;
  }
  return n_one > 0 ? static_cast<double>(n_all) / n_one : 0.0;
}

/// Worst and 99th percentile of a list of errors (nearest rank).
struct Spread {
  double worst = 0, p99 = 0, median = 0;
  std::size_t n = 0;
};
inline Spread spread(std::vector<double> v) {
  Spread s;
  s.n = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.worst = v.back();
  s.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * v.size())) - 1)];
  s.median = v[(v.size() - 1) / 2];
  return s;
}

inline int env_int(const char* name, int fallback) {
  const char* e = std::getenv(name);
  return e && *e ? std::atoi(e) : fallback;
}
inline uint64_t env_u64(const char* name, uint64_t fallback) {
  const char* e = std::getenv(name);
  return e && *e ? std::strtoull(e, nullptr, 10) : fallback;
}

}  // namespace surgauto::camera::testing
