// The one simulated plant of a scenario (plant_setup.hpp).
#include "plant_setup.hpp"

#include <cmath>

#include "robot_options.hpp"
#include "surgauto/core/time.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/sim/physics_arm.hpp"

namespace surgauto::harness {

PlantSetup make_plant(const Scenario& sc, const std::string& fixtures_dir, const Eigen::Vector3d& start, int64_t period_ns,
                      double physics_step_s) {
  PlantSetup s;
  const robot::RobotModel model =
      sc.robot.is_default() ? robot::load_robot_model(robot::default_urdf_path()) : load_robot(sc.robot, fixtures_dir);
  s.skip = sc.robot.is_default() ? robot::load_skip_list(robot::default_skip_list_path(), &model)
                                 : load_robot_skip(sc.robot, model, fixtures_dir);
  robot::PlantOptions po;
  po.ik_seed = sc.ik_seed;
  sim::PhysicsArmOptions pa;
  // The physics steps 2 ms (the step the grasp was measured to hold at), whatever the controller's
  // rate: a faster tick reads the state interpolated between two steps (sim::PhysicsArm), a slower
  // one takes whole equal steps of at most 2 ms.
  const double period_s = core::seconds(period_ns);
  constexpr double h = kDefaultPhysicsStep_s;
  pa.physics.timestep_s = period_s <= h ? h : period_s / std::ceil(period_s / h - 1e-9);
  if (physics_step_s != 0) {
    if (!valid_physics_step(physics_step_s))
      throw io::InputError(sc.name, 0, 0, "the physics step (" + std::to_string(physics_step_s) + " s) must be in [1e-5, 0.01] s");
    pa.physics.timestep_s = physics_step_s;
  }
  try {
    s.plant = std::make_unique<robot::SimPlant>(model, s.skip, sc.board, start, po, sim::physics_world(model, pa));
  } catch (const sim::SimError& e) {
    throw io::InputError(sc.name, 0, 0, std::string("the physics world cannot be built: ") + e.what());
  }
  return s;
}

}  // namespace surgauto::harness
