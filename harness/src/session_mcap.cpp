#include "session_mcap.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "mcap_json.hpp"
#include "surgauto/core/action_executor.hpp"
#include "surgauto/core/percept.hpp"
#include "surgauto/core/status.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/mcap/writer.hpp"
#include "surgauto/session/replay.hpp"
#include "world_mcap.hpp"

namespace surgauto::harness {
namespace {

using nlohmann::json;
using namespace mcapjson;

// ---- the own schemas (surgauto.*) ------------------------------------------------------------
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

/// /perception: the rings, pegs and grasp candidates of a percept. Each peg a cylinder below its
/// top; each ring a closed line (48 points, as thick as the ring) around its fitted axis, half
/// transparent when fitted from a partial view; each grasp candidate a sphere on the tube with a
/// line along its closing axis, green when the robot side passed it, red when it refused it, grey
/// when unchecked. What was not found is left out: every update replaces the topic's scene.
json perception_update(const core::Percept& p, double major, double minor, double peg_height, double peg_radius) {
  json entities = json::array();
  for (const auto& g : p.pegs) {
    if (!g.found) continue;
    json e = entity(p.time_ns, "base", "peg/" + colour_name(g.colour));
    e["cylinders"].push_back(cylinder(Eigen::Isometry3d(Eigen::Translation3d(g.top - core::Vec3(0, 0, peg_height / 2))), peg_radius,
                                      peg_height, colour(g.colour, 1.0)));
    entities.push_back(std::move(e));
  }
  for (const auto& r : p.rings) {
    if (!r.found) continue;
    json e = entity(p.time_ns, "base", "ring/" + colour_name(r.colour));
    e["lines"].push_back(ring_loop(r.centre, r.axis, major, minor, colour(r.colour, r.partial ? 0.5 : 1.0)));
    const int n = std::clamp<int>(r.candidate_count, 0, static_cast<int>(r.candidates.size()));
    if (n > 0) {
      json axes = json::array(), axis_colours = json::array();
      for (int k = 0; k < n; ++k) {
        const core::GraspCandidate& c = r.candidates[static_cast<std::size_t>(k)];
        const json verdict = c.passed() ? rgba(0.1, 0.85, 0.2, 1.0) : c.refused() ? rgba(0.9, 0.1, 0.1, 1.0) : rgba(0.6, 0.6, 0.6, 1.0);
        e["spheres"].push_back(sphere(Eigen::Isometry3d(Eigen::Translation3d(c.point)), 1.2 * minor, verdict));
        const core::Vec3 across(std::cos(c.heading), std::sin(c.heading), 0.0);
        for (const double side : {-1.0, 1.0}) {
          axes.push_back(vec(c.point + side * 2.5 * minor * across));
          axis_colours.push_back(verdict);
        }
      }
      e["lines"].push_back({{"type", 2},           {"pose", identity_pose()}, {"thickness", 0.002}, {"scale_invariant", false},
                            {"points", axes},      {"color", rgba(0.6, 0.6, 0.6, 1.0)}, {"colors", axis_colours},
                            {"indices", json::array()}});
    }
    entities.push_back(std::move(e));
  }
  return {{"deletions", json::array({delete_all(p.time_ns)})}, {"entities", entities}};
}

/// What the replayed core knew at a tick that the outputs do not say.
struct ReplayedTick {
  int32_t phase = 0, action = -1;
  core::Vec3 setpoint = core::Vec3::Zero(), start = core::Vec3::Zero(), goal = core::Vec3::Zero();
};
struct Replayed {
  std::vector<ReplayedTick> ticks;
  /// /scene/potentials updates: the tick each is due at, and the message.
  std::vector<std::pair<std::size_t, json>> potentials;
};

/// The superquadrics the core's potentials are made of at this tick (each enabled obstacle with the
/// action's radius), as a key that changes when any of them changes by 0.1 mm.
std::string potentials_key(const core::ObstacleField& f) {
  std::string key = std::to_string(f.action());
  char buf[96];
  for (int i = 0; i < f.count(); ++i) {
    if (!f.enabled(i)) continue;
    const core::Superquadric& q = f.active_shape(i);
    std::snprintf(buf, sizeof buf, " %d:%.0f,%.0f,%.0f/%.0f,%.0f,%.0f", i, q.centre.x() * 1e4, q.centre.y() * 1e4, q.centre.z() * 1e4,
                  q.semi_axes.x() * 1e4, q.semi_axes.y() * 1e4, q.semi_axes.z() * 1e4);
    key += buf;
  }
  return key;
}

json potentials_update(const core::ObstacleField& f, int64_t time_ns) {
  json entities = json::array();
  for (int i = 0; i < f.count(); ++i) {
    if (!f.enabled(i)) continue;
    json e = entity(time_ns, "base", "potential/" + std::to_string(i));
    e["triangles"].push_back(superquadric_triangles(f.active_shape(i), rgba(1.0, 0.55, 0.1, 0.25)));
    entities.push_back(std::move(e));
  }
  return {{"deletions", json::array({delete_all(time_ns)})}, {"entities", entities}};
}

/// Replays the session through a fresh core (its blobs hold the configuration): the phase, the
/// set-point and the motion's start and goal at each tick, and the potentials when they change.
Replayed replay_for_export(const session::Session& s) {
  Replayed r;
  r.ticks.reserve(s.ticks.size());
  std::string last_key;
  session::replay_session(s, [&](std::size_t k, const core::Controller& c, const core::ControllerOutput& o) {
    r.ticks.push_back({static_cast<int32_t>(o.phase), static_cast<int32_t>(o.action), o.setpoint.position, c.motion_start(), c.motion_goal()});
    std::string key = potentials_key(c.obstacles());
    if (k == 0 || key != last_key) {
      r.potentials.emplace_back(k, potentials_update(c.obstacles(), s.ticks[k].time_ns));
      last_key = std::move(key);
    }
  });
  return r;
}

/// /scene/plan at tick k of a DMP phase's first tick: the set-points of the whole phase as a line
/// (every 10th tick and the last), its start and its goal; at the tick after, an empty update.
json plan_update(const session::Session& s, const Replayed& r, std::size_t k0, std::size_t k1) {
  const int64_t t = s.ticks[k0].time_ns;
  if (k1 <= k0) return {{"deletions", json::array({delete_all(t)})}, {"entities", json::array()}};
  json points = json::array();
  for (std::size_t k = k0; k < k1; k += 10) points.push_back(vec(r.ticks[k].setpoint));
  points.push_back(vec(r.ticks[k1 - 1].setpoint));
  json e = entity(t, "base", "plan/dmp");
  e["lines"].push_back({{"type", 0},        {"pose", identity_pose()}, {"thickness", 0.003}, {"scale_invariant", false},
                        {"points", points}, {"color", rgba(0.2, 0.9, 1.0, 1.0)}, {"colors", json::array()}, {"indices", json::array()}});
  e["spheres"].push_back(sphere(Eigen::Isometry3d(Eigen::Translation3d(r.ticks[k0].start)), 0.012, rgba(1.0, 1.0, 1.0, 0.8)));
  e["spheres"].push_back(sphere(Eigen::Isometry3d(Eigen::Translation3d(r.ticks[k0].goal)), 0.012, rgba(0.2, 0.9, 1.0, 0.8)));
  return {{"deletions", json::array({delete_all(t)})}, {"entities", json::array({e})}};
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
                                                    const std::string& outputs_name, std::ostream& out, const WorldTrace* world) {
  const bool with_outputs = !outputs_name.empty();
  if (with_outputs && outputs.size() != s.ticks.size())
    throw io::InputError(outputs_name, 0, 0, "has " + std::to_string(outputs.size()) + " output lines, the session " +
                                                 std::to_string(s.ticks.size()) + " ticks (expected one line per tick)");
  for (std::size_t k = 0; with_outputs && k < outputs.size(); ++k)
    if (outputs[k].time_ns != s.ticks[k].time_ns)
      throw io::InputError(outputs_name, outputs[k].line, 1,
                           "time " + std::to_string(outputs[k].time_ns) + " ns, the session's tick " + std::to_string(k) +
                               " is at " + std::to_string(s.ticks[k].time_ns) + " ns (outputs of another session?)");
  // A session that holds its controller's configuration is replayed through a fresh core: the
  // potentials and the DMP's path come from there (a refused configuration is an error naming it).
  const bool replayed = s.blobs.count("settings") != 0;
  const Replayed rep = replayed ? replay_for_export(s) : Replayed{};

  mcap::Writer w(out);
  std::map<std::string, uint64_t> counts;
  auto channel = [&](const std::string& topic, const json& schema) {
    const uint16_t id = w.add_schema(schema.at("title").get<std::string>(), "jsonschema", schema.dump());
    counts[topic] = 0;
    return w.add_channel(topic, "json", id);
  };
  const json scene_schema = scene_update_schema();
  const uint16_t tf = channel("/tf", frame_transforms_schema());
  const uint16_t perception = channel("/perception", scene_schema);
  uint16_t controller = 0, decisions = 0, verdict = 0, potentials = 0, plan = 0;
  uint16_t scene = 0, robot = 0, color = 0, depth = 0, calibration = 0;
  if (with_outputs) {
    controller = channel("/controller", controller_schema());
    decisions = channel("/decisions", log_schema());
  }
  if (replayed) {
    potentials = channel("/scene/potentials", scene_schema);
    plan = channel("/scene/plan", scene_schema);
  }
  if (world) {
    scene = channel("/scene", scene_schema);
    robot = channel("/scene/robot", scene_schema);
    color = channel("/camera/color", compressed_image_schema());
    depth = channel("/camera/depth", raw_image_schema());
    calibration = channel("/camera/calibration", camera_calibration_schema());
  }
  if (s.verdict) verdict = channel("/verdict", verdict_schema());
  auto write = [&](uint16_t id, const std::string& topic, int64_t time, const json& message) {
    w.write_message(id, ns(time), ns(time), message.dump());
    ++counts[topic];
  };

  const double major = setting(s, "task.ring_major_radius", 0.03), minor = setting(s, "task.ring_minor_radius", 0.006);
  const double peg_height = setting(s, "obstacles.peg_height", 0.08);
  constexpr double kPegRadius = 0.006;  // the boards' pegs (display only: the session does not record it)
  std::size_t next_percept = 0, next_sample = 0, next_image = 0, next_potentials = 0;
  // Everything recorded by `time`, in time order per topic.
  auto due_until = [&](int64_t time) {
    for (; next_percept < s.percepts.size() && s.percepts[next_percept].time_ns <= time; ++next_percept) {
      const core::Percept& p = s.percepts[next_percept];
      write(perception, "/perception", p.time_ns, perception_update(p, major, minor, peg_height, kPegRadius));
    }
    if (!world) return;
    for (; next_sample < world->samples.size() && world->samples[next_sample].time_ns <= time; ++next_sample) {
      const WorldTrace::Sample& sample = world->samples[next_sample];
      if (next_sample == 0) write(robot, "/scene/robot", sample.time_ns, robot_scene(*world, sample.time_ns));
      write(tf, "/tf", sample.time_ns, world_transforms(*world, sample));
      write(scene, "/scene", sample.time_ns, world_scene(*world, sample));
    }
    for (; next_image < world->images.size() && world->images[next_image].time_ns <= time; ++next_image) {
      const WorldTrace::Image& im = world->images[next_image];
      write(calibration, "/camera/calibration", im.time_ns, camera_calibration(*world, im.time_ns));
      write(color, "/camera/color", im.time_ns, color_image(im));
      write(depth, "/camera/depth", im.time_ns, depth_image(im));
    }
  };
  std::string last_action, last_status;
  std::size_t plan_end = 0;  // the tick after the DMP phase on show (0: none)
  for (std::size_t k = 0; k < s.ticks.size(); ++k) {
    const session::SessionTick& t = s.ticks[k];
    due_until(t.time_ns);
    if (replayed) {
      for (; next_potentials < rep.potentials.size() && rep.potentials[next_potentials].first <= k; ++next_potentials)
        write(potentials, "/scene/potentials", t.time_ns, rep.potentials[next_potentials].second);
      const ReplayedTick& r = rep.ticks[k];
      const bool dmp = r.phase == static_cast<int32_t>(core::MotionPhase::kDmp);
      const bool starts = dmp && (k == 0 || rep.ticks[k - 1].phase != r.phase || rep.ticks[k - 1].action != r.action);
      if (plan_end != 0 && k == plan_end) {
        write(plan, "/scene/plan", t.time_ns, plan_update(s, rep, k, k));  // the phase ended: nothing on show
        plan_end = 0;
      }
      if (starts) {
        std::size_t end = k + 1;
        while (end < rep.ticks.size() && rep.ticks[end].phase == r.phase && rep.ticks[end].action == r.action) ++end;
        write(plan, "/scene/plan", t.time_ns, plan_update(s, rep, k, end));
        plan_end = end < s.ticks.size() ? end : 0;
      }
    }
    json transforms = json::array({{{"timestamp", stamp(t.time_ns)},
                                    {"parent_frame_id", "base"},
                                    {"child_frame_id", "tcp"},
                                    {"translation", vec(t.tcp)},
                                    {"rotation", quat(t.orientation.w(), t.orientation.x(), t.orientation.y(), t.orientation.z())}}});
    if (with_outputs) {
      const OutputRecord& o = outputs[k];
      transforms.push_back({{"timestamp", stamp(t.time_ns)},
                            {"parent_frame_id", "base"},
                            {"child_frame_id", "tcp_setpoint"},
                            {"translation", vec(o.position)},
                            {"rotation", quat(o.qw, o.qx, o.qy, o.qz)}});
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
  due_until(INT64_MAX);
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
