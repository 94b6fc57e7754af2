#include "session_mcap.hpp"

#include <array>
#include <cctype>
#include <cmath>

#include <nlohmann/json.hpp>

#include "surgauto/core/percept.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/mcap/writer.hpp"

namespace surgauto::harness {
namespace {

using nlohmann::json;
constexpr double kPi = 3.14159265358979323846;

// ---- schemas: the @foxglove/schemas JSON schemas, with the fields the export fills -----------
json number() { return {{"type", "number"}}; }
json integer(int64_t minimum = INT64_MIN) {
  json j = {{"type", "integer"}};
  if (minimum != INT64_MIN) j["minimum"] = minimum;
  return j;
}
json string_type() { return {{"type", "string"}}; }
json object(const std::string& title, json properties) {
  json j = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!title.empty()) j["title"] = title;
  return j;
}
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time_schema() {
  return object("time", {{"sec", integer(0)}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json duration_schema() {
  return object("duration", {{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json vector3_schema() { return object("foxglove.Vector3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json point3_schema() { return object("foxglove.Point3", {{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion_schema() {
  return object("foxglove.Quaternion", {{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
}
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
                         {{"timestamp", time_schema()},
                          {"type", {{"oneOf", json::array({{{"title", "MATCHING_ID"}, {"const", 0}}, {{"title", "ALL"}, {"const", 1}}})}}},
                          {"id", string_type()}});
  json cylinder = object("foxglove.CylinderPrimitive", {{"pose", pose_schema()},
                                                        {"size", vector3_schema()},
                                                        {"bottom_scale", number()},
                                                        {"top_scale", number()},
                                                        {"color", color_schema()}});
  json line = object("foxglove.LinePrimitive",
                     {{"type", {{"oneOf", json::array({{{"title", "LINE_STRIP"}, {"const", 0}},
                                                       {{"title", "LINE_LOOP"}, {"const", 1}},
                                                       {{"title", "LINE_LIST"}, {"const", 2}}})}}},
                      {"pose", pose_schema()},
                      {"thickness", {{"type", "number"}, {"minimum", 0}}},
                      {"scale_invariant", {{"type", "boolean"}}},
                      {"points", array_of(point3_schema())},
                      {"color", color_schema()},
                      {"colors", array_of(color_schema())},
                      {"indices", array_of(integer(0))}});
  json entity = object("foxglove.SceneEntity", {{"timestamp", time_schema()},
                                                {"frame_id", string_type()},
                                                {"id", string_type()},
                                                {"lifetime", duration_schema()},
                                                {"frame_locked", {{"type", "boolean"}}},
                                                {"cylinders", array_of(cylinder)},
                                                {"lines", array_of(line)}});
  json j = object("foxglove.SceneUpdate", {{"deletions", array_of(deletion)}, {"entities", array_of(entity)}});
  j["description"] = "An update to the entities displayed in a 3D scene";
  return j;
}

json log_schema() {
  json levels = json::array();
  const char* names[] = {"UNKNOWN", "DEBUG", "INFO", "WARNING", "ERROR", "FATAL"};
  for (int i = 0; i < 6; ++i) levels.push_back({{"title", names[i]}, {"const", i}});
  json j = object("foxglove.Log", {{"timestamp", time_schema()},
                                   {"level", {{"title", "foxglove.LogLevel"}, {"oneOf", levels}}},
                                   {"message", string_type()},
                                   {"name", string_type()},
                                   {"file", string_type()},
                                   {"line", integer(0)}});
  j["description"] = "A log message";
  return j;
}

json controller_schema() {
  json j = object("surgauto.ControllerOutput",
                  {{"timestamp", time_schema()},
                   {"time_ns", integer(0)},
                   {"status", string_type()},
                   {"action", string_type()},
                   {"target_ring", integer()},
                   {"target_peg", integer()},
                   {"phase", integer()},
                   {"setpoint", pose_schema()},
                   {"linear_velocity", vector3_schema()},
                   {"angular_velocity", vector3_schema()},
                   {"speed", number()},
                   {"gripper", integer()},
                   {"gripper_event", integer()},
                   {"gripper_width", number()},
                   {"measured_gripper_width", number()},
                   {"grasped", {{"type", "boolean"}}},
                   {"decided_by", integer()},
                   {"fired", array_of(integer())}});
  j["description"] = "One tick of the surgauto controller's output (the session's outputs line) and the measured gripper";
  return j;
}

json verdict_schema() {
  json ring = object("surgauto.VerdictRing", {{"colour", integer(0)},
                                              {"colour_name", string_type()},
                                              {"centre", vector3_schema()},
                                              {"axis", vector3_schema()},
                                              {"on_peg", {{"type", "boolean"}}}});
  json j = object("surgauto.Verdict", {{"timestamp", time_schema()},
                                       {"final_status", string_type()},
                                       {"rings_placed", integer(0)},
                                       {"collisions", integer(0)},
                                       {"rings", array_of(ring)}});
  j["description"] = "What the simulator saw when the run ended (the session's V and R records)";
  return j;
}

// ---- messages ------------------------------------------------------------------------------
json stamp(int64_t ns) {
  const int64_t t = ns < 0 ? 0 : ns;
  return {{"sec", t / 1000000000}, {"nsec", t % 1000000000}};
}
json vec(const core::Vec3& v) { return {{"x", v.x()}, {"y", v.y()}, {"z", v.z()}}; }
json quat(double w, double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}, {"w", w}}; }
json transform(int64_t ns, const std::string& child, const core::Vec3& p, double w, double x, double y, double z) {
  return {{"timestamp", stamp(ns)}, {"parent_frame_id", "base"}, {"child_frame_id", child},
          {"translation", vec(p)}, {"rotation", quat(w, x, y, z)}};
}

constexpr std::array<const char*, core::kColourCount> kColourNames = {"red", "green", "blue", "yellow", "cyan", "magenta", "purple"};
json colour(int32_t c, double alpha) {
  static constexpr std::array<std::array<double, 3>, core::kColourCount> rgb = {{
      {0.9, 0.1, 0.1}, {0.1, 0.75, 0.2}, {0.15, 0.35, 0.95}, {0.95, 0.85, 0.1}, {0.1, 0.85, 0.9}, {0.9, 0.2, 0.85}, {0.55, 0.25, 0.8}}};
  const auto& k = c >= 0 && c < core::kColourCount ? rgb[static_cast<std::size_t>(c)] : std::array<double, 3>{0.6, 0.6, 0.6};
  return {{"r", k[0]}, {"g", k[1]}, {"b", k[2]}, {"a", alpha}};
}
std::string colour_name(int32_t c) {
  return c >= 0 && c < core::kColourCount ? kColourNames[static_cast<std::size_t>(c)] : "colour" + std::to_string(c);
}
json identity_pose() { return {{"position", vec(core::Vec3::Zero())}, {"orientation", quat(1, 0, 0, 0)}}; }

/// The first value of a setting in the session's settings blob ("name v1 v2 ..." lines), or `fallback`.
double setting(const session::Session& s, const std::string& name, double fallback) {
  const auto it = s.blobs.find("settings");
  if (it == s.blobs.end()) return fallback;
  const std::string& text = it->second;
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    if (text.compare(pos, name.size() + 1, name + " ") == 0 && pos + name.size() + 1 <= e) {
      const std::size_t start = pos + name.size() + 1;
      const std::size_t end = std::min(text.find(' ', start), e);
      double v = 0;
      if (io::parse_double(std::string_view(text).substr(start, end - start), v) && std::isfinite(v)) return v;
      return fallback;
    }
    pos = e + 1;
  }
  return fallback;
}

/// The rings and pegs of a percept: each peg a cylinder below its top, each ring a closed line
/// (a loop of 48 points, as thick as the ring) around its axis; what was not found is left out.
json scene_update(const core::Percept& p, double major, double minor, double peg_height, double peg_radius) {
  json entities = json::array();
  for (const auto& g : p.pegs) {
    if (!g.found) continue;
    json pose = {{"position", vec(g.top - core::Vec3(0, 0, peg_height / 2))}, {"orientation", quat(1, 0, 0, 0)}};
    json cylinder = {{"pose", pose},
                     {"size", vec(core::Vec3(2 * peg_radius, 2 * peg_radius, peg_height))},
                     {"bottom_scale", 1.0},
                     {"top_scale", 1.0},
                     {"color", colour(g.colour, 1.0)}};
    entities.push_back({{"timestamp", stamp(p.time_ns)}, {"frame_id", "base"}, {"id", "peg/" + colour_name(g.colour)},
                        {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false},
                        {"cylinders", json::array({cylinder})}, {"lines", json::array()}});
  }
  for (const auto& r : p.rings) {
    if (!r.found) continue;
    core::Vec3 axis = r.axis.norm() > 1e-9 ? core::Vec3(r.axis.normalized()) : core::Vec3::UnitZ();
    const core::Vec3 helper = std::abs(axis.x()) < 0.9 ? core::Vec3::UnitX() : core::Vec3::UnitY();
    const core::Vec3 u = axis.cross(helper).normalized(), v = axis.cross(u);
    json points = json::array();
    constexpr int kPoints = 48;
    for (int k = 0; k < kPoints; ++k) {
      const double a = 2 * kPi * k / kPoints;
      points.push_back(vec(r.centre + major * (std::cos(a) * u + std::sin(a) * v)));
    }
    json line = {{"type", 1},          {"pose", identity_pose()}, {"thickness", 2 * minor}, {"scale_invariant", false},
                 {"points", points},   {"color", colour(r.colour, r.partial ? 0.5 : 1.0)},
                 {"colors", json::array()}, {"indices", json::array()}};
    entities.push_back({{"timestamp", stamp(p.time_ns)}, {"frame_id", "base"}, {"id", "ring/" + colour_name(r.colour)},
                        {"lifetime", {{"sec", 0}, {"nsec", 0}}}, {"frame_locked", false},
                        {"cylinders", json::array()}, {"lines", json::array({line})}});
  }
  // Every update replaces the scene: what this frame did not see disappears.
  json deletions = json::array({{{"timestamp", stamp(p.time_ns)}, {"type", 1}, {"id", ""}}});
  return {{"deletions", deletions}, {"entities", entities}};
}

bool status_is_error(const std::string& name) {
  for (int32_t c = -64; c < 0; ++c)
    if (name == core::status_name(static_cast<core::Status>(c))) return true;
  return false;
}

uint64_t ns(int64_t t) { return t < 0 ? 0 : static_cast<uint64_t>(t); }

}  // namespace

std::vector<OutputRecord> parse_outputs(const std::string& text, const std::string& name) {
  std::vector<OutputRecord> out;
  const std::size_t fields = session::output_field_names().size();
  std::size_t pos = 0;
  int64_t line_no = 0;
  while (pos < text.size()) {
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    const std::string line = text.substr(pos, e - pos);
    pos = e + 1;
    ++line_no;
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::vector<int64_t> column;
    for (std::size_t p = 0; p < line.size();) {
      while (p < line.size() && line[p] == ' ') ++p;
      if (p >= line.size()) break;
      const std::size_t q = std::min(line.find(' ', p), line.size());
      f.push_back(line.substr(p, q - p));
      column.push_back(static_cast<int64_t>(p) + 1);
      p = q;
    }
    if (f.size() != fields)
      throw io::InputError(name, line_no, 0, "an outputs line has " + std::to_string(f.size()) + " fields, expected " +
                                                 std::to_string(fields) + " (the record is truncated or not an outputs line)");
    std::size_t i = 0;
    auto num = [&]() {
      double v = 0;
      if (!io::parse_double(f[i], v) || !std::isfinite(v))
        throw io::InputError(name, line_no, column[i], session::output_field_names()[i] + ": '" + f[i] + "' is not a finite number");
      ++i;
      return v;
    };
    auto integer = [&]() {
      const std::size_t at = i;
      const double v = num();
      if (v != std::floor(v) || std::abs(v) > 9e15)
        throw io::InputError(name, line_no, column[at], session::output_field_names()[at] + ": '" + f[at] + "' is not an integer");
      return static_cast<int64_t>(v);
    };
    OutputRecord r;
    r.line = line_no;
    r.time_ns = integer();
    auto name_field = [&]() {  // a status or action name: letters, digits, underscores (JSON-safe)
      for (const char ch : f[i])
        if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_')
          throw io::InputError(name, line_no, column[i], session::output_field_names()[i] + ": '" + f[i] + "' is not a name");
      return f[i++];
    };
    r.status = name_field();
    r.action = name_field();
    r.target_ring = static_cast<int32_t>(integer());
    r.target_peg = static_cast<int32_t>(integer());
    r.phase = static_cast<int32_t>(integer());
    for (int k = 0; k < 3; ++k) r.position[k] = num();
    r.qw = num();
    r.qx = num();
    r.qy = num();
    r.qz = num();
    for (int k = 0; k < 3; ++k) r.linear_velocity[k] = num();
    for (int k = 0; k < 3; ++k) r.angular_velocity[k] = num();
    r.gripper = static_cast<int32_t>(integer());
    r.gripper_event = static_cast<int32_t>(integer());
    r.gripper_width = num();
    r.track_colour = static_cast<int32_t>(integer());
    r.decided_by = static_cast<int32_t>(integer());
    if (f[i] != "-") {
      std::size_t p = 0;
      const std::string& list = f[i];
      while (p <= list.size()) {
        const std::size_t q = std::min(list.find(',', p), list.size());
        double v = 0;
        if (!io::parse_double(std::string_view(list).substr(p, q - p), v) || v != std::floor(v) || std::abs(v) > 1e9)
          throw io::InputError(name, line_no, column[i], "fired: '" + list + "' is not a comma list of rule indexes or -");
        r.fired.push_back(static_cast<int32_t>(v));
        p = q + 1;
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

std::map<std::string, uint64_t> export_session_mcap(const session::Session& s, const std::vector<OutputRecord>& outputs,
                                                    const std::string& outputs_name, std::ostream& out) {
  const bool with_outputs = !outputs_name.empty();
  if (with_outputs && outputs.size() != s.ticks.size())
    throw io::InputError(outputs_name, 0, 0, "has " + std::to_string(outputs.size()) + " output lines, the session " +
                                                 std::to_string(s.ticks.size()) + " ticks (expected one line per tick)");
  for (std::size_t k = 0; with_outputs && k < outputs.size(); ++k)
    if (outputs[k].time_ns != s.ticks[k].time_ns)
      throw io::InputError(outputs_name, outputs[k].line, 1,
                           "time " + std::to_string(outputs[k].time_ns) + " ns, the session's tick " + std::to_string(k) +
                               " is at " + std::to_string(s.ticks[k].time_ns) + " ns (outputs of another session?)");

  mcap::Writer w(out);
  std::map<std::string, uint64_t> counts;
  auto channel = [&](const std::string& topic, const json& schema) {
    const uint16_t id = w.add_schema(schema.at("title").get<std::string>(), "jsonschema", schema.dump());
    counts[topic] = 0;
    return w.add_channel(topic, "json", id);
  };
  const uint16_t tf = channel("/tf", frame_transforms_schema());
  const uint16_t scene = channel("/scene", scene_update_schema());
  uint16_t controller = 0, decisions = 0, verdict = 0;
  if (with_outputs) {
    controller = channel("/controller", controller_schema());
    decisions = channel("/decisions", log_schema());
  }
  if (s.verdict) verdict = channel("/verdict", verdict_schema());
  auto write = [&](uint16_t id, const std::string& topic, int64_t time, const json& message) {
    w.write_message(id, ns(time), ns(time), message.dump());
    ++counts[topic];
  };

  const double major = setting(s, "task.ring_major_radius", 0.03), minor = setting(s, "task.ring_minor_radius", 0.006);
  const double peg_height = setting(s, "obstacles.peg_height", 0.08);
  constexpr double kPegRadius = 0.006;  // the boards' pegs (display only: the session does not record it)
  std::size_t next_percept = 0;
  auto percepts_until = [&](int64_t time) {
    for (; next_percept < s.percepts.size() && s.percepts[next_percept].time_ns <= time; ++next_percept) {
      const core::Percept& p = s.percepts[next_percept];
      write(scene, "/scene", p.time_ns, scene_update(p, major, minor, peg_height, kPegRadius));
    }
  };
  std::string last_action, last_status;
  for (std::size_t k = 0; k < s.ticks.size(); ++k) {
    const session::SessionTick& t = s.ticks[k];
    percepts_until(t.time_ns);
    json transforms = json::array({transform(t.time_ns, "tcp", t.tcp, t.orientation.w(), t.orientation.x(), t.orientation.y(),
                                             t.orientation.z())});
    if (with_outputs) {
      const OutputRecord& o = outputs[k];
      transforms.push_back(transform(t.time_ns, "tcp_setpoint", o.position, o.qw, o.qx, o.qy, o.qz));
      write(controller, "/controller", t.time_ns,
            {{"timestamp", stamp(t.time_ns)},
             {"time_ns", t.time_ns},
             {"status", o.status},
             {"action", o.action},
             {"target_ring", o.target_ring},
             {"target_peg", o.target_peg},
             {"phase", o.phase},
             {"setpoint", {{"position", vec(o.position)}, {"orientation", quat(o.qw, o.qx, o.qy, o.qz)}}},
             {"linear_velocity", vec(o.linear_velocity)},
             {"angular_velocity", vec(o.angular_velocity)},
             {"speed", o.linear_velocity.norm()},
             {"gripper", o.gripper},
             {"gripper_event", o.gripper_event},
             {"gripper_width", o.gripper_width},
             {"measured_gripper_width", t.gripper_width},
             {"grasped", t.grasped},
             {"decided_by", o.decided_by},
             {"fired", o.fired}});
      // A Log line for each change of action (the rule that decided it) and each change of status.
      if (o.action != last_action || o.status != last_status) {
        std::string text;
        int level = 2;  // INFO
        if (o.action != last_action) {
          text = o.action + " (rule " + std::to_string(o.decided_by) + "), ring " + std::to_string(o.target_ring) + ", peg " +
                 std::to_string(o.target_peg) + ", status " + o.status;
        } else {
          text = "status " + o.status + " during " + o.action;
        }
        if (status_is_error(o.status)) level = 4;  // ERROR
        write(decisions, "/decisions", t.time_ns,
              {{"timestamp", stamp(t.time_ns)}, {"level", level}, {"message", text}, {"name", "surgauto.controller"},
               {"file", ""}, {"line", 0}});
        last_action = o.action;
        last_status = o.status;
      }
    }
    write(tf, "/tf", t.time_ns, {{"transforms", transforms}});
  }
  percepts_until(INT64_MAX);
  if (s.verdict) {
    const int64_t end = s.ticks.empty() ? 0 : s.ticks.back().time_ns;
    json rings = json::array();
    for (const auto& r : s.verdict->rings)
      rings.push_back({{"colour", r.colour}, {"colour_name", colour_name(r.colour)}, {"centre", vec(r.centre)},
                       {"axis", vec(r.axis)}, {"on_peg", r.on_peg}});
    write(verdict, "/verdict", end,
          {{"timestamp", stamp(end)},
           {"final_status", core::status_name(s.verdict->final_status)},
           {"rings_placed", s.verdict->rings_placed},
           {"collisions", s.verdict->collisions},
           {"rings", rings}});
  }
  w.close();
  return counts;
}

}  // namespace surgauto::harness
