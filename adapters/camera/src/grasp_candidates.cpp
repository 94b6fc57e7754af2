// Grasp candidates around each ring (grasp_candidates.hpp).
#include "surgauto/camera/grasp_candidates.hpp"

#include <algorithm>
#include <cmath>

namespace surgauto::camera {
namespace {

constexpr double kPi = 3.141592653589793;

// Planar distance from point p to the segment a-b.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace

double hand_clearance(const core::Percept& p, int slot, const core::Vec3& point, double heading, const GraspCandidateParams& prm) {
  const Eigen::Vector2d axis(-std::sin(heading), std::cos(heading));
  const Eigen::Vector2d c = point.head<2>();
  const Eigen::Vector2d a = c - prm.hand_half_span * axis, b = c + prm.hand_half_span * axis;
  double room = INFINITY;
  for (const auto& g : p.pegs)
    if (g.found) room = std::min(room, segment_distance(g.top.head<2>(), a, b) - prm.peg_radius);
  for (int s = 0; s < static_cast<int>(p.rings.size()); ++s) {
    const core::RingPercept& r = p.rings[static_cast<std::size_t>(s)];
    if (!r.found || s == slot) continue;
    const double major = (r.grasp - r.centre).norm();
    room = std::min(room, segment_distance(r.centre.head<2>(), a, b) - major);
  }
  return room;
}

void add_grasp_candidates(core::Percept& p, const GraspCandidateParams& prm) {
  const int n = std::clamp(prm.count, 1, core::kMaxGraspCandidates);
  for (int s = 0; s < static_cast<int>(p.rings.size()); ++s) {
    core::RingPercept& r = p.rings[static_cast<std::size_t>(s)];
    r.candidate_count = 0;
    if (!r.found) continue;
    const core::Vec3 axis = r.axis.norm() > 1e-9 ? core::Vec3(r.axis.normalized()) : core::Vec3::UnitZ();
    core::Vec3 u = r.grasp - r.centre;
    u -= axis * axis.dot(u);
    const double radius = u.norm();
    if (!(radius > 1e-4)) continue;
    u /= radius;
    const core::Vec3 w = axis.cross(u);
    struct Item {
      core::GraspCandidate c;
      double room;
      int k;
    };
    std::array<Item, core::kMaxGraspCandidates> items{};
    for (int k = 0; k < n; ++k) {
      const double th = 2.0 * kPi * k / n;
      core::GraspCandidate c;
      c.point = k == 0 ? r.grasp : core::Vec3(r.centre + radius * (std::cos(th) * u + std::sin(th) * w));
      const core::Vec3 radial = c.point - r.centre;
      c.heading = std::atan2(-radial.x(), radial.y());
      items[static_cast<std::size_t>(k)] = {c, hand_clearance(p, s, c.point, c.heading, prm), k};
    }
    // The paper's point first; the others by room, most first (ties: around the circle in order).
    // (An insertion sort of at most 8: std::sort's 16-element insertion stage draws a false
    // -Warray-bounds from GCC 12 on an array this short.)
    auto before = [](const Item& a, const Item& b) { return a.room != b.room ? a.room > b.room : a.k < b.k; };
    for (int i = 2; i < n; ++i)
      for (int j = i; j > 1 && before(items[static_cast<std::size_t>(j)], items[static_cast<std::size_t>(j - 1)]); --j)
        std::swap(items[static_cast<std::size_t>(j)], items[static_cast<std::size_t>(j - 1)]);
    for (int k = 0; k < n; ++k) r.candidates[static_cast<std::size_t>(k)] = items[static_cast<std::size_t>(k)].c;
    r.candidate_count = n;
  }
}

}  // namespace surgauto::camera
