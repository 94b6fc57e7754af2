#pragma once
// The arm as loaded from a URDF (urdfdom): the 7-joint chain from the base link to the tool
// centre point, joint limits, the finger joints, and the collision shapes of every link.
// Set-up only: loading allocates and throws io::InputError on a bad file.
#include <array>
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
};

enum class ShapeType : int { kCapsule = 0, kBox = 1, kSphere = 2, kCylinder = 3 };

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
  std::vector<CollisionShape> shapes;
  /// Mesh files named by visual or collision elements, resolved to existing paths.
  std::vector<std::string> meshes;
};

struct LoadOptions {
  std::string base_link = "panda_link0";
  std::string tcp_link = "panda_hand_tcp";
};

/// Loads and checks a URDF: it must parse, hold a chain of exactly 7 revolute joints (with
/// limits) from base_link to tcp_link, and every cylinder must be flanked by two spheres of the
/// same radius at its ends (a capsule triple). Mesh paths (relative or package://) are resolved;
/// a missing mesh or a mesh used for collision is an error. Throws io::InputError.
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

/// The fixture directory compiled in (SURGAUTO_FIXTURES_DIR) or the SURGAUTO_FIXTURES_DIR
/// environment variable when set.
std::string default_fixtures_dir();
/// <fixtures>/robots/panda/panda.urdf and self_collision_skip.txt.
std::string default_urdf_path();
std::string default_skip_list_path();

}  // namespace surgauto::robot
