#pragma once
// Recorded sessions: every tick's core inputs (and, separately, outputs), in text whose numbers
// round-trip exactly, so that a replay through a fresh core is a bit-for-bit check.
//
// Session file (README.md, "Formats"), one record per line:
//   surgauto-session 5      (4, with kLegacySlots = 4 ring and peg slots and no slot counts; 3, also without
//                            the verdict; 2, also without <partial>: all read too)
//   blob <name> <bytes>\n<bytes of text>   the DMP files, the ontology, the controller settings
//                                          (io::format_settings: every setting that reaches the core)
//   P <index> <time_ns> <scene_time_ns> <missing> <tracked_colour> <tracking_valid> <distance_px>
//     then <ring slots n> and n ring slots (n <= kMaxRings: the slots after the last used one are
//     left out and read as empty): <found> <colour> cx cy cz ax ay az gx gy gz <points> <fit_rms> <partial>
//       <candidate count> and kMaxGraspCandidates times: px py pz heading <checked> <reachable>
//     then <peg slots m> and m peg slots (m <= kMaxPegs, the same way): <found> <colour> tx ty tz
//   T <time_ns> <period_ns> <percept index> <tcp x y z> <tcp qw qx qy qz> <gripper width> <grasped>
//   V <final status> <rings placed> <collisions> <ring count>   the simulator's verdict, after every T
//   R <colour> cx cy cz ax ay az <on its peg>                     ring count times, right after V
// The time of a T record is the controller's clock at that tick (the sum of the periods after
// the first); a replay feeds period_ns and checks the clock it gets.
// The verdict (optional, last) is what the simulator saw when the run ended, not the core's
// belief: the final ring poses of the simulated board, which rings it counted threaded on the
// peg of their colour, and the arm and hand contacts it counted. Replay does not read it.
// Output file: one line per tick (format_output()). Files ending in .zst are zstd-compressed.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "surgauto/core/controller.hpp"

namespace surgauto::session {

struct SessionTick {
  int64_t time_ns = 0;    ///< the controller's clock at this tick
  int64_t period_ns = 0;  ///< what the tick gave the controller
  int32_t percept = -1;   ///< index into Session::percepts, -1: none yet
  core::Vec3 tcp = core::Vec3::Zero();
  core::Quat orientation = core::Quat::Identity();
  double gripper_width = 0;
  bool grasped = false;
};

/// One ring of the simulated board when the run ended.
struct VerdictRing {
  int32_t colour = 0;                     ///< core colour id (kColourRed ...)
  core::Vec3 centre = core::Vec3::Zero(); ///< centre of the torus, m
  core::Vec3 axis = core::Vec3::UnitZ();  ///< unit axis
  bool on_peg = false;                    ///< threaded on the peg of its colour, by the board geometry
};

/// The simulator's verdict on a recorded run (version 4).
struct Verdict {
  core::Status final_status = core::Status::kOk;  ///< the core's last status
  int32_t rings_placed = 0;                       ///< rings the simulator counted on their pegs
  int32_t collisions = 0;                         ///< arm / hand / held-ring contacts the simulator counted
  std::vector<VerdictRing> rings;                 ///< every ring of the board, in board order
};

struct Session {
  std::map<std::string, std::string> blobs;  ///< "MoveAndGrasp.dmp.json", "CarryAndLeave.dmp.json", "ontology.owx", "settings"
  std::vector<core::Percept> percepts;
  std::vector<SessionTick> ticks;
  std::optional<Verdict> verdict;            ///< absent in version 2 and 3 files
};

std::string format_session(const Session& s);
/// Parses a session; io::InputError naming `name`, the line and the field for anything malformed.
Session parse_session(const std::string& text, const std::string& name);

/// The controller input a recorded tick stands for.
core::ControllerInput input_of(const Session& s, const SessionTick& t);
/// A recorded tick of an input (the percept's index given).
SessionTick tick_of(const core::ControllerInput& in, int64_t time_ns, int32_t percept_index);

/// One output line (no newline), the fields of output_field_names() in order: time_ns status
/// action ring peg phase position(3) orientation(w x y z) linear velocity(3) angular velocity(3)
/// gripper gripper_event width track decided_by fired(comma list or -) clamped.
/// action_names: the task's action names by index (CompiledKnowledge::action_names); an action
/// outside them is written "action<index>".
std::string format_output(const core::ControllerOutput& o, const std::vector<std::string>& action_names);
/// Names of the fields of an output line, for messages ("setpoint.x", ...).
const std::vector<std::string>& output_field_names();

/// Reads a file (zstd-decompressed when it ends in .zst); throws io::InputError.
std::string read_text(const std::string& path);
/// The text of a file's bytes: zstd-decompressed when `name` ends in .zst (one frame of a known
/// size, at most 2 GiB), else as is; throws io::InputError naming `name`.
std::string decode_text(const std::string& bytes, const std::string& name);
/// Writes a file (zstd level 19 when it ends in .zst); throws io::InputError.
void write_text(const std::string& path, const std::string& text);

}  // namespace surgauto::session
