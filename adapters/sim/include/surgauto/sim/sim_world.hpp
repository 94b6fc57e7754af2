#pragma once
// The physics world (MuJoCo 2.2.2): built from a board (and a robot model for the arm), stepped by
// the caller's duration, driven by a hand target (free gripper) or joint targets (the arm) and a
// finger opening (ramped, never stepped), read back as ring poses and
// contacts from the physics state alone. Deterministic: the same construction and the same calls
// give the same bytes of state (same MuJoCo version, compiler, flags and architecture).
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "surgauto/core/robot_state.hpp"
#include "surgauto/scene/board.hpp"
#include "surgauto/sim/physics_settings.hpp"
#include "surgauto/sim/world_builder.hpp"

struct mjModel_;
struct mjData_;

namespace surgauto::sim {

/// Result of a command or a step. >= 0 normal, < 0 error; the codes are fixed.
enum class Status : int32_t {
  kOk = 0,
  kNonFiniteCommand = -1,  ///< a NaN or infinite target: refused, the previous target kept
  kOutOfRange = -2,        ///< an opening or force outside what the hand can do
  kBadDuration = -3,       ///< a step that is not a positive whole number of physics steps
  kPhysicsError = -4,      ///< MuJoCo raised an error or found the state unstable (last_error())
  kFailed = -5,            ///< an earlier physics error: reset() first
  kBadSize = -6,           ///< a joint command whose length is not the arm's joint count
  kWrongWorld = -7,        ///< a command for the other hand: joint targets to the free gripper, or
                           ///< a hand target to the arm
};
const char* status_name(Status s) noexcept;

/// The hand's pose as the free-floating gripper has it: tool centre point and yaw about +z.
struct HandPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

/// One ring as the physics state has it.
struct RingState {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< the torus's symmetry axis (unit)
  double linear_speed = 0.0;   ///< m/s, of the centre
  double angular_speed = 0.0;  ///< rad/s
  double rest_s = 0.0;         ///< how long it has been at rest (RestRule speeds), s
};

/// The state the verdict reads.
struct WorldState {
  double time_s = 0.0;
  double table_height = 0.0;
  std::vector<RingState> rings;
};

/// What a geom belongs to.
/// kArm: a link of the arm (index: its moving frame, 0 the base .. 7); kPalm: the hand (the arm's
/// hand link, or the free gripper's palm); kPad: a finger.
enum class BodyKind : int32_t { kTable = 0, kFloor = 1, kPeg = 2, kRing = 3, kPad = 4, kPalm = 5, kArm = 6 };
const char* body_kind_name(BodyKind k) noexcept;

/// One MuJoCo contact: the two bodies (kind and index: the peg's or ring's board index, pad 0 left
/// and 1 right), the depth of penetration and the contact force (mj_contactForce).
struct Contact {
  BodyKind kind1 = BodyKind::kTable;
  int index1 = 0;
  BodyKind kind2 = BodyKind::kTable;
  int index2 = 0;
  double depth_m = 0.0;           ///< > 0 when the geoms overlap
  double normal_force_n = 0.0;
  double friction_force_n = 0.0;  ///< magnitude of the tangential part
};

/// The arm as the physics state has it (a world built with an arm).
struct ArmState {
  double time_s = 0.0;
  ArmJoints q = ArmJoints::Zero();   ///< rad
  ArmJoints dq = ArmJoints::Zero();  ///< rad/s
  /// Base from tool: the model's TCP site (the RobotModel's flange_from_tcp on link 7).
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  double finger_opening = 0.0;  ///< distance between the pads' inner faces, m
  /// The pads stopped short of the commanded opening (more than 1 mm wider, the ramp done, the
  /// fingers still): a real gripper's "is grasped", not a ground-truth "ring held".
  bool grasped = false;
};

/// When a ring counts as at rest: both speeds under their limits, for min_rest_s at least.
struct RestRule {
  double max_linear_speed_m_s = 0.005;  ///< 5 mm/s: a settling ring rocks faster than this
  double max_angular_speed_rad_s = 0.1;
  double min_rest_s = 0.5;
};

/// A push on a ring (a fault: someone moves it): a horizontal spring-damper force on its centre
/// toward a target point, bounded, for a while; the solver resolves what it meets.
struct Push {
  double stiffness_n_per_m = 100.0;   ///< 0.6 mm short of the target against the table's friction (10 g ring)
  double damping_n_s_per_m = 2.0;     ///< about critical for a 10 g ring at that stiffness
  double max_force_n = 0.5;           ///< a fingertip's nudge
  double duration_s = 1.0;            ///< then the force is gone
};

class SimWorld {
 public:
  /// Builds and compiles the world. Throws SimError with a clear message on a bad board, bad
  /// settings or a model MuJoCo refuses.
  /// The world with the free-floating gripper (x, y, z, yaw servos).
  SimWorld(const scene::Board& board, const PhysicsSettings& settings = {}, const HandStart& hand = {},
           const RestRule& rest = {});
  /// The world with the arm built from `robot` (its links, joints and collision shapes; its two
  /// fingers are the pads), starting at `start` and holding it.
  SimWorld(const scene::Board& board, const robot::RobotModel& robot, const ArmStart& start = {},
           const PhysicsSettings& settings = {}, const RestRule& rest = {});
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// Back to the state just after construction (also after a physics error).
  void reset();

  /// Where the hand should go. The commanded pose moves toward it along a straight line at
  /// hand.max_speed_m_s and hand.max_yaw_rate_rad_s; the servos track the commanded pose.
  Status set_hand_target(const HandPose& target);
  /// The arm's joint targets: positions (within the hard limits) and, optionally, velocities
  /// (within the joint's max_velocity; none: zero). The servos track the position and the
  /// velocity is fed forward; both are held until the next call (call once per physics step for a
  /// trajectory). Refused (kBadSize, kNonFiniteCommand, kOutOfRange, kWrongWorld; the previous
  /// targets kept, command_error() says what) when wrong.
  Status set_joint_targets(std::span<const double> q, std::span<const double> dq = {});
  Status set_joint_targets(const ArmJoints& q, const ArmJoints& dq) {
    return set_joint_targets(std::span<const double>(q.data(), robot::kJoints), std::span<const double>(dq.data(), robot::kJoints));
  }
  /// The pads' opening to reach, in [0, finger.max_opening_m], ramped at finger.speed_m_s.
  Status set_finger_opening(double opening_m);
  /// The grip's force limit per pad, in [0, 70] N (a physical fault: the force falling).
  Status set_grip_force_limit(double force_n);

  /// Advances by `duration_s`, a positive whole number of physics steps (within 1e-9 of one).
  Status step(double duration_s);

  /// Pushes ring `index` toward `target` (its x and y; z is left to the solver) as `push` says,
  /// from the next step on; a later push replaces it. kOutOfRange for a bad index, kNonFiniteCommand
  /// for a non-finite target or push.
  Status push_ring(int index, const Eigen::Vector3d& target, const Push& push = {});
  bool pushing() const noexcept;

  WorldState state() const;
  std::vector<Contact> contacts() const;
  // Without allocating (the loop's per-tick reads):
  std::size_t ring_count() const noexcept;
  RingState ring(std::size_t index) const noexcept;  ///< as state().rings[index]
  int contact_count() const noexcept;
  /// The most contacts and constraint rows any step has used so far (MuJoCo's maxuse_con and
  /// maxuse_efc), against size.nconmax and size.njmax: how close a run came to a full list.
  int max_contacts_used() const noexcept;
  int max_rows_used() const noexcept;
  /// As contacts()[index]; with_force false leaves the forces 0 (mj_contactForce not called).
  Contact contact(int index, bool with_force = true) const noexcept;
  /// The ring both pads touch now, -1 when none (ground truth of the grasp).
  int ring_between_pads() const noexcept;
  /// Measured. With the arm: the TCP's position and the yaw of its x axis about +z.
  HandPose hand_pose() const;
  double finger_opening() const;    ///< measured: distance between the pads' inner faces
  bool has_arm() const noexcept;
  /// The arm's measured state from the physics state (zeros and identity without an arm).
  ArmState arm_state() const;
  /// The same as the robot side reads it (time in whole ns of physics steps, tool pose, width).
  core::RobotState robot_state() const;

  int64_t steps() const noexcept { return steps_; }
  double time_s() const noexcept;
  std::span<const double> qpos() const noexcept;
  std::span<const double> qvel() const noexcept;
  const std::string& mjcf() const noexcept { return mjcf_; }
  const std::string& last_error() const noexcept { return last_error_; }
  /// Why the last refused command was refused ("set_joint_targets: 6 positions, the arm has 7").
  const std::string& command_error() const noexcept { return command_error_; }
  const PhysicsSettings& settings() const noexcept { return settings_; }
  const scene::Board& board() const noexcept { return board_; }
  /// MuJoCo's model and data, for benchmarks and tests; not for changing the world behind its back.
  const mjModel_* model() const noexcept;
  const mjData_* data() const noexcept;

 private:
  struct Impl;
  void load();
  void one_step();
  void restart();

  scene::Board board_;
  PhysicsSettings settings_;
  HandStart hand_start_;
  RestRule rest_;
  std::string mjcf_;
  std::unique_ptr<Impl> impl_;
  int64_t steps_ = 0;
  bool failed_ = false;
  std::string last_error_;
  std::string command_error_;
};

}  // namespace surgauto::sim
