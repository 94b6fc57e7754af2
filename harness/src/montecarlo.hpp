#pragma once
// The Monte Carlo as a tool: episodes of a distribution run on every core (worker threads; the
// results do not depend on how many), a deterministic --shard i/n slice for running anywhere,
// results appended as JSON lines as each episode finishes (an interrupted run loses nothing and
// the same command resumes it), the scenario and session of every failed episode written for
// `surgauto run` / `surgauto replay`, a summary (JSON and a picture), and a merge of shard
// directories into one report. Beyond one machine the shards run on an existing engine (GNU
// parallel, Slurm job arrays: docs/montecarlo.md), never a scheduler of our own.
//
// A run directory holds:
//   run.json          the parameters (a resumed or merged run must have the same)
//   episodes.jsonl    one JSON object per episode (sorted by index once the run completes)
//   summary.json      the summary of the episodes there
//   summary.png       success over the board, failure reasons, transfer times
//   failures/episode-K.yaml, failures/episode-K.session.txt.zst   per failed episode
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "distribution.hpp"
#include "simulation.hpp"

namespace surgauto::harness {

struct MonteCarloOptions {
  int episodes = 1000;
  uint64_t seed = 1;
  Distribution distribution = Distribution::kWide;
  scene::Board task_board;    ///< the board distribution's board (the task's scenes/)
  int task_stages = 1;        ///< the task's stage count (the board distribution's time limit)
  FaultRates faults{};
  int shard = 0, shards = 1;  ///< run the episodes k with k % shards == shard
  int jobs = 0;               ///< worker threads, 0: one per hardware thread
  std::string out;            ///< run directory
  bool resume = false;        ///< continue the run in `out` (same parameters)
  bool quiet = false;
  bool write_failures = true; ///< scenario + session of every failed episode
  RobotDescription robot;     ///< the robot of every episode (--urdf, --tcp-link ...)
  std::vector<SettingOverride> settings;  ///< controller settings of every episode (--set)
  double physics_step_s = 0.0;  ///< the physics step of every episode (--physics-step); 0: the default, 2 ms
};

struct MonteCarloReport {
  int episodes_run = 0;  ///< episodes finished by this invocation
  int total = 0, successes = 0;
  bool complete = false;     ///< every episode of the shard is in episodes.jsonl
  bool interrupted = false;
};

/// The run parameters as run.json holds them.
nlohmann::json run_parameters(const MonteCarloOptions& o);
/// One episode's record (deterministic: no wall time in it).
nlohmann::json episode_record(int index, const Scenario& sc, const RunResult& r);
/// The summary of a set of episode records (sorted by index inside); wall time and jobs apart.
nlohmann::json summarise(const nlohmann::json& parameters, std::vector<nlohmann::json> episodes, double wall_s, int jobs);
/// A short, stable category of a failure reason ("safe stop: ring_not_found", "time limit", ...).
std::string reason_kind(const std::string& reason);

/// Runs (or resumes) a Monte Carlo; `cancel` becoming true (Ctrl-C) stops it after writing the
/// summary of what completed.
MonteCarloReport run_montecarlo(const LoopSetup& setup, const MonteCarloOptions& options, const std::atomic<bool>* cancel);

/// Merges run directories (shards of one run) into `out`: episodes by index, summary, picture.
/// Throws io::InputError when their parameters differ or an episode appears twice with
/// different results.
MonteCarloReport merge_montecarlo(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace surgauto::harness
