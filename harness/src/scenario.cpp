#include "scenario.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"
#include "surgauto/io/settings_text.hpp"
#include "surgauto/scene/yaml_reader.hpp"

namespace surgauto::harness {
namespace {

using Ctx = scene::YamlReader;

int colour_id(const Ctx& ctx, const YAML::Node& n, const std::string& key) {
  return static_cast<int>(ctx.colour(n, key));
}

Fault parse_fault(const YAML::Node& f, const Ctx& ctx) {
  Fault out;
  out.line = f.Mark().line + 1;
  if (!f.IsMap() || !f["type"]) ctx.fail(f, "fault: needs a type");
  const std::string type = f["type"].as<std::string>();
  if (type == "drop_ring") {
    out.kind = FaultKind::kDropRing;
    ctx.keys(f, "fault drop_ring", {"type", "at", "carry_fraction", "ring", "count"});
    if (f["at"]) out.at = ctx.number(f["at"], "at", 0, 3600);
    if (f["carry_fraction"]) out.carry_fraction = ctx.number(f["carry_fraction"], "carry_fraction", 0, 1);
    if ((out.at >= 0) == (out.carry_fraction >= 0)) ctx.fail(f, "fault drop_ring: give exactly one of at, carry_fraction");
  } else if (type == "move_ring") {
    out.kind = FaultKind::kMoveRing;
    ctx.keys(f, "fault move_ring", {"type", "at", "approach_fraction", "ring", "by"});
    if (f["at"]) out.at = ctx.number(f["at"], "at", 0, 3600);
    if (f["approach_fraction"]) out.approach_fraction = ctx.number(f["approach_fraction"], "approach_fraction", 0, 1);
    if ((out.at >= 0) == (out.approach_fraction >= 0)) ctx.fail(f, "fault move_ring: give exactly one of at, approach_fraction");
    if (!f["by"] || !f["by"].IsSequence() || f["by"].size() != 2) ctx.fail(f, "fault move_ring: by: expected [dx, dy]");
    out.by = Eigen::Vector2d(ctx.number(f["by"][0], "by", -0.3, 0.3), ctx.number(f["by"][1], "by", -0.3, 0.3));
  } else if (type == "drop_frames" || type == "late_frames") {
    out.kind = type == "drop_frames" ? FaultKind::kDropFrames : FaultKind::kLateFrames;
    if (out.kind == FaultKind::kDropFrames) ctx.keys(f, "fault " + type, {"type", "from", "to"});
    else ctx.keys(f, "fault " + type, {"type", "from", "to", "delay_ms"});
    if (!f["from"] || !f["to"]) ctx.fail(f, "fault " + type + ": needs from and to");
    out.from = ctx.number(f["from"], "from", 0, 3600);
    out.to = ctx.number(f["to"], "to", 0, 3600);
    if (!(out.to > out.from)) ctx.fail(f, "fault " + type + ": to must be after from");
    if (out.kind == FaultKind::kLateFrames) {
      if (!f["delay_ms"]) ctx.fail(f, "fault late_frames: needs delay_ms");
      out.delay_ms = ctx.integer(f["delay_ms"], "delay_ms", 1, 10000);
    }
  } else if (type == "missed_cycles") {
    out.kind = FaultKind::kMissedCycles;
    ctx.keys(f, "fault missed_cycles", {"type", "from", "to", "every", "length"});
    if (!f["from"] || !f["to"] || !f["every"]) ctx.fail(f, "fault missed_cycles: needs from, to and every");
    out.from = ctx.number(f["from"], "from", 0, 3600);
    out.to = ctx.number(f["to"], "to", 0, 3600);
    if (!(out.to > out.from)) ctx.fail(f, "fault missed_cycles: to must be after from");
    out.every = ctx.integer(f["every"], "every", 2, 1000);
    if (f["length"]) out.length = ctx.integer(f["length"], "length", 1, 15);
    if (out.length >= out.every) ctx.fail(f, "fault missed_cycles: length must be below every (some cycles must run)");
  } else if (type == "miss_grasp") {
    out.kind = FaultKind::kMissGrasp;
    ctx.keys(f, "fault miss_grasp", {"type", "ring", "count"});
  } else {
    ctx.fail(f["type"], "fault: unknown type '" + type + "' (drop_ring, move_ring, drop_frames, late_frames, missed_cycles, miss_grasp)");
  }
  if (f["ring"]) out.ring = colour_id(ctx, f["ring"], "ring");
  if (f["count"]) out.count = ctx.integer(f["count"], "count", 1, 100);
  return out;
}

// The `robot:` mapping: paths relative to the scenario file; the links are checked by loading the
// URDF (its error, then, names the scenario line too).
RobotDescription parse_robot(const YAML::Node& r, const Ctx& ctx, const std::string& name) {
  ctx.keys(r, "robot", {"urdf", "skip", "base_link", "tcp_link", "tcp_offset", "package_path"});
  const std::filesystem::path dir = std::filesystem::path(name).parent_path();
  auto path = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar() || n.Scalar().empty()) ctx.fail(n, key + ": expected a path");
    const std::filesystem::path p(n.Scalar());
    return (p.is_relative() ? std::filesystem::absolute(dir / p) : p).lexically_normal().string();
  };
  auto link = [&](const YAML::Node& n, const std::string& key) {
    if (!n.IsScalar() || n.Scalar().empty()) ctx.fail(n, key + ": expected a link name");
    return n.Scalar();
  };
  RobotDescription d;
  if (r["urdf"]) d.urdf = path(r["urdf"], "robot.urdf");
  if (r["skip"]) d.skip = path(r["skip"], "robot.skip");
  if (r["base_link"]) d.base_link = link(r["base_link"], "robot.base_link");
  if (r["tcp_link"]) d.tcp_link = link(r["tcp_link"], "robot.tcp_link");
  if (const auto o = r["tcp_offset"]) {
    if (!o.IsSequence()) ctx.fail(o, "robot.tcp_offset: expected [x, y, z] or [x, y, z, qw, qx, qy, qz]");
    std::vector<double> v;
    for (const auto& x : o) v.push_back(ctx.number(x, "robot.tcp_offset"));
    Eigen::Isometry3d t;
    std::string why;
    if (!robot::tcp_offset_from(v, t, why)) ctx.fail(o, "robot.tcp_offset: " + why);
    d.tcp_offset = v;
  }
  if (const auto p = r["package_path"]) {
    if (p.IsScalar()) {
      d.package_paths.push_back(path(p, "robot.package_path"));
    } else {
      if (!p.IsSequence()) ctx.fail(p, "robot.package_path: expected a path or a list of paths");
      for (const auto& x : p) d.package_paths.push_back(path(x, "robot.package_path"));
    }
  }
  try {
    const robot::RobotModel model = load_robot(d, robot::default_fixtures_dir());
    if (!d.skip.empty()) (void)load_robot_skip(d, model, robot::default_fixtures_dir());
  } catch (const io::InputError& e) {
    ctx.fail(r, std::string("robot: ") + e.what());
  }
  return d;
}

}  // namespace

Scenario paper_scenario() {
  Scenario s;
  s.name = "paper";
  s.board = scene::paper_board();
  s.sequence = {static_cast<int>(scene::Colour::kRed), static_cast<int>(scene::Colour::kBlue),
                static_cast<int>(scene::Colour::kGreen)};
  return s;
}

namespace {

Scenario parse_scenario_yaml(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw io::InputError(name, e.mark.line + 1, e.mark.column + 1, "YAML syntax: " + e.msg);
  }
  const Ctx ctx{name};
  if (!root.IsMap())  // an empty document has no mark: its top level is line 1
    throw io::InputError(name, root.Mark().line >= 0 ? root.Mark().line + 1 : 1, root.Mark().column >= 0 ? root.Mark().column + 1 : 1,
                         "expected a mapping at the top level");
  ctx.keys(root, "scenario", {"board", "sequence", "rates", "seeds", "time_limit", "perception", "faults", "robot", "settings"});
  if (!root["board"]) ctx.fail(root, "scenario: needs a board");
  Scenario s;
  s.name = std::filesystem::path(name).stem().string();
  s.board = scene::parse_board(text, name);
  if (s.board.rings.empty()) ctx.fail(root["board"], "board: needs at least one ring");
  for (const auto& r : s.board.rings) {
    // Its peg: its target's, else the one of its colour; on a board of named pegs the task's
    // ontology names it (apply_task_goals).
    bool has_peg = r.target ? scene::peg_in_slot(s.board, *r.target) != nullptr : scene::pegs_of_colour(s.board, r.colour) > 0;
    for (const auto& p : s.board.pegs) has_peg = has_peg || (!r.target && !p.name.empty());
    if (!has_peg) ctx.fail(root["board"], std::string("board: the ") + scene::colour_name(r.colour) + " ring has no peg");
  }
  if (const auto seq = root["sequence"]) {
    if (!seq.IsSequence()) ctx.fail(seq, "sequence: expected a list of colours");
    for (const auto& c : seq) {
      const int col = colour_id(ctx, c, "sequence");
      bool known = false;
      for (const auto& r : s.board.rings) known = known || static_cast<int>(r.colour) == col;
      if (!known) ctx.fail(c, "sequence: there is no " + c.Scalar() + " ring on the board");
      for (int prev : s.sequence)
        if (prev == col) ctx.fail(c, "sequence: " + c.Scalar() + " appears twice");
      s.sequence.push_back(col);
    }
    if (s.sequence.size() != s.board.rings.size()) ctx.fail(seq, "sequence: must list every ring once");
  } else {
    for (const auto& r : s.board.rings) s.sequence.push_back(static_cast<int>(r.colour));
  }
  if (const auto r = root["rates"]) {
    ctx.keys(r, "rates", {"robot_hz", "camera_hz", "physics_step_s"});
    if (r["robot_hz"]) s.robot_hz = ctx.integer(r["robot_hz"], "rates.robot_hz", 250, 4000);
    if (r["camera_hz"]) s.camera_hz = ctx.integer(r["camera_hz"], "rates.camera_hz", 1, 90);
    if (r["physics_step_s"]) s.physics_step_s = ctx.number(r["physics_step_s"], "rates.physics_step_s", kMinPhysicsStep_s, kMaxPhysicsStep_s);
  }
  if (const auto sd = root["seeds"]) {
    ctx.keys(sd, "seeds", {"camera", "ik"});
    if (sd["camera"]) s.camera_seed = static_cast<uint64_t>(ctx.number(sd["camera"], "seeds.camera", 0, 9e15));
    if (sd["ik"]) s.ik_seed = static_cast<uint64_t>(ctx.number(sd["ik"], "seeds.ik", 0, 9e15));
  }
  if (root["time_limit"]) s.time_limit = ctx.number(root["time_limit"], "time_limit", 1, 3600);
  if (const auto p = root["perception"]) {
    ctx.keys(p, "perception", {"full_every"});
    if (p["full_every"]) s.full_perception_every = ctx.integer(p["full_every"], "perception.full_every", 1, 100);
  }
  if (const auto fs = root["faults"]) {
    if (!fs.IsSequence()) ctx.fail(fs, "faults: expected a list");
    for (const auto& f : fs) s.faults.push_back(parse_fault(f, ctx));
  }
  if (const auto r = root["robot"]) s.robot = parse_robot(r, ctx, name);
  if (const auto st = root["settings"]) {
    if (!st.IsMap()) ctx.fail(st, "settings: expected a mapping of setting names to values");
    for (const auto& kv : st) {
      SettingOverride o;
      o.name = kv.first.as<std::string>();
      o.line = kv.first.Mark().line + 1;
      if (kv.second.IsScalar()) {
        o.value = kv.second.Scalar();
      } else if (kv.second.IsSequence()) {
        for (const auto& e : kv.second) {
          if (!e.IsScalar()) ctx.fail(e, "settings: " + o.name + ": expected numbers");
          o.value += (o.value.empty() ? "" : " ") + e.Scalar();
        }
      } else {
        ctx.fail(kv.second, "settings: " + o.name + ": expected a value or a list of numbers");
      }
      s.settings.push_back(o);
    }
    // Checked now, against the defaults, so the error names this file and line.
    core::ControllerSettings check{};
    apply_settings(s.settings, check, name);
  }
  return s;
}

}  // namespace

void apply_settings(const std::vector<SettingOverride>& overrides, core::ControllerSettings& settings, const std::string& where) {
  if (overrides.empty()) return;
  std::string text = io::format_settings(settings);
  for (const SettingOverride& o : overrides) {
    const std::string key = o.name + " ";
    std::size_t at = text.rfind("\n" + key);
    at = text.compare(0, key.size(), key) == 0 ? 0 : (at == std::string::npos ? at : at + 1);
    if (o.name.empty() || o.name.find_first_of(" \t\n") != std::string::npos || at == std::string::npos)
      throw io::InputError(where, o.line, 0, "settings: unknown setting '" + o.name + "' (the names are those of a session's settings, e.g. obstacles.hand_radius)");
    const std::size_t end = text.find('\n', at);
    text.replace(at, end - at, key + o.value);
  }
  try {
    settings = io::parse_settings(text, "settings");
  } catch (const io::InputError& e) {
    std::string msg = e.what();  // "settings:LINE: what": the line is of the settings text, not the user's
    if (const std::size_t c = msg.find(": "); c != std::string::npos) msg = msg.substr(c + 2);
    std::string which;
    for (const SettingOverride& o : overrides) which += (which.empty() ? "" : ", ") + o.name;
    throw io::InputError(where, overrides.size() == 1 ? overrides[0].line : 0, 0,
                         "settings (" + which + "): " + msg);
  }
}

SettingOverride parse_setting_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 >= text.size())
    throw io::InputError("--set", 0, 0, "expected NAME=VALUE, got '" + text + "'");
  SettingOverride o;
  o.name = text.substr(0, eq);
  o.value = text.substr(eq + 1);
  for (char& c : o.value)
    if (c == ',') c = ' ';
  return o;
}

Scenario parse_scenario(const std::string& text, const std::string& name) {
  try {
    return parse_scenario_yaml(text, name);
  } catch (const YAML::Exception& e) {  // e.g. a key that is not a scalar
    throw io::InputError(name, e.mark.line >= 0 ? e.mark.line + 1 : 0, e.mark.column >= 0 ? e.mark.column + 1 : 0,
                         "YAML: " + e.msg);
  }
}

Scenario load_scenario(const std::string& path) {
  return parse_scenario(io::read_input_file(path), path);
}

}  // namespace surgauto::harness

#include "surgauto/io/number_format.hpp"

namespace surgauto::harness {

std::string format_scenario(const Scenario& s) {
  auto num = [](double v) { return io::format_double(v); };
  auto colour = [](int c) { return std::string(scene::colour_name(static_cast<scene::Colour>(c))); };
  std::string out = "# scenario " + s.name + " (re-run: surgauto run THIS_FILE)\n";
  out += scene::format_board(s.board);
  out += "sequence: [";
  for (std::size_t i = 0; i < s.sequence.size(); ++i) out += (i ? ", " : "") + colour(s.sequence[i]);
  out += "]\n";
  out += "rates: {robot_hz: " + std::to_string(s.robot_hz) + ", camera_hz: " + std::to_string(s.camera_hz) +
         (s.physics_step_s != 0 ? ", physics_step_s: " + num(s.physics_step_s) : std::string()) + "}\n";
  out += "seeds: {camera: " + std::to_string(s.camera_seed) + ", ik: " + std::to_string(s.ik_seed) + "}\n";
  out += "time_limit: " + num(s.time_limit) + "\n";
  out += "perception: {full_every: " + std::to_string(s.full_perception_every) + "}\n";
  if (!s.robot.is_default()) {
    auto quoted = [](const std::string& text) {
      std::string q = "\"";
      for (char c : text) {
        if (c == '"' || c == '\\') q += '\\';
        q += c;
      }
      return q + "\"";
    };
    const RobotDescription& r = s.robot;
    out += "robot:\n";
    if (!r.urdf.empty()) out += "  urdf: " + quoted(r.urdf) + "\n";
    if (!r.skip.empty()) out += "  skip: " + quoted(r.skip) + "\n";
    out += "  base_link: " + quoted(r.base_link) + "\n";
    out += "  tcp_link: " + quoted(r.tcp_link) + "\n";
    if (!r.tcp_offset.empty()) {
      out += "  tcp_offset: [";
      for (std::size_t i = 0; i < r.tcp_offset.size(); ++i) out += (i ? ", " : "") + num(r.tcp_offset[i]);
      out += "]\n";
    }
    if (!r.package_paths.empty()) {
      out += "  package_path: [";
      for (std::size_t i = 0; i < r.package_paths.size(); ++i) out += (i ? ", " : "") + quoted(r.package_paths[i]);
      out += "]\n";
    }
  }
  if (!s.settings.empty()) {
    out += "settings:\n";
    for (const SettingOverride& o : s.settings) {
      if (o.value.find(' ') == std::string::npos) {
        out += "  " + o.name + ": " + o.value + "\n";
      } else {
        std::string v = o.value;
        for (std::size_t p = v.find(' '); p != std::string::npos; p = v.find(' ', p + 2)) v.replace(p, 1, ", ");
        out += "  " + o.name + ": [" + v + "]\n";
      }
    }
  }
  if (!s.faults.empty()) out += "faults:\n";
  for (const Fault& f : s.faults) {
    std::string line;
    const std::string ring = f.ring >= 0 ? ", ring: " + colour(f.ring) : "";
    switch (f.kind) {
      case FaultKind::kDropRing:
        line = "{type: drop_ring" + ring + (f.at >= 0 ? ", at: " + num(f.at) : ", carry_fraction: " + num(f.carry_fraction)) +
               ", count: " + std::to_string(f.count) + "}";
        break;
      case FaultKind::kMoveRing:
        line = "{type: move_ring" + ring + (f.at >= 0 ? ", at: " + num(f.at) : ", approach_fraction: " + num(f.approach_fraction)) +
               ", by: [" + num(f.by.x()) + ", " + num(f.by.y()) + "]}";
        break;
      case FaultKind::kDropFrames:
        line = "{type: drop_frames, from: " + num(f.from) + ", to: " + num(f.to) + "}";
        break;
      case FaultKind::kLateFrames:
        line = "{type: late_frames, from: " + num(f.from) + ", to: " + num(f.to) + ", delay_ms: " + std::to_string(f.delay_ms) + "}";
        break;
      case FaultKind::kMissedCycles:
        line = "{type: missed_cycles, from: " + num(f.from) + ", to: " + num(f.to) + ", every: " + std::to_string(f.every) +
               ", length: " + std::to_string(f.length) + "}";
        break;
      case FaultKind::kMissGrasp:
        line = "{type: miss_grasp" + ring + ", count: " + std::to_string(f.count) + "}";
        break;
    }
    out += "  - " + line + "\n";
  }
  return out;
}

}  // namespace surgauto::harness
