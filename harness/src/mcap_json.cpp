// The JSON pieces of the MCAP export (mcap_json.hpp).
#include "mcap_json.hpp"

#include <array>
#include <cmath>

namespace surgauto::harness::mcapjson {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr int kColours = 7;
constexpr std::array<const char*, kColours> kColourNames = {"red", "green", "blue", "yellow", "cyan", "magenta", "purple"};

json point3_schema() { return object("foxglove.Point3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion_schema() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
json duration_schema() {
  return object("duration", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json enum_schema(std::initializer_list<const char*> names, const std::string& title = "") {
  json values = json::array();
  int i = 0;
  for (const char* n : names) values.push_back({{"title", n}, {"const", i++}});
  json j = {{"oneOf", values}};
  if (!title.empty()) j["title"] = title;
  return j;
}
json numbers() { return array_of(number()); }
}  // namespace

json number() { return {{"type", "number"}}; }
json integer(int64_t minimum) {
  json j = {{"type", "integer"}};
  if (minimum != INT64_MIN) j["minimum"] = minimum;
  return j;
}
json string_type() { return {{"type", "string"}}; }
json boolean() { return {{"type", "boolean"}}; }
json object(const std::string& title, json properties) {
  json j = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!title.empty()) j["title"] = title;
  return j;
}
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time_schema() {
  return object("time", {{"sec", integer(0)}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json vector3_schema() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json pose_schema() { return object("foxglove.Pose", {{"position", vector3_schema()}, {"orientation", quaternion_schema()}}); }
json color_schema() { return object("foxglove.Color", {{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}}); }

json frame_transforms_schema() {
  json t = object("foxglove.FrameTransform", {{"timestamp", time_schema()},
                                              {"parent_frame_id", string_type()},
                                              {"child_frame_id", string_type()},
                                              {"translation", vector3_schema()},
                                              {"rotation", quaternion_schema()}});
  json j = object("foxglove.FrameTransforms", {{"transforms", array_of(t)}});
  j["description"] = "An array of FrameTransform messages";
  return j;
}

json scene_update_schema() {
  json deletion = object("foxglove.SceneEntityDeletion",
                         {{"timestamp", time_schema()}, {"type", enum_schema({"MATCHING_ID", "ALL"})}, {"id", string_type()}});
  json cube = object("foxglove.CubePrimitive", {{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}});
  json sphere = object("foxglove.SpherePrimitive", {{"pose", pose_schema()}, {"size", vector3_schema()}, {"color", color_schema()}});
  json cylinder = object("foxglove.CylinderPrimitive", {{"pose", pose_schema()},
                                                        {"size", vector3_schema()},
                                                        {"bottom_scale", number()},
                                                        {"top_scale", number()},
                                                        {"color", color_schema()}});
  json line = object("foxglove.LinePrimitive", {{"type", enum_schema({"LINE_STRIP", "LINE_LOOP", "LINE_LIST"})},
                                                {"pose", pose_schema()},
                                                {"thickness", {{"type", "number"}, {"minimum", 0}}},
                                                {"scale_invariant", boolean()},
                                                {"points", array_of(point3_schema())},
                                                {"color", color_schema()},
                                                {"colors", array_of(color_schema())},
                                                {"indices", array_of(integer(0))}});
  json triangles = object("foxglove.TriangleListPrimitive", {{"pose", pose_schema()},
                                                             {"points", array_of(point3_schema())},
                                                             {"color", color_schema()},
                                                             {"colors", array_of(color_schema())},
                                                             {"indices", array_of(integer(0))}});
  json unused = array_of({{"type", "object"}});  // arrows, texts, models, metadata: never filled
  json entity = object("foxglove.SceneEntity", {{"timestamp", time_schema()},
                                                {"frame_id", string_type()},
                                                {"id", string_type()},
                                                {"lifetime", duration_schema()},
                                                {"frame_locked", boolean()},
                                                {"metadata", unused},
                                                {"arrows", unused},
                                                {"cubes", array_of(cube)},
                                                {"spheres", array_of(sphere)},
                                                {"cylinders", array_of(cylinder)},
                                                {"lines", array_of(line)},
                                                {"triangles", array_of(triangles)},
                                                {"texts", unused},
                                                {"models", unused}});
  json j = object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}});
  j["description"] = "An update to the entities displayed in a 3D scene";
  return j;
}

json log_schema() {
  json j = object("foxglove.Log", {{"timestamp", time_schema()},
                                   {"level", enum_schema({"UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"}, "foxglove.LogLevel")},
                                   {"message", string_type()},
                                   {"name", string_type()},
                                   {"file", string_type()},
                                   {"line", integer(0)}});
  j["description"] = "A log message";
  return j;
}

json compressed_image_schema() {
  json data = {{"type", "string"}, {"contentEncoding", "base64"}};
  json j = object("foxglove.CompressedImage",
                  {{"timestamp", time_schema()}, {"frame_id", string_type()}, {"data", data}, {"format", string_type()}});
  j["description"] = "A compressed image";
  return j;
}

json raw_image_schema() {
  json data = {{"type", "string"}, {"contentEncoding", "base64"}};
  json j = object("foxglove.RawImage", {{"timestamp", time_schema()},
                                        {"frame_id", string_type()},
                                        {"width", integer(0)},
                                        {"height", integer(0)},
                                        {"encoding", string_type()},
                                        {"step", integer(0)},
                                        {"data", data}});
  j["description"] = "A raw image";
  return j;
}

json camera_calibration_schema() {
  json j = object("foxglove.CameraCalibration", {{"timestamp", time_schema()},
                                                 {"frame_id", string_type()},
                                                 {"width", integer(0)},
                                                 {"height", integer(0)},
                                                 {"distortion_model", string_type()},
                                                 {"D", numbers()},
                                                 {"K", numbers()},
                                                 {"R", numbers()},
                                                 {"P", numbers()}});
  j["description"] = "Camera calibration parameters";
  return j;
}

json stamp(int64_t ns) {
  const int64_t t = ns < 0 ? 0 : ns;
  return {{"sec", t / 1000000000}, {"nsec", t % 1000000000}};
}
json vec(const Eigen::Vector3d& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
json quat(double w, double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}, {"w", w}}; }
json pose(const Eigen::Isometry3d& p) {
  const Eigen::Quaterniond q(p.rotation());
  return {{"position", vec(p.translation())}, {"orientation", quat(q.w(), q.x(), q.y(), q.z())}};
}
json identity_pose() { return {{"position", vec(Eigen::Vector3d::Zero())}, {"orientation", quat(1, 0, 0, 0)}}; }
json rgba(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

json colour(int32_t c, double alpha) {
  static constexpr std::array<std::array<double, 3>, kColours> rgb = {{
      {0.9, 0.1, 0.1}, {0.1, 0.75, 0.2}, {0.15, 0.35, 0.95}, {0.95, 0.85, 0.1}, {0.1, 0.85, 0.9}, {0.9, 0.2, 0.85}, {0.55, 0.25, 0.8}}};
  const auto& k = c >= 0 && c < kColours ? rgb[static_cast<std::size_t>(c)] : std::array<double, 3>{0.6, 0.6, 0.6};
  return rgba(k[0], k[1], k[2], alpha);
}
std::string colour_name(int32_t c) {
  return c >= 0 && c < kColours ? kColourNames[static_cast<std::size_t>(c)] : "colour" + std::to_string(c);
}

json entity(int64_t ns, const std::string& frame, const std::string& id, bool frame_locked) {
  const json none = json::array();
  return {{"timestamp", stamp(ns)}, {"frame_id", frame},    {"id", id},           {"lifetime", {{"sec", 0}, {"nsec", 0}}},
          {"frame_locked", frame_locked}, {"metadata", none}, {"arrows", none},    {"cubes", none},
          {"spheres", none},       {"cylinders", none},       {"lines", none},      {"triangles", none},
          {"texts", none},         {"models", none}};
}

json delete_all(int64_t ns) { return {{"timestamp", stamp(ns)}, {"type", 1}, {"id", ""}}; }

json ring_loop(const Eigen::Vector3d& centre, const Eigen::Vector3d& axis_in, double major, double minor, json color) {
  const Eigen::Vector3d axis = axis_in.norm() > 1e-9 ? Eigen::Vector3d(axis_in.normalized()) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d helper = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d u = axis.cross(helper).normalized(), v = axis.cross(u);
  json points = json::array();
  constexpr int kPoints = 48;
  for (int k = 0; k < kPoints; ++k) {
    const double a = 2 * kPi * k / kPoints;
    points.push_back(vec(centre + major * (std::cos(a) * u + std::sin(a) * v)));
  }
  return {{"type", 1},          {"pose", identity_pose()}, {"thickness", 2 * minor}, {"scale_invariant", false},
          {"points", points},   {"color", std::move(color)}, {"colors", json::array()}, {"indices", json::array()}};
}

json cylinder(const Eigen::Isometry3d& p, double radius, double height, json color) {
  return {{"pose", pose(p)}, {"size", vec(Eigen::Vector3d(2 * radius, 2 * radius, height))}, {"bottom_scale", 1.0}, {"top_scale", 1.0},
          {"color", std::move(color)}};
}
json sphere(const Eigen::Isometry3d& p, double diameter, json color) {
  return {{"pose", pose(p)}, {"size", vec(Eigen::Vector3d::Constant(diameter))}, {"color", std::move(color)}};
}
json cube(const Eigen::Isometry3d& p, const Eigen::Vector3d& size, json color) {
  return {{"pose", pose(p)}, {"size", vec(size)}, {"color", std::move(color)}};
}

std::string base64(const uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const uint32_t v = (uint32_t{data[i]} << 16) | (uint32_t{data[i + 1]} << 8) | data[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i < size) {
    const bool two = i + 1 < size;
    const uint32_t v = (uint32_t{data[i]} << 16) | (two ? uint32_t{data[i + 1]} << 8 : 0u);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += two ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace surgauto::harness::mcapjson
