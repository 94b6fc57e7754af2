#pragma once
// A kinematic simulation of the Panda and its gripper, stepped by the real elapsed time of each
// control tick (integer nanoseconds; integrated in equal sub-steps of at most 1 ms).
// Joints follow the commanded targets within the velocity and acceleration limits; the gripper
// opens and closes at a finite finger speed; a ring whose tube lies across the gap between the
// fingers (tool y within grasp_max_misalignment of the ring's radial direction) when they
// close is held (moves with the hand) until the gripper opens or a fault drops it; a released
// ring falls flat onto the table (around a peg if a peg passes through its hole; a ring whose
// tube would cut a peg slides off it).
// step() and command() are real-time safe: no allocation, no I/O, no throw.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/core/robot_state.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/plant_arm.hpp"
#include "surgauto/robot/robot_interface.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::robot {

struct ArmOptions {
  /// rad/s^2 (panda-and-camera.md), used with a margin: acceleration_scale x these.
  Joints max_acceleration = (Joints() << 16.5, 8.25, 13.75, 13.75, 16.5, 22.0, 22.0).finished();
  double acceleration_scale = 0.8;
  double velocity_scale = 0.9;           ///< fraction of the URDF velocity limits used
  /// rad: a target further than this from the arm is approached on the straight joint segment to
  /// it (every joint's speed in proportion to its error, the slowest setting the pace), as the
  /// robot-side IK certified that segment; nearer targets, each joint on its own.
  double synchronize_above = 0.1;
  double finger_speed = 0.1;             ///< rate of change of the gripper width, m/s
  double max_width = 0.08;               ///< fully open, m
  /// The fingers catch a ring's tube when, as they close to the tube's thickness, the tube lies
  /// between them: its centre circle within grasp_capture of the TCP in the ring's plane (a finger
  /// touching first pushes the ring the rest of the way, so it ends centred between the pads), and
  /// the tube's centre between the fingertips (finger_tip_below the TCP) and finger_pad_above it.
  double grasp_capture = 0.012;
  double finger_tip_below = 0.005;  ///< m: the fingertips below the TCP
  double finger_pad_above = 0.03;   ///< m: the pads reach this far above the TCP
  /// The fingers close along the tool y axis; they catch the tube only when that axis is within
  /// this angle of the ring's radial direction at the grasp point (the tube lies across the
  /// gap, not along it), rad.
  double grasp_max_misalignment = 0.7853981633974483;
};

class SimulatedArm final : public PlantArm {
 public:
  SimulatedArm(const Kinematics& kinematics, const scene::Board& board, const Joints& q_start,
               ArmOptions options = {});

  const core::RobotState& state() const noexcept override { return state_; }
  RobotStatus command(const core::RobotCommand& command) noexcept override;
  RobotStatus step(int64_t period_ns) noexcept override;

  /// Fault injection: the held ring slips out (falls); the fingers keep closing to zero.
  void drop_ring() noexcept override;
  /// Fault injection: a ring lying on the table is moved to a new centre (someone pushed it).
  /// False (and nothing moves) for the held ring or an index out of range.
  bool move_ring(int index, const Eigen::Vector3d& centre) noexcept override;
  /// Index of the held ring in rings(), -1 when none (ground truth, not a sensor).
  int held_ring() const noexcept override { return held_; }
  /// The rings with their current poses (for the camera simulation and checks).
  const std::vector<scene::Ring>& rings() const noexcept override { return rings_; }
  /// Pose of the held ring in the tool frame (valid while held_ring() >= 0).
  const Eigen::Isometry3d& tcp_from_held_ring() const noexcept override { return tcp_from_ring_; }
  const Joints& q() const noexcept override { return q_; }
  /// scene::ring_on_its_peg on the ring as the rules left it (the held ring is on no peg).
  bool ring_on_its_peg(int index) const noexcept override;
  bool ring_on_peg(int index, const scene::Peg& peg) const noexcept override;
  const char* world_name() const noexcept override { return "kinematic"; }

 private:
  void tick(double dt) noexcept;  // one sub-step of dt seconds (<= 1 ms)
  void publish() noexcept;
  void release() noexcept;

  const Kinematics& kin_;
  ArmOptions options_;
  scene::Board board_;
  std::vector<scene::Ring> rings_;
  Joints q_, dq_, target_;
  bool synchronized_ = false;  // the target was far when given: every joint in proportion (tick())
  double width_ = 0.08, width_target_ = 0.08;
  bool closing_ = false, stalled_ = false;
  int held_ = -1;
  Eigen::Isometry3d tcp_from_ring_ = Eigen::Isometry3d::Identity();
  int64_t time_ns_ = 0;
  core::RobotState state_;
};

}  // namespace surgauto::robot
