#pragma once
// Building a core::ControllerConfig from the files a user has, without the harness: the task's
// ontology (OWL/XML with SWRL rules: rules, actions, fact thresholds, rings and their colours from
// hasColor), the learned gestures its actions name (DMP JSON, dmps/<gesture>.dmp.json) and a board
// description (YAML: workspace, table, pegs, ring models). The same from texts is what a recorded
// session replays from.
// Set-up code: allocates, and throws io::InputError naming the file (and line) at fault.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "surgauto/core/controller_config.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::config {

/// The texts of the files a controller is configured from, and their names for messages.
struct ControllerTexts {
  std::string ontology;
  std::string ontology_name = "ontology.owx";
  /// Per gesture name (the ontology's data:gesture values): the DMP JSON text, and the file it
  /// came from for messages (default "<name>.dmp.json").
  std::map<std::string, std::string> gestures;
  std::map<std::string, std::string> gesture_files;
};

/// The file of a gesture in a task's DMP folder: dmp_dir + "/" + name + ".dmp.json".
std::string gesture_file(const std::string& dmp_dir, const std::string& name);
/// Reads the ontology at `ontology_path` and every gesture it names from `dmp_dir`. Throws
/// io::InputError naming the file that is missing or unreadable.
ControllerTexts read_controller_texts(const std::string& ontology_path, const std::string& dmp_dir);

/// What the task run adds to the board.
struct TaskOptions {
  /// Colour names in placing order ("red", ...); empty: the order is taken from the first
  /// percept that shows every ring (left to right as the robot sees them).
  std::vector<std::string> sequence;
  int64_t control_period_ns = 1'000'000;  ///< the controller's rate (1 kHz)
};

/// The settings a board and the ontology determine: ring colours (ontology, "data:colour"
/// role), the placing order, the workspace and table (board), peg height and ring tube radius
/// (board; the largest when they differ), the control period; everything else at its default.
core::ControllerSettings settings_for_board(const knowledge::CompiledKnowledge& knowledge, const scene::Board& board,
                                            const TaskOptions& options, const std::string& board_name);

/// Reads the ontology, the gestures it names (from dmp_dir) and the board, and builds the configuration.
core::ControllerConfig load_controller_config(const std::string& ontology_path, const std::string& dmp_dir,
                                              const std::string& board_path, const TaskOptions& options = {});

/// The configuration from the texts and the settings (the DMPs parsed, the ontology compiled; a
/// gesture the ontology names without a text is an io::InputError naming the ontology).
core::ControllerConfig config_from_texts(const ControllerTexts& texts, const core::ControllerSettings& settings);
/// The same with the settings as text (io::format_settings), as a session stores them.
core::ControllerConfig config_from_texts(const ControllerTexts& texts, const std::string& settings_text);

/// Reads a whole file; throws io::InputError naming it when it cannot.
std::string read_file(const std::string& path);

}  // namespace surgauto::config
