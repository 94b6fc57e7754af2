#pragma once
// The one simulated plant behind every loop (surgauto run, montecarlo, both examples): what a real
// Panda with its own Cartesian controller would be. A full tool-pose set-point in, collision-free
// IK near the current configuration to joint targets, the world side (a PlantArm: the physics
// world's sim::PhysicsArm) stepped by the real elapsed time of each
// tick; the held ring enlarges the IK's collision set. Plus the simulator's ground truth (rings, the held ring, the threaded verdict)
// and fault injection (a ring dropped or moved).
//
// Two ways to drive it:
//  - command(): IK on the calling thread whenever the set-point changed (the simulation loop);
//  - ik_job() / solve() / command_joints(): IK on another thread, as a real controller would keep
//    its 1 kHz loop free of it (the libfranka-shaped example): the loop thread makes a job from
//    the set-point, the IK thread alone solves it (and alone touches the collision world), the
//    loop thread commands the answer's joints.
// command(), command_joints() and step() do not allocate after set-up and never throw.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "surgauto/core/pose.hpp"
#include "surgauto/core/robot_state.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/joint_planner.hpp"
#include "surgauto/robot/plant_arm.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/joint_reference.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::robot {

struct PlantOptions {
  IkOptions ik{};
  uint64_t ik_seed = 1;  ///< the IK's sampling generator starts from this (the same seed, the same run)
  /// rad: an IK answer whose straight joint segment from the current configuration is not
  /// checked free is taken only when no joint moves more than this (a jump to another IK branch
  /// would sweep the arm through the scene).
  double max_joint_jump = 0.6;
  /// Where the IK's answer is reached but the straight joint move to it is blocked (or it is a far
  /// jump to another branch), the robot's own planner finds a joint path around the obstacles
  /// (JointPlanner: OMPL RRT-Connect, certified segments, bounded, seeded) and the arm follows it
  /// before it takes new set-points again; without a path the set-point counts as not followed.
  bool plan_blocked_moves = true;
  PlannerOptions planner{};
  double path_step = 0.01;    ///< rad: a planned segment is followed through targets this far apart (the arm, each joint rate-limited on its own, strays from the straight segment by a fraction of this)
  double path_arrive = 0.01;  ///< rad: ... each reached within this before the next
  /// rad: an answer this far from the arm (checked free on the straight segment from where the arm
  /// is) is followed like a planned path, through targets path_step apart, new set-points waiting
  /// until the arm is there: chasing far answers that change every tick, the arm swept through
  /// configurations no check had seen (a 4.8 rad jump, then the hand against a peg).
  double follow_above = 0.25;
};

/// What command() made of a set-point.
struct IkOutcome {
  bool changed = false;  ///< the set-point differed from the last one (IK ran)
  bool solved = true;    ///< the joint target follows the set-point (false: the last target kept)
  IkStatus status = IkStatus::kSolved;  ///< of the last IK call
};

class SimPlant {
 public:
  /// A robot model with its self-collision skip list on `board`, at rest at `start` (tool down).
  /// `world` makes the world side once the start configuration is found (sim::physics_world);
  /// throws io::InputError when it is empty or no collision-free start configuration exists.
  SimPlant(const RobotModel& model, const std::vector<LinkPair>& skip, const scene::Board& board,
           const Eigen::Vector3d& start, PlantOptions options, const PlantArmFactory& world);
  ~SimPlant();
  SimPlant(const SimPlant&) = delete;
  SimPlant& operator=(const SimPlant&) = delete;

  /// The measured state (joints, TCP pose, gripper).
  const core::RobotState& state() const noexcept { return arm_->state(); }
  const Joints& q() const noexcept { return arm_->q(); }
  const Joints& start_q() const noexcept { return q_start_; }

  /// The robot's Cartesian controller: the set-point to joint targets (IK when it changed), and
  /// the gripper command on its event (core::ControllerOutput::gripper_event).
  IkOutcome command(const core::Pose& setpoint, core::GripperAction gripper_event, double width) noexcept;
  /// Advances the arm and gripper by period_ns of simulated time.
  void step(int64_t period_ns) noexcept;

  // --- IK on another thread ------------------------------------------------------------------
  struct IkJob {
    int64_t seq = 0;
    core::Pose setpoint{};
    Joints q_current = Joints::Zero();
    double finger = 0.04;
    int held = -1;  ///< ring held (the IK's collision set grows by it)
    Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
    double ring_major = 0.0, ring_minor = 0.0;
  };
  struct IkAnswer {
    int64_t seq = -1;  ///< the job answered, -1: none yet
    bool solved = false;
    Joints q = Joints::Zero();
  };
  /// Call once before the loop when IK runs on another thread (step() then leaves the collision
  /// world to solve()).
  void enable_async_ik() noexcept { async_ik_ = true; }
  void ik_job(const core::Pose& setpoint, int64_t seq, IkJob& job) const noexcept;
  void solve(const IkJob& job, IkAnswer& answer) noexcept;
  void command_joints(const Joints& q_target, core::GripperAction gripper_event, double width) noexcept;

  // --- ground truth and faults ---------------------------------------------------------------
  const std::vector<scene::Ring>& rings() const noexcept { return arm_->rings(); }
  int held_ring() const noexcept { return arm_->held_ring(); }
  /// Rings threaded on their own pegs (scene::ring_on_its_peg), the held ring excluded.
  int rings_on_pegs() const noexcept;
  bool ring_placed(int index) const noexcept;
  /// The held ring slips out of the gripper (falls).
  void drop_ring() noexcept { arm_->drop_ring(); }
  /// A ring on the table is moved to a new centre (someone pushed it); false for the held one.
  bool move_ring(int index, const Eigen::Vector3d& centre) noexcept { return arm_->move_ring(index, centre); }
  /// A fault of the robot side's calibration: every set-point is offset by `offset` (base frame, m)
  /// until cleared with zero, and the robot reports its tool where it believes it is
  /// (reported_state()). The fingers then close where the core did not aim (a missed grasp).
  void set_tool_offset(const Eigen::Vector3d& offset) noexcept { tool_offset_ = offset; }
  /// What the robot reports: state() with the tool where its calibration believes it is (the set-point
  /// the core sent, not the offset one the arm went to). The core is given this.
  core::RobotState reported_state() const noexcept {
    core::RobotState s = arm_->state();
    s.tcp_position -= tool_offset_;
    return s;
  }

  const scene::Board& board() const noexcept { return board_; }
  const RobotModel& model() const noexcept { return model_; }
  /// The collision world the IK uses (board, and the held ring while one is held).
  const CollisionWorld& world() const noexcept { return *world_; }
  /// The world side (the physics world's arm).
  const PlantArm& arm() const noexcept { return *arm_; }
  PlantArm& arm() noexcept { return *arm_; }
  int ik_failures() const noexcept { return ik_failures_; }
  int64_t ik_calls() const noexcept { return ik_calls_; }
  /// IK calls whose answer reached the pose only in collision (IkStatus::kObstructed).
  int64_t ik_obstructed() const noexcept { return ik_obstructed_; }
  /// IK calls whose warm start did not land (sampled starts were needed).
  int64_t ik_sampled() const noexcept { return ik_sampled_; }
  /// Consecutive set-points the IK could not follow (0 after a solved one).
  int64_t ik_failure_run() const noexcept { return ik_fail_run_; }
  /// Joint paths planned around obstacles, and whether one is being followed now.
  int plans() const noexcept { return plans_; }
  bool following_path() const noexcept { return path_next_ < path_.size(); }
  /// What was in the way at the last set-point the IK could not follow ("panda_hand against peg_red").
  const std::string& obstruction() const noexcept { return obstruction_; }

 private:
  void sync_held_ring() noexcept;
  /// hint: the answer the arm is heading for (its previous target), nullptr for none.
  void add_to_path(const Joints& a, const Joints& b) noexcept;  ///< appends a..b in path_step targets
  IkResult solve_pose(const core::Pose& setpoint, const Joints& q_current, double finger,
                      const Joints* hint = nullptr) noexcept;
  bool acceptable(const IkResult& r, const Joints& q_current) const noexcept;

  scene::Board board_;
  RobotModel model_;
  PlantOptions options_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<IkSolver> ik_;
  std::unique_ptr<JointPlanner> planner_;
  std::unique_ptr<PlantArm> arm_;
  Eigen::Vector3d tool_offset_ = Eigen::Vector3d::Zero();
  std::vector<Joints> path_;  ///< the planned path being followed (densified)
  std::size_t path_next_ = 0;
  int plans_ = 0;
  bool plan_around(const Joints& to) noexcept;
  RngState rng_;
  Joints q_target_ = Joints::Zero(), q_start_ = Joints::Zero();
  core::Pose last_setpoint_{};
  bool have_setpoint_ = false;
  int held_before_ = -1;
  /// m: a ring taken nearer than this to a peg (or the table) already touches it: that pair is left
  /// out of the IK's checks until the arm has the ring kRingTouchClear away (CollisionWorld::
  /// allow_ring_touches). A ring lying against a peg, grasped, put the held ring against the peg at
  /// once, and every IK answer was refused while the fingers closed: the task stopped (physics
  /// Monte Carlo, seed 24122031 episode 218; the FLS board, seed 24122027 episodes 66 and 98).
  static constexpr double kRingTouch = 0.002;
  static constexpr double kRingTouchClear = 0.005;
  bool async_ik_ = false;
  int ik_failures_ = 0;
  int64_t ik_calls_ = 0, ik_fail_run_ = 0, ik_sampled_ = 0, ik_obstructed_ = 0;
  std::string obstruction_;
};

}  // namespace surgauto::robot
