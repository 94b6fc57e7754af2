#pragma once
// A recorded session (and, if given, its outputs) as an MCAP file for Foxglove: JSON messages
// with the Foxglove JSON schemas (docs/viewing.md lists the channels).
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "surgauto/core/types.hpp"
#include "surgauto/session/session.hpp"
#include "world_trace.hpp"

namespace surgauto::harness {

/// One line of a session's outputs file (session::format_output), the fields the export uses.
struct OutputRecord {
  int64_t line = 0;  ///< its line in the outputs file
  int64_t time_ns = 0;
  std::string status, action;
  int32_t target_ring = -1, target_peg = -1, phase = 0;
  core::Vec3 position = core::Vec3::Zero();
  double qw = 1, qx = 0, qy = 0, qz = 0;
  core::Vec3 linear_velocity = core::Vec3::Zero(), angular_velocity = core::Vec3::Zero();
  int32_t gripper = 0, gripper_event = 0, track_colour = -1, decided_by = -1;
  double gripper_width = 0;
  std::vector<int32_t> fired;
};

/// Parses an outputs text; io::InputError naming `name`, the line and the field.
std::vector<OutputRecord> parse_outputs(const std::string& text, const std::string& name);

/// Writes the MCAP file of a session to `out`; `outputs_name` empty: no outputs (no /controller,
/// /decisions or commanded set-point). The outputs must be one per tick, at the ticks' times (io::InputError
/// naming `outputs_name` otherwise). A session holding its controller's configuration (its blobs) is
/// replayed through a fresh core for the potentials and the DMP's path; `world`, from a live run,
/// adds the robot, the true scene and the camera images. Returns the messages written per topic.
std::map<std::string, uint64_t> export_session_mcap(const session::Session& s, const std::vector<OutputRecord>& outputs,
                                                    const std::string& outputs_name, std::ostream& out,
                                                    const WorldTrace* world = nullptr);

}  // namespace surgauto::harness
