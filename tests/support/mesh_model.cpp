// Test-time mesh models of the project's Panda (mesh_model.hpp).
#include "mesh_model.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

namespace surgauto::testing {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

std::string attribute(const std::string& line, const std::string& element, const std::string& name) {
  const std::size_t e = line.find("<" + element);
  if (e == std::string::npos) return {};
  const std::size_t a = line.find(" " + name + "=\"", e);
  if (a == std::string::npos) return {};
  const std::size_t from = a + name.size() + 3;
  return line.substr(from, line.find('"', from) - from);
}

std::string origin_of(const std::string& line) {
  const std::size_t a = line.find("<origin");
  if (a == std::string::npos) return {};
  return line.substr(a, line.find("/>", a) + 2 - a);
}

void check(bool ok, const std::string& what) {
  if (!ok) throw std::runtime_error("write_mesh_model: " + what);
}

}  // namespace

TriangleMesh capsule_mesh(double r, double length, int n, int m) {
  TriangleMesh t;
  const double h = 0.5 * length;
  auto ring = [&](double z, double rho) {
    const int first = static_cast<int>(t.vertices.size());
    for (int j = 0; j < n; ++j) {
      const double phi = 2 * kPi * j / n;
      t.vertices.emplace_back(rho * std::cos(phi), rho * std::sin(phi), z);
    }
    return first;
  };
  t.vertices.emplace_back(0, 0, h + r);
  std::vector<int> rings;
  for (int k = 1; k <= m; ++k) {
    const double theta = k * kPi / (2 * m);
    rings.push_back(ring(h + r * std::cos(theta), r * std::sin(theta)));
  }
  for (int k = m; k >= 1; --k) {
    const double theta = k * kPi / (2 * m);
    rings.push_back(ring(-h - r * std::cos(theta), r * std::sin(theta)));
  }
  const int bottom = static_cast<int>(t.vertices.size());
  t.vertices.emplace_back(0, 0, -h - r);
  for (int j = 0; j < n; ++j) t.triangles.push_back({0, rings.front() + j, rings.front() + (j + 1) % n});
  for (std::size_t k = 0; k + 1 < rings.size(); ++k) {
    const int a = rings[k], b = rings[k + 1];
    for (int j = 0; j < n; ++j) {
      const int j1 = (j + 1) % n;
      t.triangles.push_back({a + j, b + j, b + j1});
      t.triangles.push_back({a + j, b + j1, a + j1});
    }
  }
  for (int j = 0; j < n; ++j) t.triangles.push_back({bottom, rings.back() + (j + 1) % n, rings.back() + j});
  return t;
}

double capsule_mesh_error(double radius, int segments, int bands) {
  const double alpha = 0.5 * (kPi / (2 * bands) + 2 * kPi / segments);
  return radius * (1 - std::cos(alpha));
}

TriangleMesh box_mesh(const Eigen::Vector3d& size) {
  TriangleMesh t;
  const Eigen::Vector3d h = 0.5 * size;
  for (int k = 0; k < 8; ++k)
    t.vertices.emplace_back((k & 1) ? h.x() : -h.x(), (k & 2) ? h.y() : -h.y(), (k & 4) ? h.z() : -h.z());
  // Two triangles per face, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces) {
    t.triangles.push_back({f[0], f[1], f[2]});
    t.triangles.push_back({f[0], f[2], f[3]});
  }
  return t;
}

void write_binary_stl(const std::string& path, const TriangleMesh& m, double factor) {
  std::ofstream out(path, std::ios::binary);
  check(static_cast<bool>(out), "cannot write " + path);
  char header[80] = {};
  std::strncpy(header, "surgauto test mesh", sizeof header - 1);
  out.write(header, sizeof header);
  const auto count = static_cast<uint32_t>(m.triangles.size());
  out.write(reinterpret_cast<const char*>(&count), 4);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
    float f[12];
    for (int i = 0; i < 3; ++i) {
      f[i] = static_cast<float>(nrm[i]);
      f[3 + i] = static_cast<float>(factor * a[i]);
      f[6 + i] = static_cast<float>(factor * b[i]);
      f[9 + i] = static_cast<float>(factor * c[i]);
    }
    out.write(reinterpret_cast<const char*>(f), sizeof f);
    const uint16_t attributes = 0;
    out.write(reinterpret_cast<const char*>(&attributes), 2);
  }
}

void write_obj(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  check(static_cast<bool>(out), "cannot write " + path);
  out.precision(17);
  out << "# surgauto test mesh\n";
  for (const auto& v : m.vertices) out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) out << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
}

void write_collada_mm(const std::string& path, const TriangleMesh& m) {
  std::ofstream out(path);
  check(static_cast<bool>(out), "cannot write " + path);
  out.precision(17);
  out << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
         "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
         "  <asset><unit name=\"millimeter\" meter=\"0.001\"/><up_axis>Z_UP</up_axis></asset>\n"
         "  <library_geometries>\n    <geometry id=\"m\" name=\"m\"><mesh>\n"
         "      <source id=\"m-pos\"><float_array id=\"m-pos-array\" count=\""
      << 3 * m.vertices.size() << "\">";
  for (const auto& v : m.vertices) out << " " << 1000 * v.x() << " " << 1000 * v.y() << " " << 1000 * v.z();
  out << "</float_array>\n        <technique_common><accessor source=\"#m-pos-array\" count=\"" << m.vertices.size()
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
         "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
         "      <vertices id=\"m-vtx\"><input semantic=\"POSITION\" source=\"#m-pos\"/></vertices>\n"
         "      <triangles count=\""
      << m.triangles.size() << "\"><input semantic=\"VERTEX\" source=\"#m-vtx\" offset=\"0\"/><p>";
  for (const auto& t : m.triangles) out << " " << t[0] << " " << t[1] << " " << t[2];
  out << "</p></triangles>\n    </mesh></geometry>\n  </library_geometries>\n"
         "  <library_visual_scenes><visual_scene id=\"s\"><node id=\"n\" name=\"n\"><instance_geometry url=\"#m\"/>"
         "</node></visual_scene></library_visual_scenes>\n"
         "  <scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
}

MeshModel write_mesh_model(const std::string& dir, const MeshModelOptions& o) {
  const std::string source = std::string(SURGAUTO_FIXTURES_DIR) + "/robots/panda/panda.urdf";
  std::ifstream in(source);
  check(static_cast<bool>(in), "cannot read " + source);
  fs::remove_all(dir);
  MeshModel model;
  const std::string package = "franka_like_description";
  const fs::path root(dir);
  const fs::path mesh_dir = o.franka_like ? root / package / "meshes" / "collision" : root / "meshes";
  const fs::path urdf_dir = o.franka_like ? root / package / "urdf" : root;
  fs::create_directories(mesh_dir);
  fs::create_directories(urdf_dir);
  auto reference = [&](const std::string& file) {
    return o.franka_like ? "package://" + package + "/meshes/collision/" + file : "meshes/" + file;
  };
  std::ostringstream urdf;
  std::string line;
  bool skipping_joint = false;
  while (std::getline(in, line)) {
    if (o.franka_like) {
      if (line.find("<link name=\"panda_hand_tcp\"/>") != std::string::npos) continue;
      if (line.find("<joint name=\"panda_hand_tcp_joint\"") != std::string::npos) skipping_joint = true;
      if (skipping_joint) {
        if (line.find("</joint>") != std::string::npos) skipping_joint = false;
        continue;
      }
    }
    const std::string name = attribute(line, "collision", "name");
    std::string geometry;
    if (line.find("<sphere") != std::string::npos) {
      continue;  // the ends of a capsule triple: inside its mesh
    } else if (line.find("<cylinder") != std::string::npos) {
      const double r = std::stod(attribute(line, "cylinder", "radius"));
      const double len = std::stod(attribute(line, "cylinder", "length"));
      write_binary_stl((mesh_dir / (name + ".stl")).string(), capsule_mesh(r, len, o.segments, o.bands), 1000.0);
      model.max_error = std::max(model.max_error, capsule_mesh_error(r, o.segments, o.bands));
      geometry = "<mesh filename=\"" + reference(name + ".stl") + "\" scale=\"0.001 0.001 0.001\"/>";
    } else if (line.find("<box") != std::string::npos) {
      std::istringstream s(attribute(line, "box", "size"));
      Eigen::Vector3d size;
      s >> size.x() >> size.y() >> size.z();
      check(static_cast<bool>(s), "box size in " + line);
      const bool left = name.find("left") != std::string::npos;
      const std::string file = name + (left ? ".obj" : ".dae");
      if (left) write_obj((mesh_dir / file).string(), box_mesh(size));
      else write_collada_mm((mesh_dir / file).string(), box_mesh(size));
      geometry = "<mesh filename=\"" + reference(file) + "\"/>";
    }
    if (!geometry.empty()) {
      ++model.meshes;
      const std::string indent = line.substr(0, line.find('<'));
      // franka_ros names no collision element.
      const std::string open = o.franka_like ? "<collision>" : "<collision name=\"" + name + "\">";
      urdf << indent << open << origin_of(line) << "<geometry>" << geometry << "</geometry></collision>\n";
      continue;
    }
    urdf << line << "\n";
    const std::string link = attribute(line, "link", "name");
    if (o.franka_like && !link.empty() && line.find("<link name=") != std::string::npos && line.find("/>") == std::string::npos)
      urdf << "    <visual><geometry><mesh filename=\"package://" << package << "/meshes/visual/" << link
           << ".dae\"/></geometry></visual>\n";
  }
  check(model.meshes > 0, "no collision shape converted in " + source);
  model.urdf = (urdf_dir / (o.franka_like ? "panda_arm_hand.urdf" : "panda_mesh.urdf")).string();
  model.package_root = root.string();
  std::ofstream(model.urdf) << urdf.str();
  return model;
}

}  // namespace surgauto::testing

namespace surgauto::testing {

const std::string& process_dir(const std::string& parent) {
  struct Owned {
    std::string path;
    ~Owned() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Owned dir{parent + "/" + std::to_string(static_cast<long>(getpid()))};
  fs::create_directories(dir.path);
  return dir.path;
}

}  // namespace surgauto::testing
