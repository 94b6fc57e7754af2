#pragma once
// The closed loop in simulation: the plant (robot::SimPlant: IK and planner driving the physics world, plant_setup) and the
// camera (camera::SimulatedCamera: renderer + CameraStage) around core::Controller, at the
// scenario's control rate; the faults the scenario asks for; the metrics of the run (transfer
// times, recoveries, clearance, collisions: the simulator's own verdict, not the core's).
// Its parts: sim_loop (the tick), camera_feed, fault_injector, run_record, run_verdict,
// stop_reason, ring_lookup, plant_setup.
#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "scenario.hpp"
#include "world_trace.hpp"
#include "surgauto/config/controller_files.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/session/session.hpp"

namespace surgauto::harness {

/// Everything loaded once and shared by runs (the Monte Carlo reuses it).
struct LoopSetup {
  std::string fixtures_dir;             ///< the fixtures (robot descriptions)
  std::string task_dir;                 ///< the task's folder (ontology.owx, dmps/, ...)
  config::ControllerTexts texts;        ///< the ontology and the DMP of every gesture it names
  knowledge::CompiledKnowledge knowledge;
  /// The name of an action (its ontology class), for reports and messages.
  const std::string& action_name(core::ActionId a) const { return knowledge::action_name(knowledge, a); }
  const std::vector<std::string>& rule_names() const noexcept { return knowledge.rule_names; }
  const std::vector<std::string>& ring_names() const noexcept { return knowledge.ring_names; }
};

/// The shipped task's folder under a fixtures directory: fixtures_dir + "/tasks/peg_and_ring".
std::string default_task_dir(const std::string& fixtures_dir);
/// Loads a task: task_dir/ontology.owx and task_dir/dmps/<gesture>.dmp.json for every gesture
/// its actions name. fixtures_dir: where the robot descriptions are (robots/panda/).
LoopSetup load_setup(const std::string& task_dir, const std::string& fixtures_dir);
/// The controller settings for a scenario: its board and sequence (config::settings_for_board),
/// its control rate.
core::ControllerSettings controller_settings(const LoopSetup& setup, const Scenario& scenario);
core::ControllerConfig controller_config(const LoopSetup& setup, const Scenario& scenario);

struct TimelineEntry {
  int64_t time_ns;
  core::ActionId action;
  int target_ring;
  std::string rule;    ///< rule that chose it
  std::string status;  ///< controller status
};

struct StageTiming {
  double render = 0, perceive = 0, grasp_check = 0, core = 0, ik = 0, arm = 0, total = 0;  ///< wall s
  int64_t frames = 0, full_frames = 0, core_ticks = 0, ik_calls = 0, ik_sampled = 0;
  double core_max_us = 0;
};

struct RunResult {
  bool success = false;
  std::string reason;          ///< one line: why it failed (or "all rings on their pegs")
  int64_t ticks = 0;           ///< control ticks the controller ran
  double simulated_s = 0;      ///< simulated time, s
  core::Status final_status = core::Status::kOk;
  int rings = 0, rings_placed = 0;
  std::vector<scene::Ring> final_rings;  ///< where the rings ended (the simulator's state)
  std::vector<bool> final_on_peg;        ///< per final ring: threaded on its own peg (the physics verdict)
  std::vector<double> transfer_times;  ///< per ring in sequence order, s (MoveAndGrasp start -> on peg); a task of stages: per stage, then ring
  int drops = 0, regrasps = 0, goal_changes = 0, faults_applied = 0;
  std::vector<TimelineEntry> timeline;
  std::array<double, core::kMaxPegs> peg_clearance{};  ///< smallest arm-to-peg distance, m (per colour)
  double min_clearance = 0;    ///< smallest arm-to-obstacle distance over the run, m
  int collisions = 0;          ///< sampled configurations in collision
  std::string first_collision; ///< bodies and time of the first one
  double table_force_max_n = 0; ///< physics world: the largest force of the robot on the table, N
  /// The physics world's peak use of its fixed sizes: contacts (of nconmax) and constraint rows (of njmax).
  int physics_max_contacts = 0, physics_nconmax = 0, physics_max_rows = 0, physics_njmax = 0;
  int ik_failures = 0;
  /// IK calls that reached the pose only in collision (IkStatus::kObstructed): the tool itself,
  /// not the arm's redundancy, was in the way.
  int64_t ik_obstructed = 0;
  StageTiming timing;
  // For pictures.
  struct Segment {
    core::ActionId action;
    core::ActionMotion motion;
    int ring;
    std::vector<core::Vec3> setpoints;
    core::Vec3 goal;
  };
  std::vector<Segment> segments;
  std::vector<std::pair<int64_t, std::string>> fault_marks;  ///< time ns, what
};

struct RunOptions {
  /// The physics step, s; 0: the tick up to 2 ms (make_plant). Another step is another world: the
  /// rate tests give every control rate the same one.
  double physics_step_s = 0;
  bool quiet = true;            ///< no progress line
  /// When it becomes true the run stops at once (reason "cancelled"); null: never.
  const std::atomic<bool>* cancel = nullptr;
  bool pictures = false;        ///< keep the first frame for the camera picture
  std::string picture_dir;      ///< write the camera picture of the first full frame here
  /// When given: the world's true state every 10 ms of simulated time, one line each (surgauto run
  /// --trace-rings writes them to rings.txt): t, the TCP, the gripper's width, the held ring, and
  /// each ring's colour, centre and axis. For looking at what the rings did; nothing reads it back.
  std::vector<std::string>* ring_trace = nullptr;
  /// When given: what the run's MCAP file shows beyond the session (world_trace.hpp): the robot's
  /// shapes and the rings every 20 ms of simulated time, and each image a full perception read.
  WorldTrace* world_trace = nullptr;
};

/// Sets every board ring's target peg (scene::Ring::target) to the one the task's ontology gives
/// it (settings.task.peg_colour); throws io::InputError naming the scenario when a ring's target
/// in the file says otherwise.
void apply_task_goals(Scenario& scenario, const core::ControllerSettings& settings);

/// Runs a scenario to the end (task done, safe stop, or time limit); fills *session and
/// *outputs when given.
RunResult run_scenario(const LoopSetup& setup, const Scenario& scenario, const RunOptions& options,
                       session::Session* session = nullptr, std::vector<std::string>* outputs = nullptr);


}  // namespace surgauto::harness

namespace surgauto::robot {
class SimPlant;
}
namespace surgauto::camera {
struct SceneSnapshot;
}
namespace surgauto::harness {
/// What the camera sees of the plant at time_ns: the rings, the gripper (TCP, finger heading,
/// opening) and the colour the controller asks it to track. Real-time safe.
void snapshot_of(const robot::SimPlant& plant, int64_t time_ns, int32_t track_colour, camera::SceneSnapshot& out) noexcept;
}  // namespace surgauto::harness
