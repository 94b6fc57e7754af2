#pragma once
// The FCL collision world of the arm: the arm's capsules and finger boxes (self-collision with
// a skip list), the table, the pegs, and the ring held by the gripper when there is one.
// Set-up (constructor, set_board, attach_ring) allocates; check() and is_free() do not allocate
// after the first call and never throw.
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

struct WorldOptions {
  /// Links mounted on the table (their height never changes): not checked against it.
  std::vector<std::string> table_exempt_links{"panda_link0", "panda_link1"};
  /// Links the held ring touches by design (not checked against the ring).
  std::vector<std::string> ring_exempt_links{"panda_hand", "panda_leftfinger", "panda_rightfinger"};
  /// Check the held ring against the table. Off by default: a ring is lifted from and placed onto
  /// the table, and its enclosing capsules reach 2.3 mm below the torus (the fingers, checked
  /// against the table, keep the hand off it).
  bool ring_vs_table = false;
  int ring_capsules = 8;          ///< capsules (chords) approximating a held torus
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

  /// Full query: whether q is free and the smallest distance over all pairs (exact minimum,
  /// pruned by bounding spheres). finger: one finger's opening, m (gripper width / 2).
  CollisionReport check(const Joints& q, double finger) const noexcept;
  /// True when every checked pair is at least `margin` apart; stops at the first violation.
  bool is_free(const Joints& q, double finger, double margin = 0.0) const noexcept;
  /// Reference query: FCL distance on every pair, no pruning (for tests and benchmarks).
  CollisionReport check_exhaustive(const Joints& q, double finger) const noexcept;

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
    CollisionShape shape;                                         // robot bodies
    Eigen::Isometry3d fixed = Eigen::Isometry3d::Identity();      // world pose (obstacles) or tcp_from_body (ring)
    double bound = 0;                                             // bounding sphere radius about the origin
  };
  struct Pair {
    int a, b;
  };
  void rebuild_pairs();
  // Poses of every body at (q, finger) into poses_; returns false on non-finite input.
  bool place(const Joints& q, double finger) const noexcept;
  double lower_bound(const Pair& p) const noexcept;
  double distance(const Pair& p) const noexcept;

  Kinematics kin_;
  WorldOptions options_;
  std::vector<std::string> links_;
  std::vector<std::vector<bool>> skip_;  // link x link
  std::vector<Body> bodies_;             // robot bodies first, then obstacles, then ring
  int robot_bodies_ = 0;
  bool holding_ = false;
  std::vector<Pair> pairs_;
  mutable std::vector<Eigen::Isometry3d> poses_;
  mutable std::vector<std::pair<double, int>> order_;
};

/// Capsules (centre pose with z along the chord, length, radius) enclosing a torus of the given
/// radii lying in the ring frame's xy plane; n chords.
struct RingCapsule {
  Eigen::Isometry3d ring_from_capsule;
  double length, radius;
};
std::vector<RingCapsule> torus_capsules(double major_radius, double minor_radius, int n);

}  // namespace surgauto::robot
