#pragma once
// What both examples load before their loops (not part of the shape a user pastes): the task's
// fixtures and scenario, and the controller configuration built from them by the installed
// loader (config::settings_for_board + config::config_from_texts). The robot and the camera are
// the one simulated plant every loop uses: robot::SimPlant and camera::SimulatedCamera; on a real
// robot they are libfranka / the hardware interface plus the camera driver.
#include <memory>
#include <string>

#include "scenario.hpp"
#include "simulation.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "surgauto/core/controller.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::examples {

struct TaskSetup {
  harness::LoopSetup loop;
  harness::Scenario scenario;
  core::ControllerConfig config;
};

/// Loads the fixtures and the scenario (the paper's when the path is empty). Allocates; throws
/// io::InputError naming the file at fault.
inline TaskSetup load_task(const std::string& fixtures_dir, const std::string& scenario_path) {
  TaskSetup t;
  t.loop = harness::load_setup(harness::default_task_dir(fixtures_dir), fixtures_dir);
  t.scenario = scenario_path.empty() ? harness::paper_scenario() : harness::load_scenario(scenario_path);
  t.config = harness::controller_config(t.loop, t.scenario);
  return t;
}

inline robot::PlantOptions plant_options(const TaskSetup& t) {
  robot::PlantOptions o;
  o.ik_seed = t.scenario.ik_seed;
  return o;
}

/// The plant of the scenario's robot (`robot:` keys; the project's Panda without them).
inline std::unique_ptr<robot::SimPlant> make_plant(const TaskSetup& t) {
  const Eigen::Vector3d start = t.config.settings.motion.start_position;
  if (t.scenario.robot.is_default()) return std::make_unique<robot::SimPlant>(t.scenario.board, start, plant_options(t));
  const robot::RobotModel model = harness::load_robot(t.scenario.robot, t.loop.fixtures_dir);
  return std::make_unique<robot::SimPlant>(model, harness::load_robot_skip(t.scenario.robot, model, t.loop.fixtures_dir),
                                           t.scenario.board, start, plant_options(t));
}

}  // namespace surgauto::examples
