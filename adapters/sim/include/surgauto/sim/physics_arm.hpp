#pragma once
// The physics world as the world side of a plant (robot::PlantArm): the arm is a dynamic body in
// SimWorld, its servos tracking a joint reference that moves toward the robot side's joint target
// within the arm's velocity and acceleration limits (robot::JointReference); the fingers close by a force-limited servo; the rings are free bodies that only
// physics moves. What the robot side reads (state(), q()) is measured from the physics state.
// Faults are physical: a drop is the grip's force falling to zero for a while, a moved ring is a
// push that the solver resolves.
// The physics steps at its own timestep; a tick advances it until it has reached the tick's time.
// A step longer than the tick (2 ms physics under a 1 kHz controller) ends up to one step past the
// tick, and what the robot side reads is interpolated between the two steps' states at the tick's
// time (the rings' poses too), so that the measured state is new at every tick. command() and step() do not
// allocate and never throw; a physics error stops the arm (RobotStatus::kFault, fault_text()).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "surgauto/robot/plant_arm.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/joint_reference.hpp"
#include "surgauto/sim/sim_world.hpp"

namespace surgauto::sim {

struct PhysicsArmOptions {
  PhysicsSettings physics{};
  RestRule rest{};
  /// The joint reference's limits (with their margins).
  robot::ArmOptions reference{};
  /// A drop: the grip's force falls to zero this long, then comes back (the fingers close on).
  double drop_force_off_s = 0.3;
  /// A moved ring: the push's settings (its duration, force and stiffness).
  Push push{};
  /// The ring between the fingers stays "held" this long after both pads last touched it
  /// (contacts flicker while the grip settles).
  double held_hold_s = 0.05;
};

class PhysicsArm final : public robot::PlantArm {
 public:
  /// Builds the world from `board` and `model`, the arm at rest at q_start, the fingers open.
  /// Throws SimError with the reason when the world cannot be built.
  PhysicsArm(const robot::RobotModel& model, const robot::Kinematics& kinematics, const scene::Board& board,
             const robot::Joints& q_start, const PhysicsArmOptions& options = {});

  const core::RobotState& state() const noexcept override { return state_; }
  robot::RobotStatus command(const core::RobotCommand& command) noexcept override;
  robot::RobotStatus step(int64_t period_ns) noexcept override;
  const robot::Joints& q() const noexcept override { return q_; }
  const std::vector<scene::Ring>& rings() const noexcept override { return rings_; }
  int held_ring() const noexcept override { return held_; }
  const Eigen::Isometry3d& tcp_from_held_ring() const noexcept override { return tcp_from_ring_; }
  /// The physics verdict: its hole around its goal peg's axis (hole_around_peg_axis) and at rest
  /// for RestRule::min_rest_s.
  bool ring_on_its_peg(int index) const noexcept override;
  bool ring_on_peg(int index, const scene::Peg& peg) const noexcept override;
  void drop_ring() noexcept override;
  bool move_ring(int index, const Eigen::Vector3d& centre) noexcept override;
  const char* world_name() const noexcept override { return "physics"; }

  const SimWorld& world() const noexcept { return *world_; }
  /// Why the arm stopped (a physics error), empty while it runs.
  const std::string& fault_text() const noexcept { return fault_; }
  int64_t physics_steps() const noexcept { return world_->steps(); }

 private:
  void publish() noexcept;
  void update_held() noexcept;
  void keep_before_step() noexcept;
  /// The measured state and the rings' poses of the physics state now (the last step's).
  void read_world(core::RobotState& state, std::vector<scene::Ring>& rings) const noexcept;

  const robot::Kinematics& kin_;
  PhysicsArmOptions options_;
  scene::Board board_;
  std::unique_ptr<SimWorld> world_;
  std::unique_ptr<robot::JointReference> reference_;  // what the servos track
  std::vector<scene::Ring> rings_;
  std::vector<int> goal_slot_;  // each ring's goal peg's slot
  robot::Joints q_ = robot::Joints::Zero();
  int64_t step_ns_ = 0, physics_ns_ = 0, time_ns_ = 0;  // physics_ns_ >= time_ns_ after a tick
  int64_t grip_off_steps_ = 0, held_lost_steps_ = 0, held_hold_steps_ = 0;
  int held_ = -1;
  Eigen::Isometry3d tcp_from_ring_ = Eigen::Isometry3d::Identity();
  core::RobotState state_{};
  core::RobotState before_{};             // the state before the step that passed the tick
  std::vector<scene::Ring> rings_before_; // and the rings' poses then
  std::string fault_;
};

/// The factory SimPlant takes (robot::PlantArmFactory) for a physics world of `model`.
robot::PlantArmFactory physics_world(const robot::RobotModel& model, const PhysicsArmOptions& options = {});

}  // namespace surgauto::sim
