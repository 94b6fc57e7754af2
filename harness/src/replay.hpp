#pragma once
// Rebuilding the controller from a session's blobs and replaying the recorded inputs through it.
// Depends on core, io and the knowledge adapter only (no camera, no robot), so that the same
// replay can be built at another optimisation level (tests/loop.cmake: the -O0 replay).
#include <array>
#include <string>
#include <vector>

#include "session.hpp"
#include "surgauto/core/controller.hpp"

namespace surgauto::harness {

/// What the harness sets in the controller beyond the DMPs and the ontology (the "settings" blob).
struct Settings {
  std::array<int32_t, core::kMaxRings> ring_colour{};
  std::array<int8_t, core::kMaxRings> sequence{};
  int ring_count = 0;
  core::Vec3 start = core::Vec3::Zero(), ws_min = core::Vec3::Zero(), ws_max = core::Vec3::Zero();
  double peg_height = 0.08, ring_minor = 0.006, table_height = 0.0;
};
std::string format_settings(const Settings& s);
Settings parse_settings(const std::string& text);

/// The controller configuration from the texts of the two DMP files, the ontology and the settings.
core::ControllerConfig config_from_blobs(const std::string& grasp, const std::string& carry, const std::string& ontology,
                                         const std::string& settings_text);
/// Rebuilds the configuration from a session's blobs (replay): the same bytes as when recorded.
core::ControllerConfig controller_config_from_session(const Session& session);
/// Replays a session through a fresh core; returns one output line per tick.
std::vector<std::string> replay_session(const Session& session);

}  // namespace surgauto::harness
