#pragma once
// The closed loop in simulation: camera adapter (when a frame is due) -> percept; robot adapter
// -> state; core Controller::step -> command; robot adapter turns the set-point into joints
// (collision-free IK near the current configuration) and simulates 1 ms.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "replay.hpp"
#include "session.hpp"
#include "surgauto/core/controller.hpp"

namespace surgauto::harness {

/// Everything loaded once and shared by runs (the Monte Carlo reuses it).
struct LoopSetup {
  std::string fixtures_dir;
  std::string grasp_dmp_text, carry_dmp_text, ontology_text;
  std::vector<std::string> rule_names;   ///< per table rule
  std::vector<std::string> ring_names;   ///< per ring index
  core::ControllerConfig base;           ///< from the DMPs and the ontology
};

/// Loads fixtures/dmps/*.dmp.json and fixtures/ontology/peg_and_ring.owx (or the given files).
LoopSetup load_setup(const std::string& fixtures_dir, const std::string& ontology = "",
                     const std::string& grasp_dmp = "", const std::string& carry_dmp = "");
/// The controller configuration for a scenario's board and sequence (ring colours, start, ...).
core::ControllerConfig controller_config(const LoopSetup& setup, const Scenario& scenario);

struct TimelineEntry {
  int64_t tick;
  core::TaskAction action;
  int target_ring;
  std::string rule;    ///< rule that chose it
  std::string status;  ///< controller status
};

struct StageTiming {
  double render = 0, perceive = 0, track = 0, core = 0, ik = 0, arm = 0, total = 0;  ///< wall s
  int64_t frames = 0, full_frames = 0, core_ticks = 0, ik_calls = 0;
  double core_max_us = 0;
};

struct RunResult {
  bool success = false;
  std::string reason;          ///< one line: why it failed (or "all rings on their pegs")
  int64_t ticks = 0;
  core::Status final_status = core::Status::kOk;
  int rings = 0, rings_placed = 0;
  std::vector<double> transfer_times;  ///< per ring in sequence order, s (MoveAndGrasp start -> on peg)
  int drops = 0, regrasps = 0, goal_changes = 0, faults_applied = 0;
  std::vector<TimelineEntry> timeline;
  std::array<double, core::kMaxPegs> peg_clearance{};  ///< smallest arm-to-peg distance, m (per colour)
  double min_clearance = 0;    ///< smallest arm-to-obstacle distance over the run, m
  int collisions = 0;          ///< sampled configurations in collision
  std::string first_collision; ///< bodies and time of the first one
  int ik_failures = 0;
  StageTiming timing;
  // For pictures.
  struct Segment {
    core::TaskAction action;
    int ring;
    std::vector<core::Vec3> setpoints;
    core::Vec3 goal;
  };
  std::vector<Segment> segments;
  std::vector<std::pair<int64_t, std::string>> fault_marks;
};

struct RunOptions {
  bool record = false;          ///< fill *session and *outputs
  bool quiet = true;            ///< no progress line
  bool pictures = false;        ///< keep the first frame for the camera picture
  std::string picture_dir;      ///< write the camera picture of the first full frame here
};

/// Runs a scenario to the end (task done, safe stop, or time limit).
RunResult run_scenario(const LoopSetup& setup, const Scenario& scenario, const RunOptions& options,
                       Session* session = nullptr, std::vector<std::string>* outputs = nullptr);

/// A randomised episode (layout, order, faults) for the Monte Carlo; the same (seed, index), the
/// same scenario.
Scenario random_scenario(uint64_t seed, int index, double p_drop, double p_move);

}  // namespace surgauto::harness
