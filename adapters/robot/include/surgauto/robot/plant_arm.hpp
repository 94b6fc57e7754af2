#pragma once
// The world side of a simulated plant: the arm and gripper as the robot side drives them (joint
// targets and gripper events in, the measured state out) together with the rings they meet. The
// physics world (sim::PhysicsArm, MuJoCo) implements it; SimPlant, the robot side (IK, planner),
// drives it, and a test may drive a world of its own.
// Every call is real-time safe: no allocation, no I/O, no throw.
#include <functional>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_interface.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::robot {

class PlantArm : public RobotInterface {
 public:
  /// The joints as measured.
  virtual const Joints& q() const noexcept = 0;
  /// The rings with their current poses (ground truth, for the camera simulation and the verdict).
  virtual const std::vector<scene::Ring>& rings() const noexcept = 0;
  /// Index of the ring between the fingers, -1 when none (ground truth, not a sensor).
  virtual int held_ring() const noexcept = 0;
  /// Pose of the held ring in the tool frame (valid while held_ring() >= 0).
  virtual const Eigen::Isometry3d& tcp_from_held_ring() const noexcept = 0;
  /// Ring `index` is threaded on `peg` (the world's own judgement; the held ring is on no peg).
  virtual bool ring_on_peg(int index, const scene::Peg& peg) const noexcept = 0;
  /// ... on its goal peg.
  virtual bool ring_on_its_peg(int index) const noexcept = 0;
  /// Fault: the held ring is let go during the carry (the grip opens or its force falls).
  virtual void drop_ring() noexcept = 0;
  /// Fault: a ring lying on the table is moved toward a new centre (someone pushes it). False (and
  /// nothing moves) for the held ring, an index out of range or a non-finite centre.
  virtual bool move_ring(int index, const Eigen::Vector3d& centre) noexcept = 0;
  /// The world's name for reports ("physics").
  virtual const char* world_name() const noexcept = 0;
};

/// Makes the world side of a plant once its robot side has found the start configuration.
using PlantArmFactory =
    std::function<std::unique_ptr<PlantArm>(const Kinematics& kinematics, const scene::Board& board, const Joints& q_start)>;

}  // namespace surgauto::robot
