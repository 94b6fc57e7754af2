#pragma once
// What a live run adds to its MCAP file beyond the session (docs/viewing.md): the world the
// session does not hold. The session is the core's inputs (the measured tool pose, the percepts);
// the robot's links, the rings' true poses and the images perception read exist only in the run.
// Plain data (Eigen and the standard library), so that the export does not need the robot, camera
// or physics adapters: SimLoop fills it (RunOptions::world_trace), export_session_mcap reads it.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace surgauto::harness {

struct WorldTrace {
  /// One collision shape of the robot, as the physics world has it (robot::CollisionShape).
  struct Shape {
    enum class Kind { kBox, kSphere, kCylinder, kCapsule, kMesh };
    std::string name;  ///< "<link>/<collision name>", also its /tf frame
    Kind kind = Kind::kBox;
    Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< box: full side lengths
    double radius = 0, length = 0;  ///< sphere, cylinder (length: its height), capsule (between sphere centres)
    std::vector<Eigen::Vector3d> triangles;  ///< mesh: 3 points per triangle, shape frame
  };
  struct Peg {
    int32_t colour = -1;
    Eigen::Vector3d base = Eigen::Vector3d::Zero();
    double radius = 0, height = 0;
  };
  struct Ring {
    int32_t colour = -1;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
    double major = 0, minor = 0;
  };
  /// The world every sample_period_ns of simulated time (and at 0): each shape's pose in the base
  /// frame from the measured joints and fingers, each ring as physics has it.
  struct Sample {
    int64_t time_ns = 0;
    std::vector<Eigen::Isometry3d> shape_poses;  ///< one per shape
    std::vector<Ring> rings;
  };
  /// A frame perception read in full: every stride-th pixel, as perception read them (the images
  /// are width x height = the camera's size / stride).
  struct Image {
    int64_t time_ns = 0;
    int32_t width = 0, height = 0;
    std::vector<uint8_t> jpeg;        ///< the colour image, JPEG
    std::vector<uint16_t> depth_mm;   ///< depth along the camera's z, mm (0: no depth), row-major
  };
  struct Camera {
    int32_t width = 0, height = 0;  ///< of the images (the camera's size / stride)
    double fx = 0, fy = 0, cx = 0, cy = 0;  ///< of the images
    Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();  ///< x right, y down, z forward
  };

  std::vector<Shape> shapes;
  std::vector<Peg> pegs;
  Eigen::Vector3d table_centre = Eigen::Vector3d::Zero(), table_half = Eigen::Vector3d::Zero();
  Camera camera;
  int64_t sample_period_ns = 20'000'000;
  std::vector<Sample> samples;
  std::vector<Image> images;
};

}  // namespace surgauto::harness
