// Collision meshes read with assimp (robot_model.hpp: read_mesh), and tool offsets from numbers.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"
#include "surgauto/robot/robot_model.hpp"

namespace surgauto::robot {
namespace {

Eigen::Matrix4d to_eigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d t;
  t << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3, m.d4;
  return t;
}

// Every triangle of the node tree, in the file's frame (node transforms applied, root's too: it
// holds the COLLADA unit).
void collect(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& parent, MeshData& out) {
  const Eigen::Matrix4d here = parent * to_eigen(node.mTransformation);
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    const int first = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      const Eigen::Vector4d w = here * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
      out.vertices.emplace_back(w.head<3>());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      out.triangles.push_back({first + static_cast<int>(face.mIndices[0]), first + static_cast<int>(face.mIndices[1]),
                               first + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collect(scene, *node.mChildren[c], here, out);
}

}  // namespace

MeshData read_mesh(const std::string& path, const Eigen::Vector3d& scale) {
  if (!scale.allFinite() || !(scale.cwiseAbs().minCoeff() > 0))
    throw io::InputError(path, 0, 0, "mesh scale must be finite and non-zero on every axis");
  io::check_input_file(path, "cannot read the mesh: no such file");  // assimp would read a device or FIFO without end
  Assimp::Importer importer;
  // ROS tools (rviz, MoveIt) show a COLLADA file as authored, not turned to its up axis.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw io::InputError(path, 0, 0, std::string("cannot read the mesh: ") + importer.GetErrorString());
  MeshData out;
  out.file = path;
  collect(*scene, *scene->mRootNode, Eigen::Matrix4d::Identity(), out);
  if (out.triangles.empty()) throw io::InputError(path, 0, 0, "the mesh holds no triangle");
  {  // only the vertices of triangles (a hull of the vertices must not grow by stray points), each
     // position once (STL repeats a vertex in every triangle: shared edges make the mesh watertight)
    std::map<std::array<double, 3>, int> seen;
    std::vector<Eigen::Vector3d> kept;
    for (auto& t : out.triangles)
      for (int& i : t) {
        const Eigen::Vector3d& v = out.vertices[static_cast<std::size_t>(i)];
        const auto [it, added] = seen.try_emplace({v.x(), v.y(), v.z()}, static_cast<int>(kept.size()));
        if (added) kept.push_back(v);
        i = it->second;
      }
    out.vertices = std::move(kept);
    // Triangles that lost an area to the merge carry nothing.
    out.triangles.erase(std::remove_if(out.triangles.begin(), out.triangles.end(),
                                       [](const std::array<int, 3>& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; }),
                        out.triangles.end());
  }
  for (Eigen::Vector3d& v : out.vertices) {
    v = v.cwiseProduct(scale);
    if (!v.allFinite()) throw io::InputError(path, 0, 0, "the mesh has a non-finite vertex");
  }
  // A negative scale mirrors the mesh: keep the triangles facing outwards.
  if (scale.x() * scale.y() * scale.z() < 0)
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  out.lower = out.upper = out.vertices[0];
  for (const Eigen::Vector3d& v : out.vertices) {
    out.lower = out.lower.cwiseMin(v);
    out.upper = out.upper.cwiseMax(v);
  }
  // The enclosing capsule: along the box's longest side through its centre, the segment shortened
  // at both ends by s; of nine s from 0 to the smaller half side across, the smallest volume.
  {
    int k = 0;
    const Eigen::Vector3d half = 0.5 * (out.upper - out.lower), centre = 0.5 * (out.upper + out.lower);
    half.maxCoeff(&k);
    double across = std::numeric_limits<double>::infinity();
    for (int i = 0; i < 3; ++i)
      if (i != k) across = std::min(across, half[i]);
    double best = std::numeric_limits<double>::infinity();
    for (int step = 0; step <= 8; ++step) {
      const double s = std::min(across, half[k]) * step / 8.0;
      Eigen::Vector3d a = centre, b = centre;
      a[k] -= half[k] - s;
      b[k] += half[k] - s;
      const Eigen::Vector3d d = b - a;
      double radius = 0;
      for (const Eigen::Vector3d& v : out.vertices) {
        const double t = d.squaredNorm() > 0 ? std::clamp((v - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
        radius = std::max(radius, (v - (a + t * d)).norm());
      }
      const double volume = radius * radius * (d.norm() + 4.0 / 3.0 * radius);
      if (volume < best) {
        best = volume;
        out.capsule_a = a;
        out.capsule_b = b;
        out.capsule_radius = radius;
      }
    }
  }
  // Convex: every vertex on one side of every triangle's plane (within a rounding tolerance).
  const double tol = 1e-7 * (out.upper - out.lower).norm() + 1e-12;
  out.convex = true;
  for (std::size_t f = 0; f < out.triangles.size() && out.convex; ++f) {
    const auto& t = out.triangles[f];
    const Eigen::Vector3d& a = out.vertices[static_cast<std::size_t>(t[0])];
    Eigen::Vector3d n = (out.vertices[static_cast<std::size_t>(t[1])] - a).cross(out.vertices[static_cast<std::size_t>(t[2])] - a);
    if (!(n.norm() > 0)) continue;
    n.normalize();
    double lo = 0, hi = 0;
    for (const Eigen::Vector3d& v : out.vertices) {
      const double s = n.dot(v - a);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
    out.convex = lo >= -tol || hi <= tol;
  }
  return out;
}

bool tcp_offset_from(const std::vector<double>& v, Eigen::Isometry3d& out, std::string& why) {
  if (v.size() != 3 && v.size() != 7) {
    why = "expected x,y,z or x,y,z,qw,qx,qy,qz (3 or 7 numbers), got " + std::to_string(v.size());
    return false;
  }
  for (double x : v)
    if (!std::isfinite(x)) {
      why = "every number must be finite";
      return false;
    }
  out.setIdentity();
  out.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  if (v.size() == 7) {
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    if (!(std::abs(q.norm() - 1.0) <= 1e-6)) {
      why = "the quaternion qw,qx,qy,qz must be unit (its norm is " + std::to_string(q.norm()) + ")";
      return false;
    }
    out.linear() = q.normalized().toRotationMatrix();
  }
  return true;
}

}  // namespace surgauto::robot
