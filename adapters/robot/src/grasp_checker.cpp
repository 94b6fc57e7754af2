// The robot-side grasp check (grasp_checker.hpp).
#include "surgauto/robot/grasp_checker.hpp"

#include <array>
#include <cmath>

#include "surgauto/core/pose.hpp"

namespace surgauto::robot {
namespace {

constexpr double kPi = 3.141592653589793;
using core::planar_angle;
double wrap(double a) { return core::wrap_angle(a); }

}  // namespace

GraspChecker::GraspChecker(const scene::Board& board, const Joints& seed_q, GraspCheckOptions options)
    : board_(board), model_(load_robot_model(default_urdf_path())), options_(options), seed_q_(seed_q) {
  world_ = std::make_unique<CollisionWorld>(model_, load_skip_list(default_skip_list_path(), &model_));
  rng_.s = options_.seed * 0xD1B54A32D192ED03ull + 7;
  for (int i = 0; i < core::kMaxRings; ++i) target_[static_cast<std::size_t>(i)] = i;
}

GraspChecker::GraspChecker(const RobotModel& model, const std::vector<LinkPair>& skip, const scene::Board& board,
                           const Joints& seed_q, GraspCheckOptions options)
    : board_(board), model_(model), options_(options), seed_q_(seed_q) {
  world_ = std::make_unique<CollisionWorld>(model_, skip);
  rng_.s = options_.seed * 0xD1B54A32D192ED03ull + 7;
  for (int i = 0; i < core::kMaxRings; ++i) target_[static_cast<std::size_t>(i)] = i;
}

GraspChecker::~GraspChecker() = default;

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
  const scene::Ring* ring = nullptr;
  for (const auto& r : board_.rings)
    if (static_cast<int>(r.colour) == colour) ring = &r;
  const double minor = ring ? ring->minor_radius : 0.006;
  const core::Vec3& top = peg_top_[static_cast<std::size_t>(peg)];
  const core::Vec3 release(top.x() + offset.x(), top.y() + offset.y(), top.z() + options_.release_clearance + minor);
  if (std::hypot(release.x(), release.y()) < options_.min_reach) return false;
  const core::Vec3 pre = release + core::Vec3(0, 0, options_.prerelease_height);
  Joints q_pre, q_rel;
  if (!pose_free(pre, heading, from, q_pre)) return false;
  if (!pose_free(release, heading, q_pre, q_rel)) return false;
  return ik_->segment_free(q_pre, q_rel, minor);
}

bool GraspChecker::reachable(const core::Vec3& point, const core::Vec3& centre, int colour, double radial_heading, double& heading_out) {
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
    if (!placeable(point - centre, colour, h, q_grasp)) continue;        // and the place
    heading_out = h;
    return true;
  }
  return false;
}

void GraspChecker::check(core::Percept& p) {
  update_pegs(p);
  if (!pegs_set_) return;  // nothing calibrated to check against yet
  for (int s = 0; s < static_cast<int>(p.rings.size()); ++s) {
    core::RingPercept& r = p.rings[static_cast<std::size_t>(s)];
    if (!r.found || r.candidate_count <= 0) continue;
    Cached& c = cache_[static_cast<std::size_t>(s)];
    const bool reuse = c.valid && (r.centre - c.centre).norm() <= options_.reuse_distance;
    if (reuse) {
      for (int k = 0; k < r.candidate_count; ++k) {
        core::GraspCandidate& g = r.candidates[static_cast<std::size_t>(k)];
        const double ang = planar_angle(g.point - r.centre);
        for (int j = 0; j < c.count; ++j)
          if (std::abs(wrap(ang - c.angle[static_cast<std::size_t>(j)])) < 10.0 * kPi / 180.0) {
            g.verdict = core::make_verdict(c.checked[static_cast<std::size_t>(j)], c.reachable[static_cast<std::size_t>(j)]);
            if (g.passed()) g.heading = c.heading[static_cast<std::size_t>(j)];
          }
      }
      continue;
    }
    int passed = 0;
    c = Cached{};
    c.valid = true;
    c.centre = r.centre;
    c.count = r.candidate_count;
    for (int k = 0; k < r.candidate_count; ++k) {
      core::GraspCandidate& g = r.candidates[static_cast<std::size_t>(k)];
      const auto ks = static_cast<std::size_t>(k);
      c.angle[ks] = planar_angle(g.point - r.centre);
      if (passed >= options_.want_reachable) continue;  // enough: the rest stay unchecked
      double h = g.heading;
      const bool ok = reachable(g.point, r.centre, s, g.heading, h);
      g.verdict = ok ? core::Verdict::kPassed : core::Verdict::kRefused;
      if (ok) {
        g.heading = h;
        ++passed;
      }
      c.checked[ks] = true;
      c.reachable[ks] = ok;
      c.heading[ks] = g.heading;
    }
  }
}

}  // namespace surgauto::robot
