#pragma once
// The physics world as MJCF text, generated from the board: the table, the pegs as static
// cylinders, the rings as free bodies of capsules around the torus, and either the free-floating
// gripper (x, y, z slides and a yaw hinge under position servos) or the arm built from a
// robot::RobotModel, whose two fingers are the pads.
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"
#include "surgauto/sim/physics_settings.hpp"

namespace surgauto::sim {

/// A world that cannot be built or a physics step that MuJoCo refused: the message says which
/// input or setting is wrong, or quotes MuJoCo.
class SimError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Where the free-floating hand starts: its tool centre point (midway between the pads' centres),
/// its yaw about +z (0: the pads close along the base frame's y) and the pads' opening (m).
struct HandStart {
  Eigen::Vector3d position{0.5, 0.0, 0.25};
  double yaw = 0.0;
  double opening = 0.08;
};

/// The arm's joint vector (the same type as robot::Joints).
using ArmJoints = Eigen::Matrix<double, robot::kJoints, 1>;

/// Where the arm starts: its joint positions (within the hard limits) and the pads' opening. The
/// board's frame is the robot's base frame, as everywhere in the project. Default: the Panda's
/// ready pose.
struct ArmStart {
  ArmJoints q = (ArmJoints() << 0.0, -0.785398163397448, 0.0, -2.35619449019234, 0.0, 1.5707963267949,
                 0.785398163397448).finished();
  double opening = 0.08;
};

/// Geometry of the gripper and table that the builder fixes (not physics settings: sizes).
struct Geometry {
  static constexpr double kPadHalfX = 0.01;       ///< pad 2 cm long (along the tube)
  static constexpr double kPadHalfY = 0.005;      ///< 1 cm thick (along the closing axis)
  static constexpr double kPadHalfZ = 0.01;       ///< 2 cm tall
  static constexpr double kPalmHalfX = 0.02;
  static constexpr double kPalmHalfY = 0.055;     ///< covers the pads fully open
  static constexpr double kPalmHalfZ = 0.01;      ///< palm bottom at the pads' top (TCP + 1 cm)
  static constexpr double kTableMargin = 0.05;    ///< table = the board's workspace and every ring and peg on it (x, y) + this margin
  static constexpr double kTableThickness = 0.2;
  static constexpr double kFloorDepth = 0.3;      ///< floor plane this far below the table top
};

/// Moments of inertia of a solid torus of mass m, major radius R, minor radius r (about its
/// symmetry axis, and about a diameter): I_axis = m (R^2 + 3/4 r^2), I_diam = m (R^2/2 + 5/8 r^2).
struct TorusInertia {
  double mass;
  double axial;
  double diametral;
};
TorusInertia torus_inertia(double density, double major_radius, double minor_radius) noexcept;

/// The table box the world is built with (centre and half sizes, base frame): under the board's
/// workspace and everything the board puts on it, plus Geometry::kTableMargin, its top at the
/// board's table height, Geometry::kTableThickness thick.
struct TableBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};
TableBox table_box(const scene::Board& board);

/// What is wrong with the board for a physics world ("rings[1].minor_radius: ..."), or "".
/// Refused: no pegs, a non-finite or non-positive size, minor radius >= major, a zero ring axis,
/// a peg or ring below the table top.
std::string validate_board(const scene::Board& board);

/// The MJCF text of the world. Throws SimError naming the wrong input (board, settings or hand).
std::string world_mjcf(const scene::Board& board, const PhysicsSettings& settings, const HandStart& hand);

/// What is wrong with the robot model for a physics world ("shapes[3] (link1_c0): radius ..."), or
/// "". Needs two fingers (prismatic joints on the hand) that open at least finger.max_opening_m,
/// finite shapes of positive size and meshes of at least 4 vertices.
std::string validate_robot_model(const robot::RobotModel& robot, const PhysicsSettings& settings);

/// The MJCF text of the world with the arm: the robot's links as nested bodies on hinge joints
/// (position servos), its collision shapes as geoms (meshes as their convex hulls), the TCP as a
/// site, and its two fingers as the pads. Arm geoms collide with the world's bodies, not with each
/// other. Throws SimError naming the wrong input.
std::string world_mjcf(const scene::Board& board, const PhysicsSettings& settings, const robot::RobotModel& robot,
                       const ArmStart& start);

}  // namespace surgauto::sim
