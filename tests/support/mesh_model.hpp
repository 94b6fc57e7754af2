#pragma once
// Test-time robot descriptions with collision meshes, made from the project's own Panda
// (fixtures/robots/panda/panda.urdf): every capsule triple tessellated into a binary STL file
// (in millimetres, read back with <mesh scale="0.001 0.001 0.001">), the finger boxes as OBJ and
// COLLADA files, and a URDF naming them. Nothing is checked in: the tests write it into the build
// directory and compare it with the primitive model.
//
// Tessellation bound. A capsule's mesh has its vertices on the capsule (a UV sphere per end cap:
// `segments` meridians, `bands` latitude steps from pole to equator; the two equators are the
// cylinder's end circles), so the convex hull H of the vertices lies inside the capsule C, and
// every direction u is within alpha = (pi / (2 bands) + 2 pi / segments) / 2 of a vertex direction
// of the cap u points to. Then h_C(u) - h_H(u) <= r (1 - cos alpha) for the support functions,
// so C lies within delta = r (1 - cos alpha) of H, and for any body X
//   d(C, X) <= d(H, X) <= d(C, X) + delta.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace surgauto::testing {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise seen from outside
};

/// A capsule along z, centred on the origin: sphere centres at +-length/2.
TriangleMesh capsule_mesh(double radius, double length, int segments, int bands);
/// A box centred on the origin with the given full side lengths.
TriangleMesh box_mesh(const Eigen::Vector3d& size);
/// delta above: how far the capsule reaches beyond the hull of capsule_mesh(radius, ...).
double capsule_mesh_error(double radius, int segments, int bands);

/// Binary STL (float32), every vertex multiplied by `factor` (1000: millimetres).
void write_binary_stl(const std::string& path, const TriangleMesh& m, double factor = 1.0);
void write_obj(const std::string& path, const TriangleMesh& m);
/// COLLADA with <unit meter="0.001"> (coordinates in millimetres) and Z_UP.
void write_collada_mm(const std::string& path, const TriangleMesh& m);

struct MeshModelOptions {
  int segments = 48;
  int bands = 12;
  /// franka_ros-like: no panda_hand_tcp link (the hand and the flange panda_link8 are the
  /// links to use), meshes named package://franka_like_description/meshes/collision/...,
  /// visual meshes that do not exist.
  bool franka_like = false;
};

struct MeshModel {
  std::string urdf;          ///< the URDF written
  std::string package_root;  ///< the directory holding the package (for --package-path)
  double max_error = 0;      ///< largest capsule_mesh_error over the meshes, m
  int meshes = 0;            ///< mesh files written
};

/// Writes the URDF and its meshes under `dir` (created; its previous contents removed).
MeshModel write_mesh_model(const std::string& dir, const MeshModelOptions& options = {});

}  // namespace surgauto::testing

namespace surgauto::testing {
/// A directory of its own for this process under `parent` (CTest runs each test of a binary as its
/// own process, in parallel: each writes its models apart), removed when the process ends.
const std::string& process_dir(const std::string& parent);
}  // namespace surgauto::testing
