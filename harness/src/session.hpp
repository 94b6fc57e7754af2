#pragma once
// Recorded sessions: every tick's core inputs (and, separately, outputs), in text whose numbers
// round-trip exactly, so that a replay through a fresh core is a bit-for-bit check.
//
// Session file (README.md, "Session files"), one record per line:
//   surgauto-session 1
//   blob <name> <bytes>\n<bytes of text>       the DMP files, the ontology, the controller settings
//   P <index> <time_ms> <missing> <tracked_colour> <tracking_valid> <distance_px>
//     then 4 ring slots: <found> <colour> cx cy cz ax ay az gx gy gz <points> <fit_rms>
//     then 4 peg slots:  <found> <colour> tx ty tz
//   T <tick> <percept index> <tcp x> <tcp y> <tcp z> <gripper width> <grasped>
// Output file: one line per tick (format_output()). Files ending in .zst are zstd-compressed.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "surgauto/core/controller.hpp"

namespace surgauto::harness {

struct SessionTick {
  int64_t tick = 0;
  int32_t percept = -1;  ///< index into Session::percepts, -1: none yet
  core::Vec3 tcp = core::Vec3::Zero();
  double gripper_width = 0;
  bool grasped = false;
};

struct Session {
  std::map<std::string, std::string> blobs;  ///< "MoveAndGrasp.dmp.json", "ontology.owx", "settings.yaml"
  std::vector<core::Percept> percepts;
  std::vector<SessionTick> ticks;
};

std::string format_session(const Session& s);
Session parse_session(const std::string& text, const std::string& name);
/// One output line (no newline): tick status action ring peg phase sx sy sz yaw gripper width track
/// decided_by fired(comma list or -) clamped.
std::string format_output(const core::ControllerOutput& o);

/// Reads a file (zstd-decompressed when it ends in .zst); throws io::InputError.
std::string read_text(const std::string& path);
/// Writes a file (zstd level 19 when it ends in .zst); throws io::InputError.
void write_text(const std::string& path, const std::string& text);

}  // namespace surgauto::harness
