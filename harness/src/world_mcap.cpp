// The messages of the world channels (world_mcap.hpp).
#include "world_mcap.hpp"

#include <cmath>
#include <vector>

#include "mcap_json.hpp"

namespace surgauto::harness {
namespace {
using nlohmann::json;
using namespace mcapjson;
constexpr double kPi = 3.14159265358979323846;

json transform(int64_t ns, const std::string& child, const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.rotation());
  return {{"timestamp", stamp(ns)}, {"parent_frame_id", "base"}, {"child_frame_id", child},
          {"translation", vec(p.translation())}, {"rotation", quat(q.w(), q.x(), q.y(), q.z())}};
}

/// sign(v) |v|^e
double signed_power(double v, double e) { return std::copysign(std::pow(std::abs(v), e), v); }

json points_of(const std::vector<Eigen::Vector3d>& pts) {
  json out = json::array();
  for (const auto& p : pts) out.push_back(vec(p));
  return out;
}
}  // namespace

json world_transforms(const WorldTrace& w, const WorldTrace::Sample& s) {
  json transforms = json::array();
  for (std::size_t i = 0; i < w.shapes.size() && i < s.shape_poses.size(); ++i)
    transforms.push_back(transform(s.time_ns, w.shapes[i].name, s.shape_poses[i]));
  transforms.push_back(transform(s.time_ns, "camera", w.camera.base_from_camera));
  return {{"transforms", transforms}};
}

json robot_scene(const WorldTrace& w, int64_t time_ns) {
  json entities = json::array();
  const json grey = rgba(0.82, 0.82, 0.85, 1.0);
  const Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  for (const WorldTrace::Shape& s : w.shapes) {
    json e = entity(time_ns, s.name, "robot/" + s.name, true);
    switch (s.kind) {
      case WorldTrace::Shape::Kind::kBox: e["cubes"].push_back(cube(origin, s.box_size, grey)); break;
      case WorldTrace::Shape::Kind::kSphere: e["spheres"].push_back(sphere(origin, 2 * s.radius, grey)); break;
      case WorldTrace::Shape::Kind::kCylinder: e["cylinders"].push_back(cylinder(origin, s.radius, s.length, grey)); break;
      case WorldTrace::Shape::Kind::kCapsule: {  // a cylinder between two spheres, along z
        e["cylinders"].push_back(cylinder(origin, s.radius, s.length, grey));
        for (const double end : {-0.5 * s.length, 0.5 * s.length})
          e["spheres"].push_back(sphere(Eigen::Isometry3d(Eigen::Translation3d(0, 0, end)), 2 * s.radius, grey));
        break;
      }
      case WorldTrace::Shape::Kind::kMesh:
        e["triangles"].push_back({{"pose", identity_pose()}, {"points", points_of(s.triangles)}, {"color", grey},
                                  {"colors", json::array()}, {"indices", json::array()}});
        break;
    }
    entities.push_back(std::move(e));
  }
  return {{"deletions", json::array({delete_all(time_ns)})}, {"entities", entities}};
}

json world_scene(const WorldTrace& w, const WorldTrace::Sample& s) {
  json entities = json::array();
  json table = entity(s.time_ns, "base", "table");
  table["cubes"].push_back(cube(Eigen::Isometry3d(Eigen::Translation3d(w.table_centre)), 2 * w.table_half, rgba(0.85, 0.85, 0.8, 1.0)));
  entities.push_back(std::move(table));
  for (std::size_t i = 0; i < w.pegs.size(); ++i) {
    const WorldTrace::Peg& p = w.pegs[i];
    json e = entity(s.time_ns, "base", "peg/" + std::to_string(i) + "/" + colour_name(p.colour));
    e["cylinders"].push_back(cylinder(Eigen::Isometry3d(Eigen::Translation3d(p.base + Eigen::Vector3d(0, 0, p.height / 2))), p.radius,
                                      p.height, colour(p.colour, 1.0)));
    entities.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < s.rings.size(); ++i) {
    const WorldTrace::Ring& r = s.rings[i];
    json e = entity(s.time_ns, "base", "ring/" + std::to_string(i) + "/" + colour_name(r.colour));
    e["lines"].push_back(ring_loop(r.centre, r.axis, r.major, r.minor, colour(r.colour, 1.0)));
    entities.push_back(std::move(e));
  }
  return {{"deletions", json::array({delete_all(s.time_ns)})}, {"entities", entities}};
}

json color_image(const WorldTrace::Image& im) {
  return {{"timestamp", stamp(im.time_ns)}, {"frame_id", "camera"}, {"data", base64(im.jpeg.data(), im.jpeg.size())}, {"format", "jpeg"}};
}

json depth_image(const WorldTrace::Image& im) {
  std::vector<uint8_t> bytes;
  bytes.reserve(2 * im.depth_mm.size());
  for (const uint16_t d : im.depth_mm) {  // 16UC1, little-endian
    bytes.push_back(static_cast<uint8_t>(d & 0xff));
    bytes.push_back(static_cast<uint8_t>(d >> 8));
  }
  return {{"timestamp", stamp(im.time_ns)}, {"frame_id", "camera"}, {"width", im.width},   {"height", im.height},
          {"encoding", "16UC1"},            {"step", 2 * im.width},   {"data", base64(bytes.data(), bytes.size())}};
}

json camera_calibration(const WorldTrace& w, int64_t time_ns) {
  const WorldTrace::Camera& c = w.camera;
  return {{"timestamp", stamp(time_ns)},
          {"frame_id", "camera"},
          {"width", c.width},
          {"height", c.height},
          {"distortion_model", "plumb_bob"},
          {"D", json::array({0.0, 0.0, 0.0, 0.0, 0.0})},
          {"K", json::array({c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0})},
          {"R", json::array({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0})},
          {"P", json::array({c.fx, 0.0, c.cx, 0.0, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0})}};
}

json superquadric_triangles(const core::Superquadric& q, json color, int around, int along) {
  // On C = 0, with s = |cos eta|^(1/m):  y1 = a1 s sgn(cos w)|cos w|^(1/n),  y2 = a2 s sgn(sin w)|sin w|^(1/n),
  // y3 = a3 sgn(sin eta)|sin eta|^(1/m): then (y1/a1)^(2n) + (y2/a2)^(2n) = s^(2n), raised to m/n is cos^2 eta,
  // and (y3/a3)^(2m) = sin^2 eta.
  auto point = [&](int i, int j) {
    const double w = -kPi + 2 * kPi * i / around;
    const double eta = -kPi / 2 + kPi * j / along;
    const double s = std::pow(std::abs(std::cos(eta)), 1.0 / q.m);
    const Eigen::Vector3d y(q.semi_axes.x() * s * signed_power(std::cos(w), 1.0 / q.n),
                            q.semi_axes.y() * s * signed_power(std::sin(w), 1.0 / q.n),
                            q.semi_axes.z() * signed_power(std::sin(eta), 1.0 / q.m));
    return Eigen::Vector3d(q.centre + q.rotation * y);
  };
  json points = json::array();
  for (int j = 0; j < along; ++j)
    for (int i = 0; i < around; ++i) {
      const Eigen::Vector3d a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1), d = point(i, j + 1);
      for (const Eigen::Vector3d* p : {&a, &b, &c, &a, &c, &d}) points.push_back(vec(*p));
    }
  return {{"pose", identity_pose()}, {"points", points}, {"color", std::move(color)}, {"colors", json::array()}, {"indices", json::array()}};
}

}  // namespace surgauto::harness
