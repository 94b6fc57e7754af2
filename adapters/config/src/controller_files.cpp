// The controller configuration from files (controller_files.hpp).
#include "surgauto/config/controller_files.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "surgauto/io/dmp_json.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"
#include "surgauto/io/settings_text.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"

namespace surgauto::config {

std::string read_file(const std::string& path) {
  return io::read_input_file(path);
}

core::ControllerSettings settings_for_board(const knowledge::CompiledKnowledge& k, const scene::Board& board,
                                            const TaskOptions& options, const std::string& board_name) {
  core::ControllerSettings s;
  const int n = static_cast<int>(k.ring_names.size());
  if (n < 1 || n > core::kMaxRings)
    throw io::InputError(board_name, 0, 0, "the ontology has " + std::to_string(n) + " rings (1 .. " + std::to_string(core::kMaxRings) + ")");
  s.task.ring_count = n;
  for (int i = 0; i < n; ++i) {
    const std::string& cname = i < static_cast<int>(k.ring_colours.size()) ? k.ring_colours[static_cast<std::size_t>(i)] : "";
    if (cname.empty())
      throw io::InputError(board_name, 0, 0, "the ontology gives ring " + k.ring_names[static_cast<std::size_t>(i)] +
                                                 " no colour (an object property with surgautoRole 'data:colour', e.g. hasColor)");
    const auto c = scene::colour_from_name(cname);
    if (!c) throw io::InputError(board_name, 0, 0, "ring " + k.ring_names[static_cast<std::size_t>(i)] + " has colour '" + cname +
                                                       "', which perception does not know (red, green, blue, yellow, cyan, magenta, purple)");
    s.task.ring_colour[static_cast<std::size_t>(i)] = static_cast<int32_t>(*c);
    // Its target peg of each stage (hasTargetPeg, then data:target_peg:2 ...), by the slot perception
    // reports it in: the board's peg of the same name, else the board's one peg of its colour.
    s.task.stage_count = k.table.stage_count;
    for (int st = 0; st < k.table.stage_count && st < core::kMaxStages; ++st) {
      const int peg = core::peg_in(k.table, st, i);
      const std::string pname = peg >= 0 && peg < static_cast<int>(k.peg_colours.size()) ? k.peg_colours[static_cast<std::size_t>(peg)] : "";
      const std::string peg_name = peg >= 0 && peg < static_cast<int>(k.peg_names.size()) ? k.peg_names[static_cast<std::size_t>(peg)] : "?";
      if (pname.empty())
        throw io::InputError(board_name, 0, 0, "the ontology gives peg " + peg_name + " no colour (the data:colour property, e.g. hasColor)");
      const auto pc = scene::colour_from_name(pname);
      if (!pc) throw io::InputError(board_name, 0, 0, "peg " + peg_name + " has colour '" + pname +
                                                        "', which perception does not know (red, green, blue, yellow, cyan, magenta, purple)");
      int slot = scene::slot_of_peg_name(board, peg_name);
      if (slot >= 0 && scene::peg_in_slot(board, slot)->colour != *pc)
        throw io::InputError(board_name, 0, 0, "peg " + peg_name + " is " + pname + " in the ontology and " +
                                                   scene::colour_name(scene::peg_in_slot(board, slot)->colour) + " on the board");
      if (slot < 0) slot = scene::slot_of_peg(board, pname);
      if (slot < 0 || !scene::peg_in_slot(board, slot))
        throw io::InputError(board_name, 0, 0, scene::pegs_of_colour(board, *pc) > 1
                                                   ? "peg " + peg_name + " of the ontology: the board has " +
                                                         std::to_string(scene::pegs_of_colour(board, *pc)) + " " + pname +
                                                         " pegs and none named " + peg_name
                                                   : "the board has no " + pname + " peg (the ontology's " + peg_name + ")");
      if (st == 0) s.task.peg_colour[static_cast<std::size_t>(i)] = static_cast<int32_t>(slot);
      else s.task.later_peg_colour[static_cast<std::size_t>(st - 1)][static_cast<std::size_t>(i)] = static_cast<int32_t>(slot);
    }
  }
  // The board's rings, when it lists them (a simulated board), are the ontology's.
  if (!board.rings.empty()) {
    if (static_cast<int>(board.rings.size()) != n)
      throw io::InputError(board_name, 0, 0, "the board has " + std::to_string(board.rings.size()) + " rings, the ontology " + std::to_string(n));
    for (const auto& r : board.rings)
      if (std::find(s.task.ring_colour.begin(), s.task.ring_colour.begin() + n, static_cast<int32_t>(r.colour)) ==
          s.task.ring_colour.begin() + n)
        throw io::InputError(board_name, 0, 0, std::string("the board has a ") + scene::colour_name(r.colour) + " ring, the ontology none");
  }
  if (options.sequence.empty()) {
    s.task.sequence_from_percept = true;
    for (int i = 0; i < core::kMaxRings; ++i) s.task.sequence[static_cast<std::size_t>(i)] = i;
  } else {
    if (static_cast<int>(options.sequence.size()) != n)
      throw io::InputError(board_name, 0, 0, "the sequence names " + std::to_string(options.sequence.size()) + " rings, the task has " + std::to_string(n));
    for (int i = 0; i < n; ++i) {
      const auto c = scene::colour_from_name(options.sequence[static_cast<std::size_t>(i)]);
      int idx = -1;
      for (int j = 0; j < n && c; ++j)
        if (s.task.ring_colour[static_cast<std::size_t>(j)] == static_cast<int32_t>(*c)) idx = j;
      if (idx < 0) throw io::InputError(board_name, 0, 0, "the sequence names '" + options.sequence[static_cast<std::size_t>(i)] + "', which is no ring of the task");
      s.task.sequence[static_cast<std::size_t>(i)] = idx;
    }
  }
  s.control_period_ns = options.control_period_ns;
  s.limits.workspace_min = board.workspace_min;
  s.limits.workspace_max = board.workspace_max;
  s.limits.table_height = board.table_height;
  double peg_height = 0, minor = 0;
  for (const auto& p : board.pegs) peg_height = std::max(peg_height, p.height);
  for (const auto& r : board.rings) minor = std::max(minor, r.minor_radius);
  if (peg_height > 0) s.obstacles.peg_height = peg_height;
  if (minor > 0) s.task.ring_minor_radius = minor;
  for (int i = 0; i < n; ++i)
    for (const auto& r : board.rings)
      if (static_cast<int32_t>(r.colour) == s.task.ring_colour[static_cast<std::size_t>(i)]) s.task.ring_major_radius[static_cast<std::size_t>(i)] = r.major_radius;
  return s;
}

std::string gesture_file(const std::string& dmp_dir, const std::string& name) { return dmp_dir + "/" + name + ".dmp.json"; }

ControllerTexts read_controller_texts(const std::string& ontology_path, const std::string& dmp_dir) {
  ControllerTexts t;
  t.ontology = read_file(ontology_path);
  t.ontology_name = ontology_path;
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(t.ontology, t.ontology_name));
  for (const std::string& g : k.gesture_names) {
    const std::string path = gesture_file(dmp_dir, g);
    t.gestures[g] = read_file(path);
    t.gesture_files[g] = path;
  }
  return t;
}

core::ControllerConfig config_from_texts(const ControllerTexts& t, const core::ControllerSettings& settings) {
  core::ControllerConfig c;
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(t.ontology, t.ontology_name));
  for (std::size_t g = 0; g < k.gesture_names.size(); ++g) {
    const std::string& name = k.gesture_names[g];
    const auto it = t.gestures.find(name);
    if (it == t.gestures.end())
      throw io::InputError(t.ontology_name, 0, 0, "the ontology's gesture '" + name + "' has no DMP (" + name + ".dmp.json)");
    const auto f = t.gesture_files.find(name);
    c.gestures[g] = io::parse_dmp(it->second, f != t.gesture_files.end() ? f->second : name + ".dmp.json").model;
  }
  c.gesture_count = static_cast<int32_t>(k.gesture_names.size());
  c.rules = k.table;
  c.thresholds = k.thresholds;  // the fact thresholds come from the ontology's datatype restrictions
  c.settings = settings;
  return c;
}

core::ControllerConfig config_from_texts(const ControllerTexts& t, const std::string& settings_text) {
  return config_from_texts(t, io::parse_settings(settings_text, "settings"));
}

core::ControllerConfig load_controller_config(const std::string& ontology_path, const std::string& dmp_dir,
                                              const std::string& board_path, const TaskOptions& options) {
  const ControllerTexts t = read_controller_texts(ontology_path, dmp_dir);
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(t.ontology, t.ontology_name));
  const scene::Board board = scene::load_board(board_path);
  return config_from_texts(t, settings_for_board(k, board, options, board_path));
}

}  // namespace surgauto::config
