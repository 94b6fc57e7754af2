// The closed loop in simulation (simulation.hpp): loading a task, its settings for a scenario, and
// run_scenario (the loop itself: sim_loop.cpp).
#include "simulation.hpp"

#include <algorithm>

#include "ring_lookup.hpp"
#include "sim_loop.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/robot/sim_plant.hpp"

namespace surgauto::harness {

void snapshot_of(const robot::SimPlant& plant, int64_t time_ns, int32_t track_colour, camera::SceneSnapshot& snap) noexcept {
  snap.time_ns = time_ns;
  snap.ring_count = static_cast<int>(std::min<std::size_t>(plant.rings().size(), core::kMaxRings));
  for (int i = 0; i < snap.ring_count; ++i) snap.rings[static_cast<std::size_t>(i)] = plant.rings()[static_cast<std::size_t>(i)];
  snap.gripper.tcp = plant.state().tcp_position;
  snap.gripper.yaw = core::finger_heading(plant.state().tcp_orientation);
  snap.gripper.opening = plant.state().gripper_width;
  snap.track_colour = track_colour;
}

std::string default_task_dir(const std::string& fixtures_dir) { return fixtures_dir + "/tasks/peg_and_ring"; }

LoopSetup load_setup(const std::string& task_dir, const std::string& fixtures_dir) {
  LoopSetup s;
  s.fixtures_dir = fixtures_dir;
  s.task_dir = task_dir;
  s.texts = config::read_controller_texts(task_dir + "/ontology.owx", task_dir + "/dmps");
  s.knowledge = knowledge::compile_rules(knowledge::read_ontology_text(s.texts.ontology, s.texts.ontology_name));
  return s;
}

core::ControllerSettings controller_settings(const LoopSetup& setup, const Scenario& sc) {
  config::TaskOptions opt;
  for (int c : sc.sequence) opt.sequence.push_back(scene::colour_name(static_cast<scene::Colour>(c)));
  opt.control_period_ns = core::period_of_rate(sc.robot_hz);
  core::ControllerSettings s = config::settings_for_board(setup.knowledge, sc.board, opt, sc.name);
  apply_settings(sc.settings, s, sc.name);
  return s;
}

core::ControllerConfig controller_config(const LoopSetup& setup, const Scenario& sc) {
  return config::config_from_texts(setup.texts, controller_settings(setup, sc));
}

void apply_task_goals(Scenario& sc, const core::ControllerSettings& s) {
  for (scene::Ring& r : sc.board.rings) {
    const int i = task_ring_of_colour(s.task, static_cast<int>(r.colour));
    if (i < 0) continue;  // settings_for_board refused a ring the task does not have
    // Where the ring must end: its peg of the task's last stage.
    const int want = s.task.peg_colour_in(s.task.stage_count - 1, i);
    if (r.target && *r.target != want)
      throw io::InputError(sc.name, 0, 0, std::string("the ") + scene::colour_name(r.colour) + " ring's target is " +
                                              scene::peg_label(sc.board, *r.target) + ", but the task's ontology puts it on " +
                                              scene::peg_label(sc.board, want) + " (hasTargetPeg, or its last stage's peg)");
    r.target = want;
  }
}

RunResult run_scenario(const LoopSetup& setup, const Scenario& scenario, const RunOptions& opt, session::Session* session,
                       std::vector<std::string>* outputs) {
  SimLoop loop(setup, scenario, opt, session, outputs);
  return loop.run();
}

}  // namespace surgauto::harness
