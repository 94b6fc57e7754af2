#pragma once
// The arm as loaded from a URDF (urdfdom): the 7-joint chain from the base link to the tool
// centre point, joint limits, the finger joints, and the collision shapes of every link.
// Set-up only: loading allocates and throws io::InputError on a bad file.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "surgauto/core/capacity.hpp"

namespace surgauto::robot {

inline constexpr int kJoints = core::kJoints;

struct JointSpec {
  std::string name;
  /// Parent-moving-frame to joint frame at q = 0 (fixed joints before it folded in).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
  double soft_lower = 0, soft_upper = 0;  ///< planning limits (safety_controller, else hard)
  double hard_lower = 0, hard_upper = 0;  ///< URDF <limit>
  double max_velocity = 0;                ///< rad/s
  double max_effort = 0;                  ///< N m, URDF <limit effort> (the actuator's torque limit)
};

enum class ShapeType : int { kCapsule = 0, kBox = 1, kSphere = 2, kCylinder = 3, kMesh = 4 };

/// A collision mesh as read (assimp): triangles in the shape frame, the URDF scale applied.
struct MeshData {
  std::string file;  ///< resolved path
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  Eigen::Vector3d lower = Eigen::Vector3d::Zero(), upper = Eigen::Vector3d::Zero();  ///< bounding box
  bool convex = false;  ///< every vertex on one side of every triangle's plane (within 1e-7 of its size)
  /// An enclosing capsule: segment capsule_a - capsule_b (along the bounding box's longest side),
  /// every vertex within capsule_radius of it (so the hull of the vertices too).
  Eigen::Vector3d capsule_a = Eigen::Vector3d::Zero(), capsule_b = Eigen::Vector3d::Zero();
  double capsule_radius = 0;
};

/// One collision shape. Its pose in the base frame is
///   frame(moving_frame) * frame_from_slide * Trans(slide_axis * finger_position) * slide_from_shape
/// where moving_frame is 0 (base) .. 7 (after joint 7); slide_axis is zero except on fingers.
/// Capsules and cylinders lie along the shape's z axis.
struct CollisionShape {
  std::string link;   ///< URDF link name
  std::string name;   ///< URDF collision name (of the cylinder for a merged capsule)
  ShapeType type = ShapeType::kCapsule;
  int moving_frame = 0;
  Eigen::Isometry3d frame_from_slide = Eigen::Isometry3d::Identity();
  Eigen::Vector3d slide_axis = Eigen::Vector3d::Zero();
  Eigen::Isometry3d slide_from_shape = Eigen::Isometry3d::Identity();
  double radius = 0;                                    ///< capsule, sphere, cylinder
  double length = 0;                                    ///< capsule: between sphere centres
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< box: full side lengths
  std::shared_ptr<const MeshData> mesh;                ///< mesh: its triangles (shared, read once)
};

struct RobotModel {
  std::string name;
  std::string source;  ///< file the model came from
  std::string base_link, tcp_link;
  std::array<JointSpec, kJoints> joints;
  /// Frame after joint 7 to the tool centre point (fixed joints folded in).
  Eigen::Isometry3d flange_from_tcp = Eigen::Isometry3d::Identity();
  std::vector<std::string> finger_joints;  ///< prismatic joints carried by the hand
  double finger_max = 0.04;                ///< upper limit of one finger, m (width = 2x)
  /// Links whose height never changes: the base link and what is fixed to it, and the links joint
  /// 1 alone moves when its axis is vertical in the base frame (the Panda: link0, link1). Found
  /// from the tree, not by name; the collision world does not check them against the table.
  std::vector<std::string> mounted_links;
  /// The links the finger joints ride on and the fingers (and what is fixed to them; the Panda:
  /// hand, leftfinger, rightfinger): what a held ring touches by design.
  std::vector<std::string> hand_links;
  std::vector<CollisionShape> shapes;
  /// Mesh files named by visual or collision elements, resolved to existing paths.
  std::vector<std::string> meshes;
  /// What loading let pass with a note (a visual mesh that does not resolve: only collision
  /// geometry is used), one line each, "file:line: ...".
  std::vector<std::string> warnings;
};

struct LoadOptions {
  std::string base_link = "panda_link0";
  std::string tcp_link = "panda_hand_tcp";
  /// tcp_link frame to the tool centre point (identity: the link itself is the tool).
  Eigen::Isometry3d tcp_offset = Eigen::Isometry3d::Identity();
  /// Directories searched for package://NAME/... before the URDF's own directory and its
  /// parents: DIR/NAME/... or, when DIR is itself named NAME, DIR/...; then $ROS_PACKAGE_PATH.
  std::vector<std::string> package_paths;
};

/// Loads and checks a URDF: it must parse, hold a chain of exactly 7 revolute joints (with
/// limits) from base_link to tcp_link, and every cylinder must be flanked by two spheres of the
/// same radius at its ends (a capsule triple). Collision meshes (STL, DAE, OBJ, whatever assimp
/// reads) are read with their <mesh scale>; paths are relative to the URDF's directory, absolute,
/// file:// or package:// (LoadOptions::package_paths). A collision mesh that does not resolve or
/// does not read is an error naming the URDF line; a visual mesh that does not resolve is a
/// warning (RobotModel::warnings). Throws io::InputError.
RobotModel load_robot_model(const std::string& path, const LoadOptions& options = {});

/// Same from text; `name` is used in messages, `base_dir` resolves relative mesh paths.
RobotModel parse_robot_model(const std::string& xml, const std::string& name,
                             const std::string& base_dir, const LoadOptions& options = {});

/// A pair of link names excluded from self-collision checks.
struct LinkPair {
  std::string a, b;
};

/// Reads a skip list: one pair of link names a line, '#' comments. Throws io::InputError
/// (file:line) on a malformed line or, when `model` is given, an unknown link name.
std::vector<LinkPair> load_skip_list(const std::string& path, const RobotModel* model = nullptr);
/// Same from text (`name` is used in messages).
std::vector<LinkPair> parse_skip_list(const std::string& text, const std::string& name, const RobotModel* model = nullptr);

/// Reads a mesh file with assimp into triangles, every vertex scaled by `scale` (per axis). COLLADA
/// files keep their unit but not their up axis (as ROS tools show them). Throws io::InputError
/// naming the mesh file when it does not read, holds no triangle or a non-finite vertex.
MeshData read_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

/// A tool offset from 3 numbers (x, y, z; m) or 7 (x, y, z, qw, qx, qy, qz): false with `why` set
/// when a number is not finite, the count is wrong or the quaternion is not unit (within 1e-6).
bool tcp_offset_from(const std::vector<double>& values, Eigen::Isometry3d& out, std::string& why);

/// The fixture directory compiled in (SURGAUTO_FIXTURES_DIR) or the SURGAUTO_FIXTURES_DIR
/// environment variable when set.
std::string default_fixtures_dir();
/// <fixtures>/robots/panda/panda.urdf and self_collision_skip.txt.
std::string default_urdf_path();
std::string default_skip_list_path();

}  // namespace surgauto::robot
