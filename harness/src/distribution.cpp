// The Monte Carlo's distributions of episodes (distribution.hpp).
#include "distribution.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "surgauto/camera/frame.hpp"
#include "surgauto/core/random.hpp"

namespace surgauto::harness {
namespace {

constexpr double kPi = 3.141592653589793;

double planar(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); }

// The earlier distribution, unchanged (`--distribution paper`).
Scenario paper_distribution(uint64_t seed, int index, const FaultRates& rates) {
  core::SplitMix64 g(seed * 0x2545F4914F6CDD1Dull + static_cast<uint64_t>(index) * 7919 + 3);
  Scenario s = paper_scenario();
  s.name = "episode-" + std::to_string(index);
  s.camera_seed = g.next() >> 20;
  s.ik_seed = g.next() >> 20;
  // Pegs along the far side, rings in the near half: every ring at least 10 cm from every peg and
  // 9 cm from every other ring.
  for (int attempt = 0; attempt < 1000; ++attempt) {
    bool ok = true;
    for (auto& p : s.board.pegs) p.base = {g.uniform(0.52, 0.66), g.uniform(-0.24, 0.24), 0.0};
    for (auto& r : s.board.rings) r.centre = {g.uniform(0.34, 0.48), g.uniform(-0.22, 0.22), r.minor_radius};
    for (std::size_t i = 0; i < s.board.pegs.size() && ok; ++i)
      for (std::size_t j = i + 1; j < s.board.pegs.size(); ++j) ok = ok && planar(s.board.pegs[i].base, s.board.pegs[j].base) > 0.10;
    for (const auto& r : s.board.rings)
      for (const auto& p : s.board.pegs) ok = ok && planar(r.centre, p.base) > 0.12;
    for (std::size_t i = 0; i < s.board.rings.size() && ok; ++i)
      for (std::size_t j = i + 1; j < s.board.rings.size(); ++j) ok = ok && planar(s.board.rings[i].centre, s.board.rings[j].centre) > 0.09;
    if (ok) break;
  }
  for (std::size_t i = s.sequence.size(); i > 1; --i) std::swap(s.sequence[i - 1], s.sequence[g.next() % i]);
  if (g.uniform() < rates.drop) {
    Fault f;
    f.kind = FaultKind::kDropRing;
    f.carry_fraction = g.uniform(0.25, 0.6);
    f.ring = s.sequence[g.next() % s.sequence.size()];
    s.faults.push_back(f);
  }
  if (g.uniform() < rates.move) {
    Fault f;
    f.kind = FaultKind::kMoveRing;
    f.approach_fraction = g.uniform(0.2, 0.5);
    f.ring = s.sequence[g.next() % s.sequence.size()];
    const double a = g.uniform(0, 2 * kPi);
    f.by = Eigen::Vector2d(0.03 * std::cos(a), 0.03 * std::sin(a));
    s.faults.push_back(f);
  }
  return s;
}

bool inside(const PlacementRegion& r, const Eigen::Vector3d& p) {
  const double rho = std::hypot(p.x(), p.y());
  return p.x() >= r.x_min && p.x() <= r.x_max && p.y() >= r.y_min && p.y() <= r.y_max && rho >= r.r_min && rho <= r.r_max;
}

bool separated(const scene::Board& b) {
  for (std::size_t i = 0; i < b.pegs.size(); ++i)
    for (std::size_t j = i + 1; j < b.pegs.size(); ++j)
      if (planar(b.pegs[i].base, b.pegs[j].base) < 0.08) return false;
  for (const auto& r : b.rings)
    for (const auto& p : b.pegs)
      if (planar(r.centre, p.base) < 0.08) return false;
  for (std::size_t i = 0; i < b.rings.size(); ++i)
    for (std::size_t j = i + 1; j < b.rings.size(); ++j)
      if (planar(b.rings[i].centre, b.rings[j].centre) < 0.07) return false;
  return true;
}

bool in_view(const scene::Board& b) { return out_of_view(b).empty(); }

constexpr double kAimOffset = 0.08;  // m: the camera's aim point from the board centre, in x and y each

// A drop while carrying, the first fault drawn (wide and board alike).
void draw_drop(core::SplitMix64& g, Scenario& s, const FaultRates& rates) {
  if (s.sequence.empty() || !(g.uniform() < rates.drop)) return;
  Fault f;
  f.kind = FaultKind::kDropRing;
  f.carry_fraction = g.uniform(0.2, 0.7);
  f.ring = s.sequence[g.next() % static_cast<uint64_t>(s.sequence.size())];
  s.faults.push_back(f);
}

// The last draws of an episode, the same for wide and board: a missed grasp, late or dropped
// frames, the rates and the table height (in this order: an episode's earlier draws stay as they were).
void draw_tail(core::SplitMix64& g, Scenario& s, const FaultRates& rates) {
  if (!s.sequence.empty() && g.uniform() < rates.miss) {
    Fault f;
    f.kind = FaultKind::kMissGrasp;
    f.ring = s.sequence[g.next() % static_cast<uint64_t>(s.sequence.size())];
    s.faults.push_back(f);
  }
  if (g.uniform() < rates.frames) {
    Fault f;
    const bool late = g.uniform() < 0.5;
    f.kind = late ? FaultKind::kLateFrames : FaultKind::kDropFrames;
    f.from = g.uniform(1.0, 15.0);
    f.to = f.from + (late ? g.uniform(0.5, 2.0) : g.uniform(0.2, 0.8));
    if (late) f.delay_ms = static_cast<int>(g.uniform(40.0, 150.0));
    s.faults.push_back(f);
  }
  // The rates users run the core and the camera at: libfranka's 1 kHz, ros2_control's controller
  // managers at 250 Hz - 2 kHz; the D415's 15, 30 and 60 fps. Drawn last (with the table height
  // below), so that the layout, the camera and the faults of an episode are those the same seed
  // drew before these were drawn.
  static constexpr std::array<int, 4> kRobotHz = {250, 500, 1000, 2000};
  static constexpr std::array<int, 3> kCameraHz = {15, 30, 60};
  s.robot_hz = kRobotHz[g.next() % kRobotHz.size()];
  s.camera_hz = kCameraHz[g.next() % kCameraHz.size()];
  // The table 8 cm below to 5 cm above the robot's base plane (a robot mounted beside the table,
  // on it, or on a riser): the board, its pegs and rings, the camera and the workspace's floor
  // move together, so the image is the one drawn above; what changes is where the arm reaches.
  const double dz = g.uniform(-0.08, 0.05);
  s.board.table_height += dz;
  for (auto& p : s.board.pegs) p.base.z() += dz;
  for (auto& r : s.board.rings) r.centre.z() += dz;
  s.board.workspace_min.z() += dz;
  s.board.camera.look(s.board.camera.eye + Eigen::Vector3d(0, 0, dz), s.board.camera.target + Eigen::Vector3d(0, 0, dz));
}

Scenario wide_distribution(uint64_t seed, int index, const FaultRates& rates) {
  core::SplitMix64 g(seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(index) * 0xD1B54A32D192ED03ull + 11);
  Scenario s = paper_scenario();
  s.name = "episode-" + std::to_string(index);
  s.camera_seed = g.next() >> 20;
  s.ik_seed = g.next() >> 20;
  s.time_limit = 120.0;
  const PlacementRegion region;
  // Object models: ring major radius 3 cm +-15 %, tube 6 mm +-20 %, peg height 6 .. 10 cm.
  for (auto& r : s.board.rings) {
    r.major_radius = 0.03 * g.uniform(0.85, 1.15);
    r.minor_radius = 0.006 * g.uniform(0.8, 1.2);
    r.axis = Eigen::Vector3d::UnitZ();
  }
  for (auto& p : s.board.pegs) p.height = g.uniform(0.06, 0.10);
  // The camera on a sector of the hemisphere over the board centre, then the layout uniform over
  // the region by rejection until the separations hold and every peg and ring is wholly in the
  // image (a set-up the camera cannot see is not a task: a camera drawn too close for any layout
  // to fit is drawn again).
  const Eigen::Vector3d centre(0.5, 0.0, s.board.table_height);
  auto draw = [&](double z) {
    for (;;) {
      const Eigen::Vector3d p(g.uniform(region.x_min, region.x_max), g.uniform(region.y_min, region.y_max), z);
      if (inside(region, p)) return p;
    }
  };
  for (bool placed = false; !placed;) {
    const double az = g.uniform(-120.0, 120.0) * kPi / 180.0, el = g.uniform(25.0, 88.0) * kPi / 180.0;
    const double dist = g.uniform(0.5, 1.0);
    // Aimed at a point up to 8 cm from the board centre (in x and y each): a camera a user
    // mounts is not aimed at the middle of the board to the centimetre, and the rings it then
    // sees near the image border are where perception and the looks aside are tried hardest.
    const Eigen::Vector3d aim = centre + Eigen::Vector3d(g.uniform(-kAimOffset, kAimOffset), g.uniform(-kAimOffset, kAimOffset), 0.0);
    s.board.camera.look(centre + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)), aim);
    for (int attempt = 0; attempt < 2000 && !placed; ++attempt) {
      for (auto& p : s.board.pegs) p.base = draw(s.board.table_height);
      for (auto& r : s.board.rings) r.centre = draw(s.board.table_height + r.minor_radius);
      placed = separated(s.board) && in_view(s.board);
    }
  }
  // A random order.
  for (std::size_t i = s.sequence.size(); i > 1; --i) std::swap(s.sequence[i - 1], s.sequence[g.next() % i]);
  // Faults, each drawn on its own.
  const int n = static_cast<int>(s.sequence.size());
  draw_drop(g, s, rates);
  if (g.uniform() < rates.move) {
    // Moved 2 .. 4 cm in a direction that keeps the board's separations and the region.
    Fault f;
    f.kind = FaultKind::kMoveRing;
    f.approach_fraction = g.uniform(0.2, 0.5);
    f.ring = s.sequence[g.next() % static_cast<uint64_t>(n)];
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double a = g.uniform(0, 2 * kPi), d = g.uniform(0.02, 0.04);
      scene::Board moved = s.board;
      for (auto& r : moved.rings)
        if (static_cast<int>(r.colour) == f.ring) r.centre += Eigen::Vector3d(d * std::cos(a), d * std::sin(a), 0.0);
      bool ok = separated(moved) && in_view(moved);
      for (const auto& r : moved.rings) ok = ok && inside(region, r.centre);
      if (ok) {
        f.by = Eigen::Vector2d(d * std::cos(a), d * std::sin(a));
        s.faults.push_back(f);
        break;
      }
    }
  }
  draw_tail(g, s, rates);
  return s;
}

}  // namespace

const char* distribution_name(Distribution d) noexcept {
  switch (d) {
    case Distribution::kWide: return "wide";
    case Distribution::kPaper: return "paper";
    case Distribution::kBoard: return "board";
  }
  return "?";
}

std::optional<Distribution> distribution_from_name(const std::string& name) {
  if (name == "wide") return Distribution::kWide;
  if (name == "paper") return Distribution::kPaper;
  if (name == "board") return Distribution::kBoard;
  return std::nullopt;
}

Scenario board_scenario(const scene::Board& base, int stages, uint64_t seed, int index, const FaultRates& rates) {
  core::SplitMix64 g(seed * 0xBF58476D1CE4E5B9ull + static_cast<uint64_t>(index) * 0x94D049BB133111EBull + 17);
  Scenario s;
  s.name = "episode-" + std::to_string(index);
  s.board = base;
  s.camera_seed = g.next() >> 20;
  s.ik_seed = g.next() >> 20;
  const int rings = static_cast<int>(base.rings.size());
  s.time_limit = std::max(120.0, 40.0 * rings * std::max(1, stages));
  for (const auto& r : base.rings) s.sequence.push_back(static_cast<int>(r.colour));
  // Put down by hand: the whole board moved and turned about its middle (the pegs' centroid).
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();
  for (const auto& p : base.pegs) mid += p.base;
  if (!base.pegs.empty()) mid /= static_cast<double>(base.pegs.size());
  auto reachable = [](const Eigen::Vector3d& p) {
    const double rho = std::hypot(p.x(), p.y());
    return rho >= 0.30 && rho <= 0.74;
  };
  for (int attempt = 0; attempt < 256; ++attempt) {
    const double a = g.uniform(-6.0, 6.0) * kPi / 180.0, dx = g.uniform(-0.02, 0.02), dy = g.uniform(-0.02, 0.02);
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    auto move = [&](const Eigen::Vector3d& p) {
      Eigen::Vector3d q = mid + rot * (p - mid) + Eigen::Vector3d(dx, dy, 0.0);
      q.z() = p.z();
      return q;
    };
    scene::Board b = base;
    bool ok = true;
    for (auto& p : b.pegs) ok = ok && reachable(p.base = move(p.base));
    for (auto& r : b.rings) {
      r.centre = move(r.centre);
      r.axis = rot * r.axis;
      ok = ok && reachable(r.centre);
    }
    if (ok || attempt == 255) {
      if (ok) s.board = b;
      break;
    }
  }
  // The camera as the wide distribution draws it, until the whole board is in view (at most 20000
  // draws; a board no camera of the sector sees keeps the task's own camera).
  const Eigen::Vector3d centre(mid.x(), mid.y(), s.board.table_height);
  const scene::CameraModel own = s.board.camera;
  bool seen = false;
  for (int attempt = 0; attempt < 20000 && !seen; ++attempt) {
    const double az = g.uniform(-120.0, 120.0) * kPi / 180.0, el = g.uniform(25.0, 88.0) * kPi / 180.0;
    const double dist = g.uniform(0.5, 1.0);
    const Eigen::Vector3d aim = centre + Eigen::Vector3d(g.uniform(-kAimOffset, kAimOffset), g.uniform(-kAimOffset, kAimOffset), 0.0);
    s.board.camera.look(centre + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)), aim);
    seen = in_view(s.board);
  }
  if (!seen) s.board.camera = own;
  // A random order, and the faults as for wide.
  for (std::size_t i = s.sequence.size(); i > 1; --i) std::swap(s.sequence[i - 1], s.sequence[g.next() % i]);
  const int n = static_cast<int>(s.sequence.size());
  draw_drop(g, s, rates);
  if (n > 0 && g.uniform() < rates.move) {
    // Moved 1.5 .. 3.5 cm: a ring around a peg stays around it (it slides round the peg), a ring
    // that lay free stays clear of every peg, and no ring comes within 1 cm of another.
    Fault f;
    f.kind = FaultKind::kMoveRing;
    f.approach_fraction = g.uniform(0.2, 0.5);
    f.ring = s.sequence[g.next() % static_cast<uint64_t>(n)];
    for (int attempt = 0; attempt < 64; ++attempt) {
      const double a = g.uniform(0, 2 * kPi), d = g.uniform(0.015, 0.035);
      const Eigen::Vector3d by(d * std::cos(a), d * std::sin(a), 0.0);
      bool ok = true;
      scene::Board moved = s.board;
      for (auto& r : moved.rings) {
        if (static_cast<int>(r.colour) != f.ring) continue;
        scene::Ring before = r;
        r.centre += by;
        for (const auto& p : moved.pegs) {
          const bool around = scene::ring_threaded_on(before, p);
          const double gap = planar(r.centre, p.base) - (r.major_radius + r.minor_radius + p.radius);
          ok = ok && (around ? scene::ring_threaded_on(r, p) : gap > 0.01);
        }
        for (const auto& q : moved.rings)
          if (&q != &r) ok = ok && planar(r.centre, q.centre) > r.major_radius + q.major_radius + r.minor_radius + q.minor_radius + 0.01;
      }
      ok = ok && in_view(moved);
      if (ok) {
        f.by = by.head<2>();
        s.faults.push_back(f);
        break;
      }
    }
  }
  draw_tail(g, s, rates);
  return s;
}

Scenario random_scenario(Distribution d, uint64_t seed, int index, const FaultRates& rates) {
  return d == Distribution::kPaper ? paper_distribution(seed, index, rates) : wide_distribution(seed, index, rates);
}

}  // namespace surgauto::harness

namespace surgauto::harness {
namespace {

bool pixel_in_view(const scene::CameraModel& cam, const Eigen::Vector3d& p, double margin_px) {
  double u = 0, v = 0;
  return camera::project(cam, p, u, v) && u >= margin_px && v >= margin_px && u <= cam.width - 1 - margin_px &&
         v <= cam.height - 1 - margin_px;
}

// A ring's outer rim (top and bottom of the tube) about a centre, wholly in the image.
bool rim_in_view(const scene::CameraModel& cam, const Eigen::Vector3d& c, double major, double minor, double margin_px) {
  for (double dz : {-minor, minor})
    for (int k = 0; k < 16; ++k) {
      const double th = k * kPi / 8, R = major + minor;
      if (!pixel_in_view(cam, c + Eigen::Vector3d(R * std::cos(th), R * std::sin(th), dz), margin_px)) return false;
    }
  return true;
}

}  // namespace

std::string out_of_view(const scene::Board& b, double margin_px) {
  std::string what;
  auto add = [&](const std::string& s) { what += (what.empty() ? "" : ", ") + s; };
  for (const auto& p : b.pegs) {
    bool ok = true;
    for (double dz : {0.0, p.height})
      for (int k = 0; k < 8 && ok; ++k) {
        const double th = k * kPi / 4;
        ok = pixel_in_view(b.camera, p.base + Eigen::Vector3d(p.radius * std::cos(th), p.radius * std::sin(th), dz), margin_px);
      }
    if (!ok) add(std::string(scene::colour_name(p.colour)) + " peg");
    // Where its ring will be: threaded at the foot, or held over the top.
    for (const auto& r : b.rings) {
      if (r.colour != p.colour || !ok) continue;
      if (!rim_in_view(b.camera, p.base + Eigen::Vector3d(0, 0, r.minor_radius), r.major_radius, r.minor_radius, margin_px) ||
          !rim_in_view(b.camera, p.base + Eigen::Vector3d(0, 0, p.height), r.major_radius, r.minor_radius, margin_px))
        add(std::string(scene::colour_name(p.colour)) + " ring on its peg");
    }
  }
  for (const auto& r : b.rings)
    if (!rim_in_view(b.camera, r.centre, r.major_radius, r.minor_radius, margin_px)) add(std::string(scene::colour_name(r.colour)) + " ring");
  return what;
}

}  // namespace surgauto::harness
