#pragma once
// Collision-free inverse kinematics by seeded sampling and damped least squares.
//
// solve(): first refine from the current configuration (the warm start the closed loop hits
// every 10 ms); if that lands, is collision-free and the straight joint-space segment to it is
// free, it is the answer. Next, when the request carries a hint (the answer to the previous,
// nearby target), refine from it and take it on the same terms: the answers then stay on one of
// the arm's redundant solutions from tick to tick instead of jumping between the nearest of each
// tick's random samples (the arm chasing such jumps left every segment the IK had checked).
// Otherwise up to max_samples starts are drawn from the explicit
// generator state (some near the current configuration, the rest uniform within the soft
// limits), each refined by DLS clamped to the soft limits; of the converged collision-free
// results the one nearest to the current configuration wins (segment-free ones first).
// Bounded work: at most (2 + max_samples) * max_iterations DLS iterations and as many
// collision queries; never loops on its own. Same request (including the generator state)
// gives the same bytes out.
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/kinematics.hpp"

namespace surgauto::robot {

/// Explicit generator state (SplitMix64): the caller owns it and gets the advanced state back.
struct RngState {
  uint64_t s = 0x9E3779B97F4A7C15ull;
};
uint64_t next_u64(RngState& r) noexcept;
double next_unit(RngState& r) noexcept;  ///< uniform in [0, 1), 53 bits

/// Fixed integer codes: >= 0 an answer, < 0 none (q holds the best attempt).
enum class IkStatus : int32_t {
  kSolved = 0,               ///< reached, collision-free, segment from q_current free
  kSegmentBlocked = 1,       ///< reached and collision-free, but the straight segment collides
  kUnreachable = -1,         ///< no start converged to the pose within the soft limits
  kObstructed = -2,          ///< converged, but every such configuration collides
  kInvalidInput = -3,        ///< non-finite target or current configuration
};
const char* ik_status_name(IkStatus s) noexcept;

enum class IkTarget : int32_t {
  kPose = 0,           ///< position and full orientation
  kVerticalGrasp = 1,  ///< position, tool z pointing straight down (-z of the base); yaw free
};

struct IkOptions {
  int max_samples = 24;            ///< sampled starts after the warm start
  int local_samples = 8;           ///< of which drawn near q_current (uniform +- local_radius)
  double local_radius = 0.5;       ///< rad
  int max_iterations = 60;         ///< DLS iterations per start
  double damping = 1e-2;           ///< lambda of DLS (J^T (J J^T + lambda^2 I)^-1)
  double max_step = 0.3;           ///< largest joint change per DLS iteration, rad
  double position_tolerance = 1e-5;     ///< m
  double orientation_tolerance = 1e-4;  ///< rad
  double clearance = 0.0;          ///< minimum distance counted as free, m
  double segment_resolution = 0.02;  ///< largest joint change between checked segment points, rad
};

struct IkRequest {
  Eigen::Isometry3d target = Eigen::Isometry3d::Identity();  ///< base from tool
  IkTarget mode = IkTarget::kPose;
  Joints q_current = Joints::Zero();
  double finger = 0.04;  ///< one finger's opening (gripper width / 2), m
  RngState rng;
  /// The answer to the previous target, when it was taken (continuity); has_hint false: none.
  bool has_hint = false;
  Joints q_hint = Joints::Zero();
};

struct IkResult {
  IkStatus status = IkStatus::kInvalidInput;
  Joints q = Joints::Zero();     ///< the answer, or the best attempt
  double position_error = 0;     ///< m
  double orientation_error = 0;  ///< rad (vertical grasp: angle of tool z from straight down)
  double clearance = 0;          ///< smallest distance at q (full query), m
  bool segment_free = false;
  int starts = 0;                ///< starts refined (1 = warm start only)
  int iterations = 0;            ///< DLS iterations in total
  RngState rng;                  ///< generator state after the call
};

class IkSolver {
 public:
  IkSolver(const CollisionWorld& world, IkOptions options = {});
  IkResult solve(const IkRequest& request) const noexcept;
  /// True when every point of the straight segment q0 -> q1 at the set resolution is free.
  bool segment_free(const Joints& q0, const Joints& q1, double finger) const noexcept;
  const IkOptions& options() const noexcept { return options_; }

 private:
  struct Attempt {
    Joints q;
    double position_error, orientation_error;
    bool converged;
    int iterations;
  };
  Attempt refine(const Joints& start, const IkRequest& request) const noexcept;

  const CollisionWorld& world_;
  const Kinematics& kin_;
  IkOptions options_;
};

/// Pose and orientation error of `tcp` against the target in the given mode.
void pose_error(const Eigen::Isometry3d& tcp, const Eigen::Isometry3d& target, IkTarget mode,
                double& position_error, double& orientation_error) noexcept;

}  // namespace surgauto::robot
