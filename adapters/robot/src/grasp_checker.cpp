// The robot-side grasp check (grasp_checker.hpp).
#include "surgauto/robot/grasp_checker.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "surgauto/core/pose.hpp"

namespace surgauto::robot {
namespace {

constexpr double kPi = 3.141592653589793;
using core::planar_angle;
double wrap(double a) { return core::wrap_angle(a); }

// The footprint of one finger shape in plan view: the corners of what encloses it (a box's or a
// mesh's bounding box, a capsule's or cylinder's axis, a sphere's centre), grown by `grow`.
struct Footprint {
  std::array<Eigen::Vector2d, 16> hull{};  ///< convex hull in plan view, counter-clockwise
  int n = 0;
  double grow = 0;   ///< m, added all round (a capsule's radius)
  double z_min = 0;  ///< its lowest point, m
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  ///< the mean of its corners, m
};

int shape_corners(const CollisionShape& s, std::array<Eigen::Vector3d, 8>& out, double& grow) {
  grow = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
  switch (s.type) {
    case ShapeType::kBox: lo = -0.5 * s.box_size; hi = 0.5 * s.box_size; break;
    case ShapeType::kMesh:
      if (s.mesh) { lo = s.mesh->lower; hi = s.mesh->upper; }
      break;
    case ShapeType::kSphere: grow = s.radius; out[0] = Eigen::Vector3d::Zero(); return 1;
    case ShapeType::kCapsule:
    case ShapeType::kCylinder:
      grow = s.radius;
      out[0] = Eigen::Vector3d(0, 0, -0.5 * s.length);
      out[1] = Eigen::Vector3d(0, 0, 0.5 * s.length);
      return 2;
  }
  for (int k = 0; k < 8; ++k) out[static_cast<std::size_t>(k)] = Eigen::Vector3d(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
  return 8;
}

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Convex hull (monotone chain) of pts[0..n) into f.hull; no allocation.
void plan_hull(std::array<Eigen::Vector2d, 16>& pts, int n, Footprint& f) {
  std::sort(pts.begin(), pts.begin() + n, [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::array<Eigen::Vector2d, 33> h{};
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], pts[static_cast<std::size_t>(i)]) <= 0) --k;
    h[static_cast<std::size_t>(k++)] = pts[static_cast<std::size_t>(i)];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(h[static_cast<std::size_t>(k - 2)], h[static_cast<std::size_t>(k - 1)], pts[static_cast<std::size_t>(i)]) <= 0) --k;
    h[static_cast<std::size_t>(k++)] = pts[static_cast<std::size_t>(i)];
  }
  f.n = std::max(1, std::min(16, k - 1));
  for (int i = 0; i < f.n; ++i) f.hull[static_cast<std::size_t>(i)] = h[static_cast<std::size_t>(i)];
}

// A ring within 10 degrees of flat (its tube an annulus in plan view).
bool lies_flat(const core::Vec3& axis) { return std::abs(axis.z()) >= std::cos(10.0 * kPi / 180.0) * axis.norm(); }

double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Nearest and farthest distances from c to the footprint (0 nearest when c is inside).
void distance_range(const Footprint& f, const Eigen::Vector2d& c, double& near, double& far) {
  far = 0;
  for (int i = 0; i < f.n; ++i) far = std::max(far, (f.hull[static_cast<std::size_t>(i)] - c).norm());
  far += f.grow;
  if (f.n == 1) {
    near = (f.hull[0] - c).norm();
  } else {
    bool inside = f.n >= 3;
    near = 1e300;
    for (int i = 0; i < f.n; ++i) {
      const Eigen::Vector2d& a = f.hull[static_cast<std::size_t>(i)];
      const Eigen::Vector2d& b = f.hull[static_cast<std::size_t>((i + 1) % f.n)];
      if (cross(a, b, c) < 0) inside = false;
      near = std::min(near, segment_distance(c, a, b));
    }
    if (inside) near = 0;
  }
  near = std::max(0.0, near - f.grow);
}

// A finger shape's plan-view footprint at the grasp pose (`frames`), opened to `open` and to
// `closed` (the hull of both; the same value twice: one place), its lowest point and its centre.
Footprint finger_footprint(const CollisionShape& s, const Frames& frames, double open, double closed) {
  std::array<Eigen::Vector3d, 8> corners{};
  Footprint f;
  const int nc = shape_corners(s, corners, f.grow);
  std::array<Eigen::Vector2d, 16> pts{};
  int np = 0;
  f.z_min = 1e300;
  const int places = open == closed ? 1 : 2;
  for (int i = 0; i < places; ++i) {
    const Eigen::Isometry3d pose = shape_pose(s, frames, i == 0 ? open : closed);
    for (int k = 0; k < nc; ++k) {
      const Eigen::Vector3d w = pose * corners[static_cast<std::size_t>(k)];
      pts[static_cast<std::size_t>(np++)] = w.head<2>();
      f.centre += w.head<2>() / (nc * places);
      f.z_min = std::min(f.z_min, w.z() - f.grow);
    }
  }
  plan_hull(pts, np, f);
  return f;
}

}  // namespace

GraspChecker::GraspChecker(const scene::Board& board, const Joints& seed_q, GraspCheckOptions options)
    : board_(board), model_(load_robot_model(default_urdf_path())), options_(options), seed_q_(seed_q) {
  world_ = std::make_unique<CollisionWorld>(model_, load_skip_list(default_skip_list_path(), &model_));
  rng_.s = options_.seed * 0xD1B54A32D192ED03ull + 7;
  for (int i = 0; i < core::kMaxRings; ++i) target_[static_cast<std::size_t>(i)] = i;
  tangled_with_.fill(-1);
  init_fingers();
}

GraspChecker::GraspChecker(const RobotModel& model, const std::vector<LinkPair>& skip, const scene::Board& board,
                           const Joints& seed_q, GraspCheckOptions options)
    : board_(board), model_(model), options_(options), seed_q_(seed_q) {
  world_ = std::make_unique<CollisionWorld>(model_, skip);
  rng_.s = options_.seed * 0xD1B54A32D192ED03ull + 7;
  for (int i = 0; i < core::kMaxRings; ++i) target_[static_cast<std::size_t>(i)] = i;
  tangled_with_.fill(-1);
  init_fingers();
}

GraspChecker::~GraspChecker() = default;

void GraspChecker::init_fingers() {
  kin_ = std::make_unique<Kinematics>(model_);
  for (std::size_t i = 0; i < model_.shapes.size(); ++i)
    if (!model_.shapes[i].slide_axis.isZero()) finger_shapes_.push_back(static_cast<int>(i));
}

double GraspChecker::minor_of(int colour) const {
  for (const auto& r : board_.rings)
    if (static_cast<int>(r.colour) == colour) return r.minor_radius;
  return 0.006;
}

double GraspChecker::ring_major(int colour) const {
  for (const auto& r : board_.rings)
    if (static_cast<int>(r.colour) == colour) return r.major_radius;
  return 0.03;
}

int GraspChecker::neighbours_of(const core::Percept& p, int slot, std::array<Neighbour, core::kMaxRings>& out) const {
  // The other rings lying on something (not one carried or falling: its centre no higher than a
  // ring standing on its rim), near enough for a finger of this ring's grasp to reach, each where
  // it was last found.
  const core::RingPercept& me = p.rings[static_cast<std::size_t>(slot)];
  int n = 0;
  for (int j = 0; j < static_cast<int>(p.rings.size()); ++j) {
    const LastSeen& r = last_seen_[static_cast<std::size_t>(j)];
    if (j == slot || !r.valid) continue;
    const double major = ring_major(j), minor = minor_of(j);
    if (r.centre.z() - board_.table_height > 2 * major + minor + 0.01) continue;  // carried or falling
    const double reach = ring_major(slot) + minor_of(slot) + 2 * options_.open_finger + 0.05 + major + minor;
    if (std::hypot(r.centre.x() - me.centre.x(), r.centre.y() - me.centre.y()) > reach) continue;
    Neighbour& nb = out[static_cast<std::size_t>(n++)];
    nb.slot = j;
    nb.centre = r.centre;
    nb.axis = r.axis;
    nb.major = major;
    nb.minor = minor;
  }
  return n;
}

int GraspChecker::tangled_neighbour(int slot, const core::Vec3& centre) const {
  if (options_.tangle_height < 0) return -1;
  const double major = ring_major(slot), minor = minor_of(slot);
  for (int j = 0; j < neighbour_count_; ++j) {
    const Neighbour& nb = neighbours_[static_cast<std::size_t>(j)];
    const double d = std::hypot(nb.centre.x() - centre.x(), nb.centre.y() - centre.y());
    // The centre circles cross: the tubes overlap in plan view (one ring inside the other's hole,
    // or the two apart, they do not).
    if (!(d < major + nb.major && d > std::abs(major - nb.major))) continue;
    if (std::abs(nb.centre.z() - centre.z()) <= options_.tangle_height * std::max(minor, nb.minor)) return nb.slot;
  }
  return -1;
}

double GraspChecker::neighbour_raise(const Frames& frames, double minor) const {
  if (options_.neighbour_clearance < 0 || neighbour_count_ == 0) return 0.0;
  const double m = options_.neighbour_clearance, above = std::max(0.0, options_.neighbour_top_clearance);
  double raise = 0.0;
  for (const int index : finger_shapes_) {
    // The finger swept from open_finger in to the tube (the pads on it): the hull of both places.
    const Footprint f = finger_footprint(model_.shapes[static_cast<std::size_t>(index)], frames, options_.open_finger, minor);
    for (int j = 0; j < neighbour_count_; ++j) {
      const Neighbour& nb = neighbours_[static_cast<std::size_t>(j)];
      const double tilt_sin = std::sqrt(std::max(0.0, 1.0 - nb.axis.z() * nb.axis.z()));
      const double top = nb.centre.z() + nb.minor + nb.major * tilt_sin;
      if (f.z_min > top + above) continue;  // the finger stays above it
      double near = 0, far = 0;
      distance_range(f, nb.centre.head<2>(), near, far);
      // Flat (within 10 degrees): its tube is the annulus R - r .. R + r in plan view; tilted: the
      // whole disc it may cover.
      const bool flat = lies_flat(nb.axis);
      const double outer = nb.major + nb.minor + m;
      const double inner = flat ? nb.major - nb.minor - m : -1.0;
      if (near < outer && far > inner) raise = std::max(raise, top + above - f.z_min);
    }
  }
  return raise;
}

bool GraspChecker::closing_meets_peg(const Frames& frames, double minor) const {
  if (options_.peg_sweep_clearance < 0) return false;
  for (const int index : finger_shapes_) {
    // The finger swept from open_finger in to the tube (the pads on it): the hull of both places.
    const Footprint f = finger_footprint(model_.shapes[static_cast<std::size_t>(index)], frames, options_.open_finger, minor);
    for (int slot = 0; slot < core::kMaxPegs; ++slot) {
      if (!peg_known_[static_cast<std::size_t>(slot)]) continue;
      const core::Vec3& top = peg_top_[static_cast<std::size_t>(slot)];
      if (f.z_min > top.z()) continue;  // the finger stays above it
      const scene::Peg* model = scene::peg_in_slot(board_, slot);
      double near = 0, far = 0;
      distance_range(f, top.head<2>(), near, far);
      if (near < (model ? model->radius : 0.006) + options_.peg_sweep_clearance) return true;
    }
  }
  return false;
}

double GraspChecker::fingers_bottom(const Frames& frames) const {
  double z = 1e300;
  for (const int index : finger_shapes_)
    z = std::min(z, finger_footprint(model_.shapes[static_cast<std::size_t>(index)], frames, options_.open_finger, options_.open_finger).z_min);
  return z;
}

bool GraspChecker::straddles_own_tube(const Frames& frames, const core::Vec3& centre, int colour) const {
  if (options_.own_tube_overlap < 0) return true;
  const double major = ring_major(colour), keep = (1.0 - options_.own_tube_overlap) * minor_of(colour);
  for (const int index : finger_shapes_) {
    const Footprint f =
        finger_footprint(model_.shapes[static_cast<std::size_t>(index)], frames, options_.open_finger, options_.open_finger);
    double near = 0, far = 0;
    distance_range(f, centre.head<2>(), near, far);
    const bool inside = (f.centre - centre.head<2>()).norm() < major;
    if (inside ? far > major - keep : near < major + keep) return false;
  }
  return true;
}

void GraspChecker::update_pegs(const core::Percept& p) {
  // Perception calibrates the pegs over frames: the world is made again when more are known (and
  // the answers found without them are forgotten).
  int found = 0;
  for (const auto& g : p.pegs) found += g.found ? 1 : 0;
  if (pegs_set_ && found <= peg_count_) return;
  // The pegs as perception calibrated them (their tops), with the board's peg models; the rings
  // are not obstacles (the fingers go around the one they take).
  scene::Board b = board_;
  b.rings.clear();
  b.pegs.clear();
  for (std::size_t slot = 0; slot < p.pegs.size(); ++slot) {
    const core::PegPercept& g = p.pegs[slot];
    if (!g.found) continue;
    scene::Peg peg;
    peg.colour = static_cast<scene::Colour>(g.colour);
    const scene::Peg* model = scene::peg_in_slot(board_, static_cast<int>(slot));
    peg.radius = model ? model->radius : 0.006;
    peg.height = std::max(0.005, g.top.z() - board_.table_height);
    peg.base = core::Vec3(g.top.x(), g.top.y(), board_.table_height);
    b.pegs.push_back(peg);
    peg_known_[slot] = true;
    peg_top_[slot] = g.top;
  }
  if (b.pegs.empty()) return;
  peg_count_ = found;
  for (auto& c : cache_) c.valid = false;
  // The clearance is what the hand keeps from the pegs; the fingertips keep theirs from the table
  // by the grasp height (3 mm), so the table is lowered by 2 cm for this check.
  b.table_height -= 0.02;
  world_->set_board(b);
  IkOptions io;
  io.clearance = options_.clearance;
  ik_ = std::make_unique<IkSolver>(*world_, io);
  pegs_set_ = true;
}

bool GraspChecker::pose_free(const core::Vec3& p, double heading, const Joints& from, Joints& q) {
  IkRequest req;
  req.target = Eigen::Isometry3d::Identity();
  req.target.linear() = core::tool_down(heading).toRotationMatrix();
  req.target.translation() = p;
  req.mode = IkTarget::kPose;
  req.q_current = from;
  req.finger = options_.finger;
  req.rng = rng_;
  const IkResult r = ik_->solve(req);
  rng_ = r.rng;
  ++ik_checks_;
  q = r.q;
  return static_cast<int>(r.status) >= 0;
}

void GraspChecker::set_targets(const std::array<int32_t, core::kMaxRings>& peg_of_ring) {
  if (peg_of_ring == target_) return;
  target_ = peg_of_ring;
  for (auto& c : cache_) c.valid = false;  // a place over another peg: the answers go
}

bool GraspChecker::placeable(const core::Vec3& offset, int colour, double heading, const Joints& from) {
  // Holding the ring by this grasp, over its peg: the ring's bottom release_clearance above the
  // top, the fingers on the tube's centre circle, one tube radius above its bottom.
  const int peg = colour >= 0 && colour < core::kMaxRings ? target_[static_cast<std::size_t>(colour)] : -1;
  if (peg < 0 || peg >= core::kMaxPegs || !peg_known_[static_cast<std::size_t>(peg)]) return true;  // nothing to check against yet
  const double minor = minor_of(colour);
  const core::Vec3& top = peg_top_[static_cast<std::size_t>(peg)];
  const core::Vec3 release(top.x() + offset.x(), top.y() + offset.y(), top.z() + options_.release_clearance + minor);
  if (std::hypot(release.x(), release.y()) < options_.min_reach) return false;
  const core::Vec3 pre = release + core::Vec3(0, 0, options_.prerelease_height);
  Joints q_pre, q_rel;
  if (!pose_free(pre, heading, from, q_pre)) return false;
  if (!pose_free(release, heading, q_pre, q_rel)) return false;
  return ik_->segment_free(q_pre, q_rel, minor);
}

bool GraspChecker::reachable(const core::Vec3& point, const core::Vec3& centre, int colour, double radial_heading, double& heading_out,
                             double& raise_out) {
  raise_out = 0.0;
  core::Vec3 grasp = point;
  grasp.z() = std::fmax(grasp.z(), board_.table_height + options_.min_grasp_height);
  if (std::hypot(grasp.x(), grasp.y()) < options_.min_reach) return false;
  const core::Vec3 pre = grasp + core::Vec3(0, 0, options_.pregrasp_height);
  // The heading family that keeps the wrist near the middle of its range first.
  const double ref = planar_angle(grasp) + options_.heading_reference;
  const double a = wrap(radial_heading), b = wrap(radial_heading + kPi);
  const double first = std::abs(wrap(a - ref)) <= std::abs(wrap(b - ref)) ? a : b, second = first == a ? b : a;
  // Radial first; then, when oblique_heading > 0, each family turned to either side (of each
  // pair the one nearer the wrist's middle first).
  const double d = options_.oblique_heading;
  auto nearer_first = [&](double h, std::array<double, 2>& out) {
    const double p = wrap(h + d), m = wrap(h - d);
    const bool p_first = std::abs(wrap(p - ref)) <= std::abs(wrap(m - ref));
    out = {p_first ? p : m, p_first ? m : p};
  };
  std::array<double, 2> turned_first{}, turned_second{};
  nearer_first(first, turned_first);
  nearer_first(second, turned_second);
  const std::array<double, 6> headings = {first, second, turned_first[0], turned_first[1], turned_second[0], turned_second[1]};
  const int tries = d > 0 ? 6 : 2;
  for (int k = 0; k < tries; ++k) {
    const double h = headings[static_cast<std::size_t>(k)];
    Joints q_pre, q_grasp;
    if (!pose_free(pre, h, seed_q_, q_pre)) continue;
    if (!pose_free(grasp, h, q_pre, q_grasp)) continue;
    if (!ik_->segment_free(q_pre, q_grasp, options_.finger)) continue;  // the straight descent
    Frames frames;
    kin_->frames(q_grasp, frames);
    // No finger on another ring: where one would come down on a neighbour, the grasp held higher,
    // above that ring's top, if the pads still reach far enough down the tube.
    const double minor = minor_of(colour);
    const double raise = neighbour_raise(frames, minor);
    if (raise > 0.0) {
      if (options_.raised_grip_depth < 0 || fingers_bottom(frames) + raise > point.z() - options_.raised_grip_depth * minor) continue;
      const core::Vec3 raised = grasp + core::Vec3(0, 0, raise);
      if (!pose_free(raised, h, q_pre, q_grasp)) continue;
      if (!ik_->segment_free(q_pre, q_grasp, options_.finger)) continue;
      kin_->frames(q_grasp, frames);
      if (neighbour_raise(frames, minor) > 1e-4) continue;  // the raised pose's own fingers, as solved
    }
    if (closing_meets_peg(frames, minor)) continue;                    // the closing pads clear the pegs
    if (!straddles_own_tube(frames, centre, colour)) continue;          // nor on this one's tube
    if (!placeable(point - centre, colour, h, q_grasp)) continue;        // and the place
    heading_out = h;
    raise_out = raise;
    return true;
  }
  return false;
}

void GraspChecker::check(core::Percept& p) {
  update_pegs(p);
  for (std::size_t j = 0; j < p.rings.size(); ++j)
    // Where a neighbour is: its last whole sighting (a fit of the part the arm leaves in view lands
    // centimetres off: one put the red ring on the green one, 6 cm from where it lay, and every
    // grasp of the green ring was refused: seed 24122030, episode 64); a part fit only when it was
    // never seen whole.
    if (p.rings[j].found && (!p.rings[j].partial || !last_seen_[j].whole)) last_seen_[j] = {true, !p.rings[j].partial, p.rings[j].centre, p.rings[j].axis};
  if (!pegs_set_) return;  // nothing calibrated to check against yet
  for (int s = 0; s < static_cast<int>(p.rings.size()); ++s) {
    core::RingPercept& r = p.rings[static_cast<std::size_t>(s)];
    if (!r.found || r.candidate_count <= 0) continue;
    Cached& c = cache_[static_cast<std::size_t>(s)];
    neighbour_count_ = neighbours_of(p, s, neighbours_);
    // Tangled with another ring (neither on top): no grasp lifts it alone.
    tangled_with_[static_cast<std::size_t>(s)] = tangled_neighbour(s, r.centre);
    if (tangled_with_[static_cast<std::size_t>(s)] >= 0) {
      for (int k = 0; k < r.candidate_count; ++k) r.candidates[static_cast<std::size_t>(k)].verdict = core::Verdict::kRefused;
      c.valid = false;  // checked afresh once it is not
      continue;
    }
    bool reuse = c.valid && (r.centre - c.centre).norm() <= options_.reuse_distance && c.neighbour_count == neighbour_count_;
    for (int j = 0; reuse && j < neighbour_count_; ++j) {
      const Neighbour& a = neighbours_[static_cast<std::size_t>(j)];
      const Neighbour& b = c.neighbours[static_cast<std::size_t>(j)];
      // Its centre, and whether it lies flat: the fit of a ring half hidden by a peg or the hand wanders
      // by millimetres and degrees from frame to frame, and each re-check draws new IK seeds, so
      // re-checking on that wander alone would let the answers change from frame to frame.
      reuse = a.slot == b.slot && (a.centre - b.centre).norm() <= options_.neighbour_reuse_distance && lies_flat(a.axis) == lies_flat(b.axis);
    }
    // Each answer for its own grasp point: a candidate matched to one found for a point farther
    // off (the ring tilted, or checked while it still rocked) has them all checked again. So does
    // a candidate no answer was found near: left without a verdict it reads as not judged, which
    // the core takes when none passed. The candidates of a tilted ring turn round it as its fit
    // settles; two of them, 12-13 degrees from every answer, were left so, and the core grasped one
    // beside a peg every checked candidate had been refused for (Monte Carlo seed 24122049, episode 419).
    for (int k = 0; reuse && k < r.candidate_count; ++k) {
      const core::GraspCandidate& g = r.candidates[static_cast<std::size_t>(k)];
      const double ang = planar_angle(g.point - r.centre);
      bool answered = false;
      for (int j = 0; j < c.count; ++j)
        if (std::abs(wrap(ang - c.angle[static_cast<std::size_t>(j)])) < 10.0 * kPi / 180.0) {
          answered = true;
          if (c.checked[static_cast<std::size_t>(j)] && (g.point - c.point[static_cast<std::size_t>(j)]).norm() > options_.point_reuse_distance)
            reuse = false;
        }
      if (!answered) reuse = false;
    }
    if (reuse) {
      for (int k = 0; k < r.candidate_count; ++k) {
        core::GraspCandidate& g = r.candidates[static_cast<std::size_t>(k)];
        const double ang = planar_angle(g.point - r.centre);
        for (int j = 0; j < c.count; ++j)
          if (std::abs(wrap(ang - c.angle[static_cast<std::size_t>(j)])) < 10.0 * kPi / 180.0) {
            g.verdict = core::make_verdict(c.checked[static_cast<std::size_t>(j)], c.reachable[static_cast<std::size_t>(j)]);
            if (g.passed()) {
              g.heading = c.heading[static_cast<std::size_t>(j)];
              g.point.z() += c.raise[static_cast<std::size_t>(j)];
            }
          }
      }
      continue;
    }
    int passed = 0;
    c = Cached{};
    c.valid = true;
    c.centre = r.centre;
    c.count = r.candidate_count;
    c.neighbour_count = neighbour_count_;
    c.neighbours = neighbours_;
    for (int k = 0; k < r.candidate_count; ++k) {
      core::GraspCandidate& g = r.candidates[static_cast<std::size_t>(k)];
      const auto ks = static_cast<std::size_t>(k);
      c.angle[ks] = planar_angle(g.point - r.centre);
      c.point[ks] = g.point;
      if (passed >= options_.want_reachable) continue;  // enough: the rest stay unchecked
      double h = g.heading, raise = 0.0;
      const bool ok = reachable(g.point, r.centre, s, g.heading, h, raise);
      g.verdict = ok ? core::Verdict::kPassed : core::Verdict::kRefused;
      if (ok) {
        g.heading = h;
        g.point.z() += raise;  // held above the neighbour it lies on (0 for most)
        c.raise[ks] = raise;
        ++passed;
      }
      c.checked[ks] = true;
      c.reachable[ks] = ok;
      c.heading[ks] = g.heading;
    }
  }
}

}  // namespace surgauto::robot
