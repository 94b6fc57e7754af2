// The certified swept-segment check of CollisionWorld: per-joint reach bounds (set-up) and
// conservative advancement by bisection along a straight joint-space segment (query).
//
// Bound. A point p carried by the chain moves, when joint j turns at rate w_j, at
// |sum_j w_j axis_j x (p - o_j)| <= sum_j |w_j| dist(p, axis_j). So along q0 -> q1 its path is
// at most sum_j |dq_j| r_j long, r_j bounding dist(p, axis_j) for every p that joint j carries,
// whatever the later joints. Seen from moving frame m, only the joints after m count, so the
// distance between a pair's bodies changes by at most M_p = sum_{j in J_p} |dq_j| r_{b,j}, with
// J_p the joints between the two bodies' frames (all joints up to the body's frame for an
// obstacle pair) and r_{b,j} the bound of the deeper body b alone.
//
// Axis distance of a body b in moving frame m (joint j carries it when j < m):
//   j = m - 1: the body is rigid in joint j's own frame: the largest distance of its extreme
//              points (capsule ends + radius, box corners, a mesh's bounding box corners) from
//              the axis, exactly (for a mesh: a bound);
//   j < m - 1: |origin_{j+1} off joint j's axis| + sum_{k=j+2}^{m-1} |origin_k| + max |p| in
//              frame m (the chain from joint j's frame, each later offset turned any way).
// Fingers: the extreme points at both ends of [0, finger_max] (a point's distance is convex in
// the opening, so the largest is at an end). The held ring: its capsules in frame 7 via the TCP.
//
// Distances. Each evaluated configuration gives every pair still in question a lower bound of its
// distance: between capsules enclosing the two bodies (closed form; exact for two capsules), or
// the lowest point over the table top; FCL's exact distance is asked only where that bound is
// within the margin or might be the smallest found so far. Any lower bound keeps the certificate
// sound; the closer it is, the fewer bisections.
#include <algorithm>
#include <cmath>
#include <limits>

#include "surgauto/robot/collision_world.hpp"

namespace surgauto::robot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// FCL's GJK/EPA distances (boxes, cylinders) are within its default 1e-6 tolerance; the
// certificate asks for that much more than the margin.
constexpr double kDistanceTolerance = 1e-6;

struct Ball {
  Eigen::Vector3d c;
  double r;
};

// Balls whose convex hull holds the shape, given the shape's pose in its moving frame.
int shape_balls(const CollisionShape& s, const Eigen::Isometry3d& pose, Ball* out) {
  switch (s.type) {
    case ShapeType::kCapsule:
    case ShapeType::kCylinder: {  // a cylinder lies inside the capsule of its radius and length
      const Eigen::Vector3d h = pose.linear().col(2) * (0.5 * s.length);
      out[0] = {pose.translation() - h, s.radius};
      out[1] = {pose.translation() + h, s.radius};
      return 2;
    }
    case ShapeType::kSphere:
      out[0] = {pose.translation(), s.radius};
      return 1;
    case ShapeType::kBox: {
      int n = 0;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner(((k & 1) ? 0.5 : -0.5) * s.box_size.x(), ((k & 2) ? 0.5 : -0.5) * s.box_size.y(),
                                     ((k & 4) ? 0.5 : -0.5) * s.box_size.z());
        out[n++] = {pose * corner, 0.0};
      }
      return n;
    }
    case ShapeType::kMesh: {  // its enclosing capsule or the corners of its bounding box, the smaller
      const MeshData& m = *s.mesh;
      const Eigen::Vector3d lo = m.lower, hi = m.upper;
      const double capsule = 3.14159265358979323846 * m.capsule_radius * m.capsule_radius *
                             ((m.capsule_b - m.capsule_a).norm() + 4.0 / 3.0 * m.capsule_radius);
      if (capsule <= (hi - lo).prod()) {
        out[0] = {pose * m.capsule_a, m.capsule_radius};
        out[1] = {pose * m.capsule_b, m.capsule_radius};
        return 2;
      }
      for (int k = 0; k < 8; ++k)
        out[k] = {pose * Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z()), 0.0};
      return 8;
    }
  }
  return 0;
}

double off_axis(const Eigen::Vector3d& p, const Eigen::Vector3d& axis) { return (p - p.dot(axis) * axis).norm(); }

// Distance between segments p1-q1 and p2-q2 (Ericson, Real-Time Collision Detection 5.1.9; either
// may be a point).
double segment_distance(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1, const Eigen::Vector3d& p2,
                        const Eigen::Vector3d& q2) noexcept {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
  double s = 0, t = 0;
  if (a > 0 && e > 0) {
    const double b = d1.dot(d2), c = d1.dot(r), denom = a * e - b * b;
    s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
    t = (b * s + f) / e;
    if (t < 0) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else if (t > 1) {
      t = 1;
      s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  } else if (a > 0) {
    s = std::clamp(-d1.dot(r) / a, 0.0, 1.0);
  } else if (e > 0) {
    t = std::clamp(f / e, 0.0, 1.0);
  }
  return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

}  // namespace

const char* segment_status_name(SegmentStatus s) noexcept {
  switch (s) {
    case SegmentStatus::kFree: return "free";
    case SegmentStatus::kCollision: return "collision";
    case SegmentStatus::kUncertified: return "uncertified";
    case SegmentStatus::kInvalidInput: return "invalid_input";
  }
  return "unknown";
}

void CollisionWorld::compute_reach() {
  const std::size_t n = bodies_.size();
  body_frame_.assign(n, -1);
  body_reach_.assign(n, std::array<double, kJoints>{});
  joint_reach_.setZero();
  body_hull_.assign(n, Hull{});
  Frames identity;
  for (auto& f : identity) f.setIdentity();
  for (std::size_t i = 0; i < n; ++i) {
    const Body& b = bodies_[i];
    if (b.kind != Kind::kTable) {  // the enclosing capsule (the table has its own bound)
      Hull& h = body_hull_[i];
      const CollisionShape& s = b.shape;
      if (s.type == ShapeType::kCapsule || s.type == ShapeType::kCylinder) {
        h.half.z() = 0.5 * s.length;
        h.radius = s.radius;
      } else if (s.type == ShapeType::kSphere) {
        h.radius = s.radius;
      } else if (s.type == ShapeType::kMesh) {
        // The mesh's enclosing capsule (read_mesh: every vertex within its radius, and as a
        // distance to a segment is convex, the hull of the vertices too).
        h.centre = 0.5 * (s.mesh->capsule_a + s.mesh->capsule_b);
        h.off_centre = true;
        h.half = 0.5 * (s.mesh->capsule_b - s.mesh->capsule_a);
        h.radius = s.mesh->capsule_radius;
      } else {  // a box: along its longest side, radius the half diagonal across it
        h.box_half = 0.5 * s.box_size;
        int k = 0;
        h.box_half.maxCoeff(&k);
        Eigen::Vector3d across = h.box_half;
        across[k] = 0;
        h.half[k] = h.box_half[k];
        h.radius = across.norm();
      }
    }
    Ball balls[16];
    int count = 0;
    int frame = 0;
    if (b.kind == Kind::kRobot) {
      frame = b.shape.moving_frame;
      count = shape_balls(b.shape, shape_pose(b.shape, identity, 0.0), balls);
      if (!b.shape.slide_axis.isZero())
        count += shape_balls(b.shape, shape_pose(b.shape, identity, finger_max_), balls + count);
    } else if (b.kind == Kind::kRing) {
      frame = kJoints;  // carried by the TCP, fixed in the frame after joint 7
      count = shape_balls(b.shape, flange_from_tcp_ * b.fixed, balls);
    } else {
      continue;  // obstacles do not move
    }
    body_frame_[i] = frame;
    if (frame == 0) continue;
    double far = 0, own = 0;
    const Eigen::Vector3d& axis = joint_axis_[frame - 1];
    for (int k = 0; k < count; ++k) {
      far = std::max(far, balls[k].c.norm() + balls[k].r);
      own = std::max(own, off_axis(balls[k].c, axis) + balls[k].r);
    }
    std::array<double, kJoints>& r = body_reach_[i];
    r[frame - 1] = own;
    double chain = far;  // sum_{k=j+2}^{m-1} |origin_k| + far, grown as j goes down
    for (int j = frame - 2; j >= 0; --j) {
      r[j] = off_axis(joint_origin_[j + 1].translation(), joint_axis_[j]) + chain;
      chain += joint_origin_[j + 1].translation().norm();
    }
    for (int j = 0; j < frame; ++j) joint_reach_[j] = std::max(joint_reach_[j], r[j]);
  }
  pair_weight_.assign(pairs_.size(), std::array<double, kJoints>{});
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const int fa = body_frame_[pairs_[k].a], fb = body_frame_[pairs_[k].b];
    // The deeper body moves relative to the other through the joints between their frames; an
    // obstacle (-1) counts as the base.
    const int deeper = fa >= fb ? pairs_[k].a : pairs_[k].b;
    const int lo = std::max(0, std::min(fa, fb)), hi = std::max(fa, fb);
    for (int j = lo; j < hi; ++j) pair_weight_[k][j] = body_reach_[deeper][j];
  }
}

double CollisionWorld::sweep_bound(const Joints& dq) const noexcept { return joint_reach_.dot(dq.cwiseAbs()); }

double CollisionWorld::sweep_bound(int body, const Joints& dq, int from_frame) const noexcept {
  if (body < 0 || body >= static_cast<int>(bodies_.size())) return 0.0;
  double s = 0;
  for (int j = std::max(0, from_frame); j < body_frame_[body]; ++j) s += body_reach_[body][j] * std::abs(dq[j]);
  return s;
}

void CollisionWorld::place_hulls() const noexcept {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    if (bodies_[i].kind == Kind::kTable) continue;
    const Eigen::Vector3d h = poses_[i].linear() * body_hull_[i].half;
    const Eigen::Vector3d c = body_hull_[i].off_centre ? Eigen::Vector3d(poses_[i] * body_hull_[i].centre) : poses_[i].translation();
    seg_ends_[i] = {c - h, c + h};
  }
}

double CollisionWorld::hull_bound(const Pair& p) const noexcept {
  const bool a_table = bodies_[p.a].kind == Kind::kTable, b_table = bodies_[p.b].kind == Kind::kTable;
  if (a_table || b_table) {  // everything below the table top is the table (or farther)
    const int i = a_table ? p.b : p.a;
    const double top = bodies_[a_table ? p.a : p.b].fixed.translation().z() + 0.5 * options_.table_thickness;
    const Hull& h = body_hull_[i];
    if (!h.box_half.isZero()) {  // a box: its lowest corner
      const Eigen::Matrix3d& r = poses_[i].linear();
      return poses_[i].translation().z() - std::abs(r(2, 0)) * h.box_half.x() - std::abs(r(2, 1)) * h.box_half.y() -
             std::abs(r(2, 2)) * h.box_half.z() - top;
    }
    return std::min(seg_ends_[i][0].z(), seg_ends_[i][1].z()) - h.radius - top;
  }
  return segment_distance(seg_ends_[p.a][0], seg_ends_[p.a][1], seg_ends_[p.b][0], seg_ends_[p.b][1]) -
         body_hull_[p.a].radius - body_hull_[p.b].radius;
}

SegmentReport CollisionWorld::check_segment(const Joints& q0_in, const Joints& q1_in, double finger,
                                            const SegmentOptions& options) const noexcept {
  SegmentReport r;
  r.clearance_bound = -kInf;
  if (!q0_in.allFinite() || !q1_in.allFinite() || !(finger >= 0.0 && finger <= finger_max_) ||
      !std::isfinite(options.margin) || !(options.min_step >= 0.0) || !std::isfinite(options.min_step) ||
      options.max_configurations < 2) {
    r.status = SegmentStatus::kInvalidInput;
    r.min_distance = -kInf;
    return r;
  }
  // One canonical direction, so that the two directions give the same bits.
  const bool swap =
      std::lexicographical_compare(q1_in.data(), q1_in.data() + kJoints, q0_in.data(), q0_in.data() + kJoints);
  const Joints& q0 = swap ? q1_in : q0_in;
  const Joints& q1 = swap ? q0_in : q1_in;
  const Joints delta = q1 - q0;
  const Joints step = delta.cwiseAbs();
  const double span = step.maxCoeff();
  const double margin = options.margin;
  const double need = margin + kDistanceTolerance;
  const std::size_t n = pairs_.size();
  for (std::size_t k = 0; k < n; ++k) {
    double m = 0;
    for (int j = 0; j < kJoints; ++j) m += pair_weight_[k][j] * step[j];
    seg_sweep_[k] = m;
  }
  r.min_distance = kInf;
  double bound = kInf;
  auto found = [&](double d, double s) {
    if (d < r.min_distance) {
      r.min_distance = d;
      r.at = s;
    }
  };
  auto finish = [&](SegmentStatus status) {
    r.status = status;
    r.free = status == SegmentStatus::kFree;
    if (r.free) r.clearance_bound = bound;
    if (swap) r.at = 1.0 - r.at;
    return r;
  };
  auto locate = [&](double s) {
    place(s == 1.0 ? q1 : Joints(q0 + s * delta), finger);
    place_hulls();
    ++r.configurations;
  };

  // A pair's value at a configuration is a lower bound of its distance there: the distance
  // between the enclosing capsules (closed form), or FCL's exact distance where that bound is
  // within the margin, or where it might be the smallest distance found so far.
  // Both ends first: the exact minimum over every pair (visited in increasing bound order); a
  // pair whose value there, less its whole sweep, exceeds the margin is certified outright.
  SegmentItem* const items = seg_items_.data();
  int count = 0;
  for (int end = 0; end < 2; ++end) {
    locate(end);
    for (std::size_t k = 0; k < n; ++k) order_[k] = {hull_bound(pairs_[k]), static_cast<int>(k)};
    std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(n));
    double best = kInf;
    for (std::size_t k = 0; k < n; ++k) {
      const int p = order_[k].second;
      const int slot = end == 0 ? 0 : seg_slot_[p];  // < 0: already certified from the first end
      double v = order_[k].first;
      if (v < best || (slot >= 0 && v <= need)) {
        v = distance(pairs_[p], false);
        ++r.pairs_checked;
        best = std::min(best, v);
        if (v <= margin) {
          found(v, end);
          return finish(SegmentStatus::kCollision);
        }
      }
      if (slot < 0) continue;
      if (v - seg_sweep_[p] > need) {
        bound = std::min(bound, v - seg_sweep_[p]);
        if (end == 0) seg_slot_[p] = -1;
        else items[slot].pair = -1;
      } else if (end == 0) {
        seg_slot_[p] = count;
        items[count++] = {p, v, 0.0};
      } else {
        items[slot].vb = v;
      }
    }
    found(best, end);
  }
  int kept = 0;
  for (int i = 0; i < count; ++i)
    if (items[i].pair >= 0) items[kept++] = items[i];

  // Pieces, left to right (depth first). A piece's items live in the slot of its stack index;
  // splitting piece t writes the left half to slot t + 1 and the right half over slot t.
  int top = 0;
  if (kept > 0) seg_stack_[top++] = {0.0, 1.0, 0, kept};
  while (top > 0) {
    const int t = top - 1;
    const SegmentPiece piece = seg_stack_[t];
    --top;
    SegmentItem* const it = items + static_cast<std::size_t>(t) * n;
    const double len = piece.b - piece.a;
    int failed = 0;
    for (int i = 0; i < piece.count; ++i) {
      const double g = 0.5 * (it[i].va + it[i].vb - seg_sweep_[it[i].pair] * len);
      if (g > need) bound = std::min(bound, g);
      else it[failed++] = it[i];
    }
    if (failed == 0) continue;
    if (piece.depth >= kSegmentMaxDepth || span * len * 0.5 < options.min_step ||
        r.configurations >= options.max_configurations)
      return finish(SegmentStatus::kUncertified);
    for (int i = 0; i < failed; ++i)  // an end within the tolerance band (exact there) never certifies
      if (it[i].va <= need || it[i].vb <= need) return finish(SegmentStatus::kUncertified);
    const double mid = 0.5 * (piece.a + piece.b);
    const double half = 0.5 * len;
    locate(mid);
    SegmentItem* const left = it + n;
    int halves = 0;
    for (int i = 0; i < failed; ++i) {
      const SegmentItem item = it[i];
      const double sweep = seg_sweep_[item.pair] * half;
      double v = hull_bound(pairs_[item.pair]);
      if (v - sweep > need) {  // certified on both halves from the midpoint alone
        bound = std::min(bound, v - sweep);
        continue;
      }
      if (v <= need || v < r.min_distance) {
        v = distance(pairs_[item.pair], false);
        ++r.pairs_checked;
        found(v, mid);
        if (v <= margin) return finish(SegmentStatus::kCollision);
        if (v - sweep > need) {
          bound = std::min(bound, v - sweep);
          continue;
        }
      }
      left[halves] = {item.pair, item.va, v};
      it[halves] = {item.pair, v, item.vb};  // halves <= i: item i was read already
      ++halves;
    }
    if (halves == 0) continue;
    seg_stack_[t] = {mid, piece.b, piece.depth + 1, halves};
    seg_stack_[t + 1] = {piece.a, mid, piece.depth + 1, halves};
    top = t + 2;
  }
  return finish(SegmentStatus::kFree);
}

}  // namespace surgauto::robot
