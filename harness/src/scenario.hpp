#pragma once
// Scenario files (YAML) for the closed-loop simulation: the board, the order of the rings, rates,
// seeds, a time limit and faults (README.md, "Scenario files"). Unknown keys and impossible
// values are io::InputErrors naming the file, line and key.
#include <cstdint>
#include <string>
#include <vector>

#include "surgauto/core/controller_config.hpp"

#include "robot_options.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::harness {

enum class FaultKind {
  kDropRing,    ///< the carried ring is removed from the gripper
  kMoveRing,    ///< a ring on the table is moved (while the arm approaches it)
  kDropFrames,  ///< camera frames in [from, to) are lost
  kLateFrames,  ///< camera frames in [from, to) arrive delay_ms late
  kMissGrasp,   ///< the ring slides away as the fingers close: the grasp closes on nothing
  kMissedCycles,///< in [from, to), `length` control cycles in a row are missed every `every` cycles
};

struct Fault {
  FaultKind kind = FaultKind::kDropRing;
  int line = 0;             ///< where it was written (for messages)
  double at = -1;           ///< s: when (drop_ring, move_ring), or -1
  double carry_fraction = -1;    ///< drop_ring: at this fraction of the carry's DMP (0..1)
  double approach_fraction = -1; ///< move_ring: at this fraction of the approach's DMP (0..1)
  int ring = -1;            ///< colour id the fault concerns, -1: the current target
  Eigen::Vector2d by = Eigen::Vector2d::Zero();  ///< move_ring: displacement on the table, m
  double from = 0, to = 0;  ///< frames faults: time window, s
  int delay_ms = 0;         ///< late_frames
  int count = 1;            ///< how many times (drop_ring, miss_grasp)
  int every = 0, length = 1;  ///< missed_cycles
};

struct SettingOverride {
  std::string name;   ///< a setting's name, e.g. "obstacles.hand_radius"
  std::string value;  ///< its value as the settings text has it (a vector: numbers separated by spaces)
  int line = 0;       ///< where it was given (0: the command line)
};

/// The physics world's step: 2 ms by default (whole equal steps of at most that for longer ticks);
/// one given (a scenario's `rates.physics_step_s`, `--physics-step`) lies in [kMinPhysicsStep_s,
/// kMaxPhysicsStep_s] (the physics settings refuse more than 10 ms: the contacts of a 6 mm tube).
inline constexpr double kDefaultPhysicsStep_s = 0.002, kMinPhysicsStep_s = 1e-5, kMaxPhysicsStep_s = 0.01;
inline bool valid_physics_step(double s) { return s >= kMinPhysicsStep_s && s <= kMaxPhysicsStep_s; }

struct Scenario {
  std::string name;          ///< file stem or "paper"
  scene::Board board;
  std::vector<int> sequence; ///< colour ids in the order to place them
  int robot_hz = 1000;       ///< the controller's rate, 250 .. 4000 Hz
  int camera_hz = 30;
  /// The physics step (`rates.physics_step_s`, at most 0.01 s); 0: the default, 2 ms (whole equal
  /// steps of at most 2 ms for ticks longer than that). A recorded failure's scenario sets it when it
  /// happened in a world stepped otherwise, so that it reproduces there.
  double physics_step_s = 0.0;
  uint64_t camera_seed = 1;
  uint64_t ik_seed = 1;
  double time_limit = 90.0;  ///< s of simulated time
  int full_perception_every = 6;  ///< full point-cloud perception on every n-th frame (5 Hz at 30 Hz; others: tracking)
  std::vector<Fault> faults;
  /// The robot (`robot:` urdf, skip, base_link, tcp_link, tcp_offset, package_path; paths relative
  /// to the scenario file, held absolute); the project's Panda when not given.
  RobotDescription robot;
  /// Controller settings over the ones the board and the ontology give (`settings:` name: value,
  /// the names of `surgauto` session settings, e.g. obstacles.hand_radius: 0), checked on reading.
  std::vector<SettingOverride> settings;
};

/// Applies the overrides to the settings; InputError naming `where` and the override's line for
/// an unknown setting or a value of the wrong kind.
void apply_settings(const std::vector<SettingOverride>& overrides, core::ControllerSettings& settings, const std::string& where);
/// "name=value" (a command line's --set; a vector's numbers separated by commas or spaces).
SettingOverride parse_setting_override(const std::string& text);

/// The paper's default: fixtures/tasks/peg_and_ring/scenes/paper.yaml's board, sequence red, blue, green.
Scenario paper_scenario();
Scenario load_scenario(const std::string& path);
Scenario parse_scenario(const std::string& yaml_text, const std::string& name);
/// The scenario as YAML that parse_scenario() reads back to the same scenario (numbers in their
/// shortest round-trip form): what a failed Monte Carlo episode writes, re-runnable with `surgauto run`.
std::string format_scenario(const Scenario& scenario);

}  // namespace surgauto::harness
