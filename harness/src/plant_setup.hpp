#pragma once
// The one simulated plant of a scenario, as surgauto run, montecarlo and both examples build it:
// the scenario's robot (the project's Panda without `robot:` keys) in the physics world
// (sim::PhysicsArm, MuJoCo), the robot side (IK, planner) driving it.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "scenario.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::harness {

struct PlantSetup {
  std::unique_ptr<robot::SimPlant> plant;
  std::vector<robot::LinkPair> skip;  ///< the robot's self-collision skip list (the camera's and verdict's too)
};

/// Builds the plant of `sc` at rest at `start`. The physics steps 2 ms for ticks up to 2 ms long
/// (period_ns, the loop's nominal tick; a faster tick reads the state interpolated between steps),
/// in whole equal steps of at most 2 ms beyond; physics_step_s > 0 (at most 0.01 s) sets the step
/// instead (the same world under different control rates). Throws io::InputError naming the
/// scenario when the step, the robot or the physics world cannot be used.
PlantSetup make_plant(const Scenario& sc, const std::string& fixtures_dir, const Eigen::Vector3d& start, int64_t period_ns,
                      double physics_step_s = 0);

}  // namespace surgauto::harness
