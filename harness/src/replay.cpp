#include "replay.hpp"

#include <sstream>

#include "surgauto/io/dmp_json.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"

namespace surgauto::harness {

std::string format_settings(const Settings& s) {
  std::string out = "ring_count " + std::to_string(s.ring_count) + "\nring_colour";
  for (int i = 0; i < s.ring_count; ++i) out += " " + std::to_string(s.ring_colour[i]);
  out += "\nsequence";
  for (int i = 0; i < s.ring_count; ++i) out += " " + std::to_string(s.sequence[i]);
  auto vec = [&](const char* k, const core::Vec3& v) {
    out += std::string("\n") + k;
    for (int i = 0; i < 3; ++i) { out += ' '; io::append_double(out, v[i]); }
  };
  vec("start", s.start);
  vec("workspace_min", s.ws_min);
  vec("workspace_max", s.ws_max);
  out += "\npeg_height ";
  io::append_double(out, s.peg_height);
  out += "\nring_minor_radius ";
  io::append_double(out, s.ring_minor);
  out += "\ntable_height ";
  io::append_double(out, s.table_height);
  out += "\n";
  return out;
}

Settings parse_settings(const std::string& text) {
  Settings s;
  std::istringstream in(text);
  std::string key;
  auto num = [&](double& v) {
    std::string t;
    in >> t;
    if (!io::parse_double(t, v)) throw io::InputError("settings", 0, 0, "bad number for " + key);
  };
  while (in >> key) {
    if (key == "ring_count") {
      double v;
      num(v);
      s.ring_count = static_cast<int>(v);
      if (s.ring_count < 1 || s.ring_count > core::kMaxRings) throw io::InputError("settings", 0, 0, "ring_count out of range");
    } else if (key == "ring_colour") {
      for (int i = 0; i < s.ring_count; ++i) { double v; num(v); s.ring_colour[i] = static_cast<int32_t>(v); }
    } else if (key == "sequence") {
      for (int i = 0; i < s.ring_count; ++i) { double v; num(v); s.sequence[i] = static_cast<int8_t>(v); }
    } else if (key == "start" || key == "workspace_min" || key == "workspace_max") {
      core::Vec3& v = key == "start" ? s.start : key == "workspace_min" ? s.ws_min : s.ws_max;
      for (int i = 0; i < 3; ++i) num(v[i]);
    } else if (key == "peg_height") {
      num(s.peg_height);
    } else if (key == "ring_minor_radius") {
      num(s.ring_minor);
    } else if (key == "table_height") {
      num(s.table_height);
    } else {
      throw io::InputError("settings", 0, 0, "unknown setting '" + key + "'");
    }
  }
  return s;
}

core::ControllerConfig config_from_blobs(const std::string& grasp, const std::string& carry, const std::string& ontology,
                                         const std::string& settings_text) {
  core::ControllerConfig c;
  c.grasp_dmp = io::parse_dmp(grasp, "MoveAndGrasp.dmp.json").model;
  c.carry_dmp = io::parse_dmp(carry, "CarryAndLeave.dmp.json").model;
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(ontology, "ontology.owx"));
  c.rules = k.table;
  c.thresholds = k.thresholds;  // the fact thresholds come from the ontology's datatype restrictions
  const Settings s = parse_settings(settings_text);
  c.ring_count = s.ring_count;
  c.ring_colour = s.ring_colour;
  c.sequence = s.sequence;
  c.start_position = s.start;
  c.workspace_min = s.ws_min;
  c.workspace_max = s.ws_max;
  c.peg_height = s.peg_height;
  c.ring_minor_radius = s.ring_minor;
  c.table_height = s.table_height;
  return c;
}

core::ControllerConfig controller_config_from_session(const Session& s) {
  for (const char* k : {"MoveAndGrasp.dmp.json", "CarryAndLeave.dmp.json", "ontology.owx", "settings"})
    if (!s.blobs.count(k)) throw io::InputError("session", 0, 0, std::string("the session has no '") + k + "' blob");
  return config_from_blobs(s.blobs.at("MoveAndGrasp.dmp.json"), s.blobs.at("CarryAndLeave.dmp.json"),
                           s.blobs.at("ontology.owx"), s.blobs.at("settings"));
}

std::vector<std::string> replay_session(const Session& session) {
  const core::ControllerConfig cfg = controller_config_from_session(session);
  core::Controller controller;
  const core::Status s = controller.configure(cfg);
  if (s != core::Status::kOk) throw io::InputError("session", 0, 0, std::string("controller configuration rejected: ") + core::status_name(s));
  std::vector<std::string> out;
  out.reserve(session.ticks.size());
  core::ControllerInput in;
  core::ControllerOutput o;
  for (const auto& t : session.ticks) {
    in.tick = t.tick;
    in.robot = core::RobotState{};
    in.robot.time_ms = t.tick;
    in.robot.tcp_position = t.tcp;
    in.robot.gripper_width = t.gripper_width;
    in.robot.gripper_grasped = t.grasped;
    if (t.percept >= 0) in.percept = session.percepts[static_cast<std::size_t>(t.percept)];
    else in.percept = core::Percept{};
    controller.step(in, o);
    out.push_back(format_output(o));
  }
  return out;
}

}  // namespace surgauto::harness
