#pragma once
// Rebuilding the controller from a session's blobs and replaying the recorded inputs through it.
// Depends on core, io, config and the knowledge adapter only (no camera, no robot), so that the
// same replay can be built at another optimisation level (tests/golden: the -O0 replay).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/session/session.hpp"

namespace surgauto::session {

/// The blobs a session stores for its controller: each gesture's DMP file ("<name>.dmp.json"), the ontology and the
/// settings text (io::format_settings).
void put_config_blobs(Session& session, const config::ControllerTexts& texts, const core::ControllerSettings& settings);
/// Rebuilds the configuration from a session's blobs (replay): the same bytes as when recorded.
core::ControllerConfig controller_config_from_session(const Session& session);
/// The texts a session holds: its ontology and every "<gesture>.dmp.json" blob.
config::ControllerTexts controller_texts_from_session(const Session& session);
/// The names of the session ontology's actions, by index (what format_output prints).
std::vector<std::string> session_action_names(const Session& session);
/// Replays a session through a fresh core; returns one output line per tick. Throws
/// io::InputError when a replayed tick's clock differs from the recorded one.
std::vector<std::string> replay_session(const Session& session);
/// The same replay, handing each tick's controller (after its step) and output to `each`, with the
/// tick's index: what the state behind the outputs was (the export's potentials and motion goal).
void replay_session(const Session& session,
                    const std::function<void(std::size_t tick, const core::Controller& controller, const core::ControllerOutput& out)>& each);

/// Where two output texts first differ: line (1-based, 0 when equal), the field's name and both
/// values; `more` says which text has more lines when one is a prefix of the other.
struct OutputDiff {
  std::size_t line = 0;
  std::string field, replay_value, golden_value, tick;
  std::string message;  ///< one line for people, "" when equal
};
OutputDiff compare_outputs(const std::vector<std::string>& replay, const std::string& golden_text);

}  // namespace surgauto::session
