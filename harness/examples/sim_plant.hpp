#pragma once
// The simulated robot and camera behind both examples: what a real Panda (with its own Cartesian
// controller) and a real camera driver would be. Not part of the shape a user pastes: on a real
// robot this file is libfranka / the hardware interface plus the camera driver.
//
//   SimPlant  -- the arm: Cartesian set-point and finger heading in, collision-free IK to joint
//                targets (kPose, nearest the current configuration), SimulatedArm at 1 ms ticks.
//   SimCamera -- a frame from a snapshot of the scene: full point-cloud perception every
//                full_perception_every-th frame, colour tracking of the carried ring in between.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/simulated_arm.hpp"

namespace surgauto::examples {

/// What the camera needs to know about the world for one frame (copied, fixed size).
struct SceneSnapshot {
  int64_t tick = -1;  ///< robot time of the snapshot, ms (-1: none yet)
  int ring_count = 0;
  std::array<scene::Ring, core::kMaxRings> rings{};
  core::Vec3 tcp = core::Vec3::Zero();
  double yaw = 0.0;      ///< of the fingers' closing axis
  double opening = 0.0;  ///< gripper width, m
  int32_t track_colour = core::kColourNone;  ///< what the controller asks the camera to track
};

/// The task's fixtures and scenario, loaded once (allocates; call before the loop).
struct TaskSetup {
  harness::LoopSetup loop;
  harness::Scenario scenario;
  core::ControllerConfig config;
};
TaskSetup load_task(const std::string& fixtures_dir, const std::string& scenario_path);

class SimPlant {
 public:
  SimPlant(const harness::Scenario& scenario, const core::Vec3& start);
  ~SimPlant();

  const core::RobotState& state() const noexcept { return arm_->state(); }
  /// The robot's Cartesian controller: set-point (m, base frame, tool z down) and the heading of
  /// the fingers' closing axis, solved to joint targets; the gripper command on change.
  void command(const core::Vec3& setpoint, double yaw, core::GripperAction gripper, double width) noexcept;
  /// IK on another thread (the loop thread only commands joints and steps the arm): call
  /// enable_async_ik() once before the loop; then ik_job() on the loop thread, solve() on the IK
  /// thread (which alone touches the collision world and the IK), command_joints() on the loop.
  struct IkJob {
    int64_t seq = 0;
    core::Vec3 setpoint = core::Vec3::Zero();
    double yaw = 0.0;
    robot::Joints q_current = robot::Joints::Zero();
    double finger = 0.04;
    int held = -1;  ///< ring held (the IK's collision set grows by it)
    Eigen::Isometry3d tcp_from_ring = Eigen::Isometry3d::Identity();
    double ring_major = 0.0, ring_minor = 0.0;
  };
  struct IkAnswer {
    int64_t seq = -1;  ///< the job answered, -1: none yet
    bool solved = false;
    robot::Joints q = robot::Joints::Zero();
  };
  void enable_async_ik() noexcept { async_ik_ = true; }
  void ik_job(const core::Vec3& setpoint, double yaw, int64_t seq, IkJob& job) const noexcept;
  void solve(const IkJob& job, IkAnswer& answer) noexcept;
  void command_joints(const robot::Joints& q_target, core::GripperAction gripper, double width) noexcept;
  const robot::Joints& start_q() const noexcept { return q_start_; }

  /// Advances the simulated arm by period_ms whole milliseconds.
  void step(int64_t period_ms) noexcept;
  void snapshot(SceneSnapshot& s, int64_t tick, int32_t track_colour) const noexcept;
  /// Ground truth: rings lying on their own pegs (the simulator's state, not the core's opinion).
  int rings_on_pegs() const noexcept;
  int ring_count() const noexcept { return static_cast<int>(arm_->rings().size()); }
  int ik_failures() const noexcept { return ik_failures_; }
  int64_t ik_calls() const noexcept { return ik_calls_; }

 private:
  scene::Board board_;
  robot::RobotModel model_;
  std::unique_ptr<robot::CollisionWorld> world_;
  std::unique_ptr<robot::IkSolver> ik_;
  std::unique_ptr<robot::SimulatedArm> arm_;
  robot::RngState rng_;
  robot::Joints q_target_;
  core::Vec3 last_target_ = core::Vec3::Constant(-1e9);
  double last_yaw_ = -1e9;
  core::GripperAction sent_gripper_ = core::GripperAction::kNone;
  int held_before_ = -1;
  bool async_ik_ = false;
  robot::Joints q_start_;
  int ik_failures_ = 0;
  int64_t ik_calls_ = 0;
};

class SimCamera {
 public:
  explicit SimCamera(const harness::Scenario& scenario);
  /// Frame number frame_k rendered from the snapshot and perceived into out; false when the frame
  /// carries nothing new (no full perception due and nothing to track).
  bool frame(const SceneSnapshot& s, int64_t frame_k, core::Percept& out);

 private:
  harness::Scenario scenario_;
  camera::Perceiver perceiver_;
  bool calibrated_ = false;
  core::Percept last_full_;
};

/// Heading of the fingers' closing axis from the tool orientation (the same convention as the
/// controller's yaw: the axis is (-sin yaw, cos yaw, 0)).
double finger_yaw(const Eigen::Quaterniond& q) noexcept;

}  // namespace surgauto::examples
