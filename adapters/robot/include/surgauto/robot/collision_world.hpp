#pragma once
// The FCL collision world of the arm: the arm's capsules and finger boxes (self-collision with
// a skip list), the table, the pegs, and the ring held by the gripper when there is one.
// Set-up (constructor, set_board, attach_ring) allocates; check(), is_free() and check_segment()
// (the certified swept-segment check, src/collision_segment.cpp) do not allocate
// after the first call and never throw.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"

namespace fcl {
template <typename S> class CollisionGeometry;
}

namespace surgauto::robot {

/// How a collision mesh is checked (measured in docs/robot.md, "Collision meshes").
enum class MeshCollision : int {
  /// The convex hull of its vertices (fcl::Convex, GJK): a solid, so a body wholly inside reads as
  /// an overlap; conservative for a non-convex mesh (the hull holds it).
  kConvexHull = 0,
  /// The triangles themselves (fcl::BVHModel<OBBRSS>): exact for a non-convex mesh, but a surface:
  /// a body wholly inside it reads as apart.
  kTriangles = 1,
};

struct WorldOptions {
  MeshCollision mesh_collision = MeshCollision::kConvexHull;
  /// Links mounted on the table (their height never changes): not checked against it. Empty: the
  /// model's own (RobotModel::mounted_links, found from its tree: the Panda's link0 and link1).
  std::vector<std::string> table_exempt_links;
  /// Links the held ring touches by design (not checked against the ring). Empty: the model's own
  /// (RobotModel::hand_links: the Panda's hand and fingers).
  std::vector<std::string> ring_exempt_links;
  /// Check the held ring against the table. Off by default: a ring is lifted from and placed onto
  /// the table, and its enclosing capsules reach 2.3 mm below the torus (the fingers, checked
  /// against the table, keep the hand off it).
  bool ring_vs_table = false;
  int ring_capsules = 8;          ///< capsules (chords) approximating a held torus (at least)
  /// m: the chords' sagitta R (1 - cos(pi / n)) at most this (more chords for a larger ring). The
  /// capsules enclose the torus, their radius grown by the sagitta, so they reach up to twice it
  /// into the ring's hole: 1 mm with this. A ring resting against a peg inside it (the simulator
  /// leaves 1 mm) met that peg when held on 8 chords, which reach 8.4 mm into a 5.5 cm ring's
  /// hole (4.6 mm into a 3 cm ring's).
  double ring_capsule_sagitta = 0.0005;
  double table_half_size = 1.0;   ///< half side of the table box, m
  double table_thickness = 0.05;  ///< m, below table_height
};

/// Result of one collision query.
struct CollisionReport {
  bool free = true;
  /// Smallest distance between any two checked bodies, m (negative: penetration depth).
  double min_distance = 0;
  int body_a = -1, body_b = -1;  ///< bodies of that pair (names via body_name())
  int pairs_checked = 0;         ///< narrow-phase (FCL) distance calls made
};

/// Settings of the certified segment check (CollisionWorld::check_segment).
struct SegmentOptions {
  double margin = 0.0;            ///< every checked pair must stay farther apart than this, m
  double min_step = 1e-4;         ///< no bisection below this largest joint change, rad
  int max_configurations = 4096;  ///< configurations evaluated at most, both ends included
};

/// Outcome of check_segment. Fixed codes: >= 0 certified, < 0 not.
enum class SegmentStatus : int32_t {
  kFree = 0,           ///< certified: every checked pair stays > margin all along the segment
  kCollision = -1,     ///< a configuration on the segment (an end or a bisection point) is within margin
  kUncertified = -2,   ///< no collision found, but min_step or max_configurations was reached first
  kInvalidInput = -3,  ///< non-finite joints, finger outside [0, finger_max], or bad options
};
const char* segment_status_name(SegmentStatus s) noexcept;

struct SegmentReport {
  SegmentStatus status = SegmentStatus::kInvalidInput;
  bool free = false;  ///< status == kFree
  /// Smallest pair distance found, m: the exact minimum over all pairs at each end, and the pairs
  /// that needed refining at the bisection points. On a collision: the colliding pair's distance
  /// (<= margin; 0 for an overlap, whose depth is not computed).
  double min_distance = 0;
  double at = 0;  ///< where min_distance was found: segment parameter in [0, 1], 0 = q0
  /// When free: a certified lower bound of every checked pair's distance anywhere along the
  /// segment (> margin; the true clearance lies between this and min_distance). -inf otherwise.
  double clearance_bound = 0;
  int configurations = 0;  ///< configurations placed (forward kinematics and body poses)
  int pairs_checked = 0;   ///< narrow-phase (FCL) distance calls
};

class CollisionWorld {
 public:
  CollisionWorld(const RobotModel& model, const std::vector<LinkPair>& skip, WorldOptions options = {});
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  /// Replaces the obstacles by the board's table and pegs (rings on the board are not obstacles).
  void set_board(const scene::Board& board);
  /// Removes every obstacle (table and pegs); self-collision stays.
  void clear_obstacles();
  /// A ring held by the gripper: its pose in the tool (TCP) frame. Enlarges the collision set.
  void attach_ring(const Eigen::Isometry3d& tcp_from_ring, double major_radius, double minor_radius);
  void detach_ring();
  bool holding_ring() const noexcept { return holding_; }
  /// A ring taken where it already touches an obstacle (lying against a peg, leaning on it): the
  /// held ring's pairs with every obstacle nearer than `touch` at q are left out of the checks, the
  /// world's own contact, not one the arm makes. update_ring_allowance ends each allowance once the
  /// arm has the ring `clear` away from that obstacle. Set-up work (allocates); detach_ring and
  /// set_board end every allowance.
  void allow_ring_touches(const Joints& q, double finger, double touch);
  /// Ends the allowances of the obstacles the held ring is now at least `clear` from at q (true
  /// when one ended). Allocates only when one ends.
  bool update_ring_allowance(const Joints& q, double finger, double clear);
  int allowed_touches() const noexcept { return static_cast<int>(allowed_.size()); }

  /// Full query: whether q is free and the smallest distance over all pairs (exact minimum,
  /// pruned by bounding spheres). finger: one finger's opening, m (gripper width / 2).
  CollisionReport check(const Joints& q, double finger) const noexcept;
  /// True when every checked pair is at least `margin` apart; stops at the first violation.
  bool is_free(const Joints& q, double finger, double margin = 0.0) const noexcept;
  /// Reference query: FCL distance on every pair, no pruning (for tests and benchmarks).
  CollisionReport check_exhaustive(const Joints& q, double finger) const noexcept;
  /// The robot links in contact at q (distance <= 0), one pair of names each, over the robot-robot
  /// pairs the world checks (set-up: allocates; for deriving a skip list).
  std::vector<LinkPair> touching_links(const Joints& q, double finger) const;

  /// Certified check of the straight joint-space segment q0 -> q1 at a fixed finger opening
  /// (conservative advancement): a pair with lower bounds d(a), d(b) of its distance at the ends
  /// of a piece [a, b] of the segment (enclosing-capsule distances, FCL's where those are too
  /// close to tell) and d(a) + d(b) - M (b - a) > 2 (margin + 1e-6 m) is free all along the
  /// piece, M bounding how far the pair's bodies move relative to each other over the whole
  /// segment (see sweep_bound); pieces where some pair fails are bisected, down to min_step.
  /// The 1e-6 m covers FCL's GJK distance tolerance. Pairs the world skips stay skipped. The
  /// answer does not depend on the direction (q1 -> q0 gives the same report, `at` mirrored).
  /// No allocation of its own (FCL's GJK pairs allocate inside FCL), no throw.
  SegmentReport check_segment(const Joints& q0, const Joints& q1, double finger,
                              const SegmentOptions& options = {}) const noexcept;
  /// Per joint i: an upper bound of the distance from joint i's axis of any point of the
  /// collision geometry after it (arm shapes, fingers anywhere in [0, finger_max], the held ring),
  /// whatever the later joints are. Recomputed by attach_ring, detach_ring and set_board.
  const Joints& joint_reach() const noexcept { return joint_reach_; }
  /// Bound on the path length of any point of the moving geometry when the joints change by dq
  /// along a straight segment: sum_i |dq_i| joint_reach()_i, m.
  double sweep_bound(const Joints& dq) const noexcept;
  /// Same for one body as seen from moving frame `from_frame` (0 = base; only the joints from
  /// there to the body's frame count), with that body's own per-joint bounds. 0 for obstacles.
  double sweep_bound(int body, const Joints& dq, int from_frame = 0) const noexcept;
  /// One finger's largest opening in the model, m (check_segment accepts [0, finger_max]).
  double finger_max() const noexcept { return finger_max_; }

  int body_count() const noexcept { return static_cast<int>(bodies_.size()); }
  const std::string& body_name(int i) const { return bodies_.at(i).name; }
  /// Number of body pairs a full query considers (self + environment + ring).
  int pair_count() const noexcept;
  const Kinematics& kinematics() const noexcept { return kin_; }

 private:
  enum class Kind : int { kRobot, kTable, kPeg, kRing };
  struct Body {
    std::string name;
    Kind kind = Kind::kRobot;
    int link = -1;  // index into link names (robot bodies)
    std::shared_ptr<fcl::CollisionGeometry<double>> geometry;
    CollisionShape shape;  // robot bodies; type and size only for pegs and ring capsules
    Eigen::Isometry3d fixed = Eigen::Isometry3d::Identity();      // world pose (obstacles) or tcp_from_body (ring)
    double bound = 0;                                             // bounding sphere radius about centre
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();             // in the shape frame (meshes; else the origin)
    bool off_centre = false;                                      // centre is not the shape origin
    // A sphere-swept body (capsule, sphere) is its core (segment, point) grown by core_radius: an
    // overlap's depth is core_radius less the core's distance, with no EPA (set-up makes it).
    std::shared_ptr<fcl::CollisionGeometry<double>> core;
    double core_radius = 0;
  };
  struct Pair {
    int a, b;
  };
  void rebuild_pairs();
  double ring_distance(int obstacle) const noexcept;  ///< held ring to obstacle body, at the placed poses
  // Segment check (collision_segment.cpp): per-body, per-joint axis distance bounds, enclosing
  // capsules and the per-pair sweep weights (set-up); the capsules placed at the current poses,
  // and a pair's distance lower bound from them (query).
  void compute_reach();
  void place_hulls() const noexcept;
  double hull_bound(const Pair& p) const noexcept;
  // Poses of every body at (q, finger) into poses_; returns false on non-finite input.
  bool place(const Joints& q, double finger) const noexcept;
  double lower_bound(const Pair& p) const noexcept;
  Eigen::Vector3d centre_of(int body) const noexcept {
    return bodies_[body].off_centre ? Eigen::Vector3d(poses_[body] * bodies_[body].centre) : poses_[body].translation();
  }
  // FCL distance; overlapping pairs give their depth as a negative value (penetration_depth), or 0
  // when !signed_depth.
  double distance(const Pair& p, bool signed_depth = true) const noexcept;
  double penetration_depth(const Pair& p) const noexcept;
  static void make_core(Body& b);

  // Segment check scratch: one pair still to certify on a piece, with its distances at the ends.
  struct SegmentItem {
    int pair;
    double va, vb;
  };
  struct SegmentPiece {
    double a, b;
    int depth, count;
  };
  // A capsule enclosing a body: segment centre -half .. centre +half in the shape frame, radius; boxes keep
  // their half sides (the table bound uses the corners).
  struct Hull {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // segment midpoint in the shape frame (meshes)
    bool off_centre = false;
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    double radius = 0;
    Eigen::Vector3d box_half = Eigen::Vector3d::Zero();
  };
  static constexpr int kSegmentMaxDepth = 40;

  Kinematics kin_;
  WorldOptions options_;
  std::vector<std::string> links_;
  std::vector<std::vector<bool>> skip_;  // link x link
  std::vector<Body> bodies_;             // robot bodies first, then obstacles, then ring
  int robot_bodies_ = 0;
  bool holding_ = false;
  std::vector<int> allowed_;  // obstacle bodies the held ring touched when taken (allow_ring_touches)
  std::vector<Pair> pairs_;
  mutable std::vector<Eigen::Isometry3d> poses_;
  mutable std::vector<std::pair<double, int>> order_;
  // Certified segment check (collision_segment.cpp).
  std::array<Eigen::Isometry3d, kJoints> joint_origin_;  // parent moving frame to joint frame at q = 0
  std::array<Eigen::Vector3d, kJoints> joint_axis_;      // in the joint frame
  Eigen::Isometry3d flange_from_tcp_ = Eigen::Isometry3d::Identity();
  double finger_max_ = 0.04;
  std::vector<int> body_frame_;                          // moving frame (ring: 7), -1 for obstacles
  std::vector<std::array<double, kJoints>> body_reach_;  // per body, per joint: axis distance bound
  std::vector<std::array<double, kJoints>> pair_weight_; // per pair: relative sweep per |dq_j|
  std::vector<Hull> body_hull_;
  Joints joint_reach_ = Joints::Zero();
  mutable std::vector<double> seg_sweep_;       // per pair: relative motion bound over the segment
  mutable std::vector<int> seg_slot_;           // per pair: index among the first piece's items
  mutable std::vector<SegmentItem> seg_items_;  // (kSegmentMaxDepth + 2) x pair count
  mutable std::vector<SegmentPiece> seg_stack_;
  mutable std::vector<std::array<Eigen::Vector3d, 2>> seg_ends_;  // per body: hull segment ends, base frame
};

/// Capsules (centre pose with z along the chord, length, radius) enclosing a torus of the given
/// radii lying in the ring frame's xy plane; n chords.
struct RingCapsule {
  Eigen::Isometry3d ring_from_capsule;
  double length, radius;
};
std::vector<RingCapsule> torus_capsules(double major_radius, double minor_radius, int n);
/// The chords attach_ring() holds a ring of this radius on: WorldOptions::ring_capsules, or more
/// until the sagitta is at most WorldOptions::ring_capsule_sagitta (at most 256).
int ring_chord_count(double major_radius, int min_chords, double max_sagitta) noexcept;

/// A self-collision skip list for a description that comes without one (set-up, deterministic):
/// the links on neighbouring joint frames (the same moving frame, or one joint apart: what a joint
/// holds together), and the pairs in contact in at least 10 % of `samples` configurations drawn
/// uniformly within the soft limits, fingers open (shapes that overlap by design, as the Panda's
/// link1 and link3 capsules do in 27 % of them). Pairs that meet less often stay checked.
std::vector<LinkPair> derive_skip_list(const RobotModel& model, int samples = 500, uint64_t seed = 1);

}  // namespace surgauto::robot
