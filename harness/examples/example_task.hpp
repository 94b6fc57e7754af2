#pragma once
// What both examples load before their loops (not part of the shape a user pastes): the task's
// fixtures and scenario, and the controller configuration built from them by the installed
// loader (config::settings_for_board + config::config_from_texts). The robot and the camera are
// the one simulated plant every loop uses: robot::SimPlant driving the physics world, and
// camera::SimulatedCamera; on a real
// robot they are libfranka / the hardware interface plus the camera driver.
#include <memory>
#include <string>

#include "plant_setup.hpp"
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

/// The plant of the scenario's robot (`robot:` keys; the project's Panda without them) in the
/// physics world, stepped at ticks of period_ns (harness::make_plant).
inline std::unique_ptr<robot::SimPlant> make_plant(const TaskSetup& t, int64_t period_ns) {
  return harness::make_plant(t.scenario, t.loop.fixtures_dir, t.config.settings.motion.start_position, period_ns).plant;
}

}  // namespace surgauto::examples
