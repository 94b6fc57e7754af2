#include "surgauto/robot/collision_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>

#include "surgauto/core/random.hpp"
#include "surgauto/io/input_error.hpp"

namespace surgauto::robot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::shared_ptr<fcl::CollisionGeometry<double>> make_mesh_geometry(const MeshData& m, MeshCollision how) {
  if (how == MeshCollision::kTriangles) {
    auto bvh = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> tris;
    tris.reserve(m.triangles.size());
    for (const auto& t : m.triangles)
      tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
    bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(m.vertices.size()));
    bvh->addSubModel(m.vertices, tris);
    bvh->endModel();
    bvh->computeLocalAABB();
    return bvh;
  }
  // GJK works on the convex hull of the vertices. A convex mesh gets its faces, so FCL's support
  // function walks the edges (when the faces close up; else it searches every vertex); a
  // non-convex one gets none, so every vertex is searched (an edge walk would stop at a local
  // maximum).
  auto vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(m.vertices);
  auto faces = std::make_shared<std::vector<int>>();
  if (m.convex) {
    faces->reserve(4 * m.triangles.size());
    for (const auto& t : m.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  }
  const int face_count = m.convex ? static_cast<int>(m.triangles.size()) : 0;
  auto convex = std::make_shared<fcl::Convexd>(vertices, face_count, faces);
  convex->computeLocalAABB();
  return convex;
}

std::shared_ptr<fcl::CollisionGeometry<double>> make_geometry(const CollisionShape& s, MeshCollision how, double& bound) {
  switch (s.type) {
    case ShapeType::kCapsule:
      bound = s.radius + 0.5 * s.length;
      return std::make_shared<fcl::Capsuled>(s.radius, s.length);
    case ShapeType::kBox:
      bound = 0.5 * s.box_size.norm();
      return std::make_shared<fcl::Boxd>(s.box_size);
    case ShapeType::kSphere:
      bound = s.radius;
      return std::make_shared<fcl::Sphered>(s.radius);
    case ShapeType::kCylinder:
      bound = std::hypot(s.radius, 0.5 * s.length);
      return std::make_shared<fcl::Cylinderd>(s.radius, s.length);
    case ShapeType::kMesh: {  // about the bounding box centre (the body's centre)
      const Eigen::Vector3d c = 0.5 * (s.mesh->lower + s.mesh->upper);
      bound = 0;
      for (const Eigen::Vector3d& v : s.mesh->vertices) bound = std::max(bound, (v - c).norm());
      return make_mesh_geometry(*s.mesh, how);
    }
  }
  return nullptr;
}

}  // namespace

std::vector<RingCapsule> torus_capsules(double major_radius, double minor_radius, int n) {
  std::vector<RingCapsule> out;
  const double pi = 3.14159265358979323846;
  const double half = pi / n;
  // Chords of the centre circle; the radius grows by the sagitta so the capsules enclose the torus.
  const double radius = minor_radius + major_radius * (1.0 - std::cos(half));
  const double length = 2.0 * major_radius * std::sin(half);
  for (int k = 0; k < n; ++k) {
    const double mid = (2 * k + 1) * half;
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d tangent(-std::sin(mid), std::cos(mid), 0.0);
    const Eigen::Vector3d radial(std::cos(mid), std::sin(mid), 0.0);
    t.linear().col(0) = radial;
    t.linear().col(2) = tangent;  // capsule axis along the chord
    t.linear().col(1) = t.linear().col(2).cross(t.linear().col(0));
    t.translation() = major_radius * std::cos(half) * radial;
    out.push_back({t, length, radius});
  }
  return out;
}

int ring_chord_count(double major_radius, int min_chords, double max_sagitta) noexcept {
  constexpr double kPi = 3.14159265358979323846;
  int chords = std::max(min_chords, 3);
  while (chords < 256 && max_sagitta > 0 && major_radius * (1.0 - std::cos(kPi / chords)) > max_sagitta) ++chords;
  return chords;
}

CollisionWorld::CollisionWorld(const RobotModel& model, const std::vector<LinkPair>& skip, WorldOptions options)
    : kin_(model),
      options_(std::move(options)),
      flange_from_tcp_(model.flange_from_tcp),
      finger_max_(model.finger_max) {
  if (options_.table_exempt_links.empty()) options_.table_exempt_links = model.mounted_links;
  if (options_.ring_exempt_links.empty()) options_.ring_exempt_links = model.hand_links;
  for (int i = 0; i < kJoints; ++i) {
    joint_origin_[i] = model.joints[i].origin;
    joint_axis_[i] = model.joints[i].axis;
  }
  for (const CollisionShape& s : model.shapes) {
    if (std::find(links_.begin(), links_.end(), s.link) == links_.end()) links_.push_back(s.link);
  }
  skip_.assign(links_.size(), std::vector<bool>(links_.size(), false));
  auto link_index = [&](const std::string& n) {
    return static_cast<int>(std::find(links_.begin(), links_.end(), n) - links_.begin());
  };
  for (const LinkPair& p : skip) {
    const int a = link_index(p.a), b = link_index(p.b);
    if (a == static_cast<int>(links_.size()) || b == static_cast<int>(links_.size()))
      throw io::InputError(model.source, 0, 0, "skip list names a link without collision shapes: " +
                           (a == static_cast<int>(links_.size()) ? p.a : p.b));
    skip_[a][b] = skip_[b][a] = true;
  }
  for (const CollisionShape& s : model.shapes) {
    Body b;
    b.name = s.link + "/" + s.name;
    b.kind = Kind::kRobot;
    b.link = link_index(s.link);
    b.shape = s;
    b.geometry = make_geometry(s, options_.mesh_collision, b.bound);
    // Capsules and boxes are centred on their shape origin, so the bound is about that origin; a
    // mesh's is about its bounding box centre.
    if (s.type == ShapeType::kMesh) {
      b.centre = 0.5 * (s.mesh->lower + s.mesh->upper);
      b.off_centre = true;
    }
    make_core(b);
    bodies_.push_back(std::move(b));
  }
  robot_bodies_ = static_cast<int>(bodies_.size());
  rebuild_pairs();
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

void CollisionWorld::clear_obstacles() {
  allowed_.clear();  // obstacle indices: gone with them
  std::vector<Body> keep;
  for (Body& b : bodies_)
    if (b.kind == Kind::kRobot || b.kind == Kind::kRing) keep.push_back(std::move(b));
  bodies_ = std::move(keep);
  rebuild_pairs();
}

void CollisionWorld::set_board(const scene::Board& board) {
  clear_obstacles();
  std::vector<Body> obstacles;
  {
    Body t;
    t.name = "table";
    t.kind = Kind::kTable;
    const double hs = options_.table_half_size, th = options_.table_thickness;
    t.geometry = std::make_shared<fcl::Boxd>(2 * hs, 2 * hs, th);
    t.fixed.translation() = Eigen::Vector3d(0, 0, board.table_height - 0.5 * th);
    t.bound = kInf;  // handled by a vertical bound
    obstacles.push_back(std::move(t));
  }
  for (const scene::Peg& peg : board.pegs) {
    Body p;
    p.name = std::string("peg/") + (peg.name.empty() ? scene::colour_name(peg.colour) : peg.name.c_str());
    p.kind = Kind::kPeg;
    p.geometry = std::make_shared<fcl::Cylinderd>(peg.radius, peg.height);
    p.fixed.translation() = peg.base + Eigen::Vector3d(0, 0, 0.5 * peg.height);
    p.bound = std::hypot(peg.radius, 0.5 * peg.height);
    p.shape.type = ShapeType::kCylinder;  // its size, for the segment check's bounds
    p.shape.radius = peg.radius;
    p.shape.length = peg.height;
    obstacles.push_back(std::move(p));
  }
  bodies_.insert(bodies_.begin() + robot_bodies_, std::make_move_iterator(obstacles.begin()),
                 std::make_move_iterator(obstacles.end()));
  rebuild_pairs();
}

void CollisionWorld::attach_ring(const Eigen::Isometry3d& tcp_from_ring, double major_radius, double minor_radius) {
  if (!(major_radius > minor_radius) || !(minor_radius > 0))
    throw std::invalid_argument("attach_ring: need major_radius > minor_radius > 0");
  detach_ring();
  int k = 0;
  const int chords = ring_chord_count(major_radius, options_.ring_capsules, options_.ring_capsule_sagitta);
  for (const RingCapsule& c : torus_capsules(major_radius, minor_radius, chords)) {
    Body b;
    b.name = "held_ring/" + std::to_string(k++);
    b.kind = Kind::kRing;
    b.geometry = std::make_shared<fcl::Capsuled>(c.radius, c.length);
    b.fixed = tcp_from_ring * c.ring_from_capsule;
    b.shape.type = ShapeType::kCapsule;  // its size, for the segment check's bounds
    b.shape.radius = c.radius;
    b.shape.length = c.length;
    b.bound = c.radius + 0.5 * c.length;
    make_core(b);
    bodies_.push_back(std::move(b));
  }
  holding_ = true;
  rebuild_pairs();
}

void CollisionWorld::detach_ring() {
  std::vector<Body> keep;
  for (Body& b : bodies_)
    if (b.kind != Kind::kRing) keep.push_back(std::move(b));
  bodies_ = std::move(keep);
  holding_ = false;
  allowed_.clear();
  rebuild_pairs();
}

double CollisionWorld::ring_distance(int obstacle) const noexcept {
  // The held ring's capsules at the placed poses (place), nearest first found; 0 when touching.
  double d = std::numeric_limits<double>::infinity();
  for (int i = robot_bodies_; i < static_cast<int>(bodies_.size()); ++i)
    if (bodies_[static_cast<std::size_t>(i)].kind == Kind::kRing) d = std::min(d, distance(Pair{obstacle, i}, false));
  return d;
}

void CollisionWorld::allow_ring_touches(const Joints& q, double finger, double touch) {
  allowed_.clear();
  if (!holding_ || !place(q, finger)) {
    rebuild_pairs();
    return;
  }
  const int n = static_cast<int>(bodies_.size());
  for (int j = robot_bodies_; j < n; ++j) {
    const Kind kind = bodies_[static_cast<std::size_t>(j)].kind;
    if (kind != Kind::kTable && kind != Kind::kPeg) continue;
    if (ring_distance(j) < touch) allowed_.push_back(j);
  }
  rebuild_pairs();
}

bool CollisionWorld::update_ring_allowance(const Joints& q, double finger, double clear) {
  if (allowed_.empty() || !place(q, finger)) return false;
  bool ended = false;
  for (std::size_t k = 0; k < allowed_.size();) {
    if (ring_distance(allowed_[k]) >= clear) {
      allowed_.erase(allowed_.begin() + static_cast<std::ptrdiff_t>(k));
      ended = true;
    } else {
      ++k;
    }
  }
  if (ended) rebuild_pairs();
  return ended;
}

void CollisionWorld::rebuild_pairs() {
  pairs_.clear();
  auto exempt = [&](const std::vector<std::string>& list, int link) {
    return std::find(list.begin(), list.end(), links_[link]) != list.end();
  };
  const int n = static_cast<int>(bodies_.size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const Body& a = bodies_[i];
      const Body& b = bodies_[j];
      if (a.kind == Kind::kRobot && b.kind == Kind::kRobot) {
        if (a.link == b.link || skip_[a.link][b.link]) continue;
      } else if (a.kind == Kind::kRobot) {
        if (b.kind == Kind::kTable && exempt(options_.table_exempt_links, a.link)) continue;
        if (b.kind == Kind::kRing && exempt(options_.ring_exempt_links, a.link)) continue;
      } else {
        // obstacle-obstacle never; ring-ring never; ring-peg yes; ring-table if asked; not an
        // obstacle the ring touched when it was taken (allow_ring_touches)
        if (a.kind == b.kind || (a.kind != Kind::kRing && b.kind != Kind::kRing)) continue;
        if ((a.kind == Kind::kTable || b.kind == Kind::kTable) && !options_.ring_vs_table) continue;
        const int obstacle = a.kind == Kind::kRing ? j : i;
        if (std::find(allowed_.begin(), allowed_.end(), obstacle) != allowed_.end()) continue;
      }
      pairs_.push_back({i, j});
    }
  }
  poses_.assign(bodies_.size(), Eigen::Isometry3d::Identity());
  order_.assign(pairs_.size(), {0.0, 0});
  compute_reach();
  seg_sweep_.assign(pairs_.size(), 0.0);
  seg_slot_.assign(pairs_.size(), -1);
  seg_items_.assign((kSegmentMaxDepth + 2) * pairs_.size(), SegmentItem{-1, 0.0, 0.0});
  seg_stack_.assign(kSegmentMaxDepth + 2, SegmentPiece{0.0, 0.0, 0, 0});
  seg_ends_.assign(bodies_.size(), {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
}

int CollisionWorld::pair_count() const noexcept { return static_cast<int>(pairs_.size()); }

bool CollisionWorld::place(const Joints& q, double finger) const noexcept {
  if (!q.allFinite() || !std::isfinite(finger)) return false;
  Frames f;
  kin_.frames(q, f);
  const Eigen::Isometry3d tcp = kin_.tcp_from(f);
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    switch (b.kind) {
      case Kind::kRobot: poses_[i] = shape_pose(b.shape, f, finger); break;
      case Kind::kRing: poses_[i] = tcp * b.fixed; break;
      default: poses_[i] = b.fixed; break;
    }
  }
  return true;
}

double CollisionWorld::lower_bound(const Pair& p) const noexcept {
  const Body& a = bodies_[p.a];
  const Body& b = bodies_[p.b];
  if (b.kind == Kind::kTable) {
    const double top = b.fixed.translation().z() + 0.5 * options_.table_thickness;
    return centre_of(p.a).z() - a.bound - top;
  }
  return (centre_of(p.a) - centre_of(p.b)).norm() - a.bound - b.bound;
}

void CollisionWorld::make_core(Body& b) {
  if (b.shape.type == ShapeType::kCapsule) {
    b.core = std::make_shared<fcl::Capsuled>(0.0, b.shape.length);
    b.core_radius = b.shape.radius;
  } else if (b.shape.type == ShapeType::kSphere) {
    b.core = std::make_shared<fcl::Sphered>(0.0);
    b.core_radius = b.shape.radius;
  }
}

double CollisionWorld::distance(const Pair& p, bool signed_depth) const noexcept {
  // Unsigned: capsule-capsule takes FCL's closed form (no allocation); GJK pairs make two small
  // libccd objects. Only an overlapping pair pays for its depth.
  fcl::DistanceRequestd request;
  request.enable_signed_distance = false;
  request.enable_nearest_points = false;
  fcl::DistanceResultd result;
  fcl::distance(bodies_[p.a].geometry.get(), poses_[p.a], bodies_[p.b].geometry.get(), poses_[p.b], request, result);
  if (result.min_distance > 0) return result.min_distance;
  if (!signed_depth) return 0.0;  // overlapping or touching; the depth is not asked for
  return penetration_depth(p);
}

double CollisionWorld::penetration_depth(const Pair& p) const noexcept {
  // Not FCL's signed distance: its libccd EPA aborts on an assertion for some overlaps (FCL 0.7,
  // ComputeVisiblePatch, fcl#322; a Monte Carlo episode hit it) and its own solver has no
  // capsule-cylinder pair. A sphere-swept body is its core grown by a radius, so for a convex pair
  // depth = radii - distance of the cores (exact while the cores are apart; once they overlap, at
  // least the radii). Two bodies with no core (box, cylinder, mesh): the shortest separating move
  // found by bisection along a few directions (an upper bound on the depth). A mesh is its convex
  // hull here (MeshCollision::kConvexHull), a solid; as triangles (kTriangles) "separated" means
  // no triangle meets the other body, which a body wholly inside also is.
  const Body& a = bodies_[p.a];
  const Body& b = bodies_[p.b];
  fcl::DistanceRequestd request;
  request.enable_signed_distance = false;
  request.enable_nearest_points = false;
  auto unsigned_distance = [&](const fcl::CollisionGeometry<double>* ga, const Eigen::Isometry3d& pa,
                               const fcl::CollisionGeometry<double>* gb, const Eigen::Isometry3d& pb) {
    fcl::DistanceResultd r;
    fcl::distance(ga, pa, gb, pb, request, r);
    return std::max(r.min_distance, 0.0);
  };
  if (a.core || b.core) {
    const double radii = a.core_radius + b.core_radius;
    const double d = unsigned_distance(a.core ? a.core.get() : a.geometry.get(), poses_[p.a],
                                       b.core ? b.core.get() : b.geometry.get(), poses_[p.b]);
    return std::min(d - radii, -1e-12);  // an overlap is never reported as free
  }
  // The shortest of the separating moves along the centre line and the base axes (the table is
  // left upwards, a box beside a peg sideways): each one separates, so each bounds the depth.
  Eigen::Vector3d centre_line = poses_[p.a].translation() - poses_[p.b].translation();
  centre_line = centre_line.norm() > 1e-9 ? centre_line.normalized() : Eigen::Vector3d::UnitZ();
  const std::array<Eigen::Vector3d, 7> dirs{centre_line,          Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                            Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                            -Eigen::Vector3d::UnitY()};
  double best = 8.0;
  for (const Eigen::Vector3d& n : dirs) {
    auto free_at = [&](double t) {
      Eigen::Isometry3d moved = poses_[p.a];
      moved.translation() += t * n;
      return unsigned_distance(a.geometry.get(), moved, b.geometry.get(), poses_[p.b]) > 0;
    };
    if (!free_at(best)) continue;  // this way separates no sooner than the best so far
    double lo = 0, hi = 1e-3;
    while (hi < best && !free_at(hi)) lo = hi, hi *= 2;
    hi = std::min(hi, best);
    for (int k = 0; k < 24; ++k) {
      const double mid = 0.5 * (lo + hi);
      (free_at(mid) ? hi : lo) = mid;
    }
    best = std::min(best, hi);
  }
  return -std::max(best, 1e-12);
}

CollisionReport CollisionWorld::check(const Joints& q, double finger) const noexcept {
  CollisionReport r;
  if (!place(q, finger)) {
    r.free = false;
    r.min_distance = -kInf;
    return r;
  }
  const std::size_t n = pairs_.size();
  for (std::size_t k = 0; k < n; ++k) order_[k] = {lower_bound(pairs_[k]), static_cast<int>(k)};
  std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(n));
  double best = kInf;
  for (std::size_t k = 0; k < n; ++k) {
    if (order_[k].first >= best) break;  // no later pair can be closer
    const Pair& p = pairs_[order_[k].second];
    const double d = distance(p);
    ++r.pairs_checked;
    if (d < best) {
      best = d;
      r.body_a = p.a;
      r.body_b = p.b;
    }
  }
  r.min_distance = best;
  r.free = best > 0.0;
  return r;
}

bool CollisionWorld::is_free(const Joints& q, double finger, double margin) const noexcept {
  if (!place(q, finger)) return false;
  for (const Pair& p : pairs_) {
    if (lower_bound(p) >= margin) continue;
    if (!(distance(p, false) > margin)) return false;
  }
  return true;
}

}  // namespace surgauto::robot

namespace surgauto::robot {

CollisionReport CollisionWorld::check_exhaustive(const Joints& q, double finger) const noexcept {
  CollisionReport r;
  if (!place(q, finger)) {
    r.free = false;
    r.min_distance = -kInf;
    return r;
  }
  double best = kInf;
  for (const Pair& p : pairs_) {
    const double d = distance(p);
    ++r.pairs_checked;
    if (d < best) {
      best = d;
      r.body_a = p.a;
      r.body_b = p.b;
    }
  }
  r.min_distance = best;
  r.free = best > 0.0;
  return r;
}

}  // namespace surgauto::robot

namespace surgauto::robot {

std::vector<LinkPair> CollisionWorld::touching_links(const Joints& q, double finger) const {
  std::vector<LinkPair> out;
  if (!place(q, finger)) return out;
  for (const Pair& p : pairs_) {
    const Body& a = bodies_[p.a];
    const Body& b = bodies_[p.b];
    if (a.kind != Kind::kRobot || b.kind != Kind::kRobot) continue;
    if (!(distance(p) > 0.0)) out.push_back(LinkPair{links_[a.link], links_[b.link]});
  }
  return out;
}

// A pair in contact in at least this fraction of the sampled configurations overlaps by design
// (the capsules of the Panda's link1 and link3 do in 27 %: a real arm does not lose a quarter of
// its range to its own links); what touches less often is a real self-collision and stays checked.
constexpr double kDesignOverlap = 0.10;

std::vector<LinkPair> derive_skip_list(const RobotModel& model, int samples, uint64_t seed) {
  // Each link's moving frame (a link's shapes share it).
  std::vector<std::string> links;
  std::vector<int> frame;
  for (const CollisionShape& s : model.shapes) {
    if (std::find(links.begin(), links.end(), s.link) != links.end()) continue;
    links.push_back(s.link);
    frame.push_back(s.moving_frame);
  }
  const int n = static_cast<int>(links.size());
  std::vector<LinkPair> skip;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (std::abs(frame[i] - frame[j]) <= 1) skip.push_back(LinkPair{links[i], links[j]});
  const CollisionWorld world(model, skip);
  // Count, per pair, the sampled configurations it touches in.
  std::vector<std::vector<int>> touched(n, std::vector<int>(n, 0));
  auto index = [&](const std::string& l) { return static_cast<int>(std::find(links.begin(), links.end(), l) - links.begin()); };
  core::SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + 0x5EED);
  for (int k = 0; k < samples; ++k) {
    Joints q;
    for (int i = 0; i < kJoints; ++i) q[i] = rng.uniform(model.joints[i].soft_lower, model.joints[i].soft_upper);
    for (const LinkPair& p : world.touching_links(q, model.finger_max)) {
      const int a = index(p.a), b = index(p.b);
      ++touched[std::min(a, b)][std::max(a, b)];
    }
  }
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (samples > 0 && touched[i][j] >= samples * kDesignOverlap) skip.push_back(LinkPair{links[i], links[j]});
  return skip;
}

}  // namespace surgauto::robot
