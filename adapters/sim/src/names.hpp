#pragma once
// The names the builder gives MJCF elements and the world looks up (private to adapters/sim).
#include <charconv>
#include <string>

namespace surgauto::sim {

/// The shortest decimal text that reads back as v (std::to_chars): MJCF numbers and settings lines.
inline std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline constexpr const char* kFloorGeom = "floor";
inline constexpr const char* kTableGeom = "table";
inline constexpr const char* kPalmGeom = "palm";
inline constexpr const char* kHandBody = "hand";
/// x, y, z slides then the yaw hinge: their order is the hand's qpos order.
inline constexpr const char* kHandJoints[4] = {"hand_x", "hand_y", "hand_z", "hand_yaw"};
inline constexpr const char* kFingerBodies[2] = {"finger_left", "finger_right"};
inline constexpr const char* kFingerJoints[2] = {"finger_left", "finger_right"};
inline constexpr const char* kPadGeoms[2] = {"pad_left", "pad_right"};

inline constexpr const char* kTcpSite = "tcp";
/// Arm bodies: arm_link1 .. arm_link7 (moving frame i); geoms arm<k> (the RobotModel's shape k).
inline std::string arm_body_name(int i) { return "arm_link" + std::to_string(i); }
inline std::string arm_geom_name(int k) { return "arm" + std::to_string(k); }
inline std::string arm_mesh_name(int k) { return "arm_mesh" + std::to_string(k); }

inline std::string peg_geom_name(int i) { return "peg" + std::to_string(i); }
inline std::string ring_body_name(int i) { return "ring" + std::to_string(i); }

}  // namespace surgauto::sim
