// The closed loop in simulation (simulation.hpp): the loop, the faults and the metrics.
#include "simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <memory>

#include "surgauto/camera/annotate.hpp"
#include "surgauto/camera/simulated_camera.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/grasp_checker.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/sim_plant.hpp"
#include "surgauto/session/replay.hpp"

namespace surgauto::harness {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }
std::string at_time(int64_t ns) { return io::format_double(core::seconds(ns)); }

/// Per-peg clearance (the report's "smallest arm-to-peg distance"): one collision world per peg,
/// the table far away and every self pair skipped, so only the arm against that peg counts.
class PegClearance {
 public:
  PegClearance(const robot::RobotModel& model, const scene::Board& board) {
    std::vector<std::string> links;
    for (const auto& sh : model.shapes)
      if (std::find(links.begin(), links.end(), sh.link) == links.end()) links.push_back(sh.link);
    std::vector<robot::LinkPair> all_pairs;
    for (std::size_t a = 0; a < links.size(); ++a)
      for (std::size_t b = a + 1; b < links.size(); ++b) all_pairs.push_back({links[a], links[b]});
    for (const auto& p : board.pegs) {
      scene::Board one = board;
      one.pegs = {p};
      one.table_height = -10.0;
      auto w = std::make_unique<robot::CollisionWorld>(model, all_pairs);
      w->set_board(one);
      worlds_.push_back(std::move(w));
      colours_.push_back(static_cast<int>(p.colour));
    }
  }
  void update(const robot::Joints& q, double finger, std::array<double, core::kMaxPegs>& out) const {
    for (std::size_t p = 0; p < worlds_.size(); ++p) {
      const auto r = worlds_[p]->check(q, finger);
      auto& c = out[static_cast<std::size_t>(colours_[p])];
      c = std::min(c, r.min_distance);
    }
  }

 private:
  std::vector<std::unique_ptr<robot::CollisionWorld>> worlds_;
  std::vector<int> colours_;
};

}  // namespace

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

namespace {
// The mean duration of the gesture of the first action that runs `motion` (0 when none has one).
double gesture_duration(const core::ControllerConfig& c, core::ActionMotion motion) {
  for (int a = 0; a < c.rules.action_count; ++a) {
    const core::ActionSpec& x = c.rules.actions[static_cast<std::size_t>(a)];
    if (x.motion == motion && x.gesture >= 0) return c.gestures[static_cast<std::size_t>(x.gesture)].mean_duration;
  }
  return 0.0;
}
}  // namespace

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
    int i = -1;
    for (int k = 0; k < s.task.ring_count; ++k)
      if (s.task.ring_colour[static_cast<std::size_t>(k)] == static_cast<int32_t>(r.colour)) i = k;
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
  const auto wall0 = Clock::now();
  RunResult res;
  StageTiming& tm = res.timing;
  const core::ControllerSettings settings = controller_settings(setup, scenario);
  // The board's rings go where the task says (the simulator judges by that).
  Scenario sc = scenario;
  apply_task_goals(sc, settings);
  const core::ControllerConfig cfg = config::config_from_texts(setup.texts, settings);
  const double grasp_duration = gesture_duration(cfg, core::ActionMotion::kGrasp);
  const double carry_duration = gesture_duration(cfg, core::ActionMotion::kPlace);
  core::Controller controller;
  if (controller.configure(cfg) != core::Status::kOk)
    throw io::InputError(sc.name, 0, 0, std::string("controller configuration rejected: ") + controller.config_error().field +
                                            ": " + controller.config_error().reason);
  if (session) session::put_config_blobs(*session, setup.texts, settings);

  // The plant and the camera.
  robot::PlantOptions po;
  po.ik_seed = sc.ik_seed;
  // The project's Panda, or the scenario's robot description.
  std::unique_ptr<robot::SimPlant> plant_owner;
  std::vector<robot::LinkPair> skip;
  if (sc.robot.is_default()) {
    plant_owner = std::make_unique<robot::SimPlant>(sc.board, settings.motion.start_position, po);
    skip = robot::load_skip_list(robot::default_skip_list_path(), &plant_owner->model());
  } else {
    const robot::RobotModel model = load_robot(sc.robot, setup.fixtures_dir);
    skip = load_robot_skip(sc.robot, model, setup.fixtures_dir);
    plant_owner = std::make_unique<robot::SimPlant>(model, skip, sc.board, settings.motion.start_position, po);
  }
  robot::SimPlant& plant = *plant_owner;
  camera::SimulatedCamera cam(sc.board, sc.camera_seed, sc.full_perception_every);
  const PegClearance clearance(plant.model(), sc.board);
  // The robot side of choosing where to grasp: which of perception's candidates the arm reaches.
  robot::GraspCheckOptions go;
  go.pregrasp_height = settings.motion.pregrasp_height;
  go.min_grasp_height = settings.motion.min_grasp_height;
  go.heading_reference = settings.motion.heading_reference;
  go.release_clearance = settings.motion.release_clearance;
  go.prerelease_height = settings.motion.prerelease_height;
  go.seed = sc.ik_seed;
  robot::GraspChecker grasp_checker(plant.model(), skip, sc.board,
                                    plant.start_q(), go);
  res.peg_clearance.fill(INFINITY);
  res.min_clearance = INFINITY;

  const int64_t period = core::period_of_rate(sc.robot_hz);
  const int64_t limit = static_cast<int64_t>(std::llround(sc.time_limit * 1e9));
  auto frame_time = [&](int64_t k) { return (k * core::kNsPerS) / sc.camera_hz; };
  struct Pending {
    int64_t due;
    core::Percept p;
  };
  std::deque<Pending> late;
  core::Percept percept;
  bool have_percept = false;
  int32_t percept_index = -1;
  int64_t frame_k = 0;

  std::vector<int> fault_left;
  for (const auto& f : sc.faults) fault_left.push_back(f.count);
  auto ring_index_of_colour = [&](int colour) {
    for (std::size_t i = 0; i < plant.rings().size(); ++i)
      if (static_cast<int>(plant.rings()[i].colour) == colour) return static_cast<int>(i);
    return -1;
  };

  core::ControllerInput in;
  core::ControllerOutput out;
  int64_t action_start = 0, pending_period = 0, cycle = 0;
  core::ActionId prev_action = cfg.rules.initial_action;
  int prev_ring = -2;
  std::vector<int64_t> grasp_start(static_cast<std::size_t>(core::kMaxRings), -1);
  std::vector<bool> placed(plant.rings().size(), false);
  std::vector<int> grasps(static_cast<std::size_t>(core::kMaxRings), 0);
  res.rings = static_cast<int>(plant.rings().size());
  // One transfer per ring and stage (stage-major): MoveAndGrasp's first start for the ring in that
  // stage to the ring threaded on its peg of the stage.
  const int stages = std::max(1, cfg.settings.task.stage_count);
  res.transfer_times.assign(sc.sequence.size() * static_cast<std::size_t>(stages), NAN);
  std::vector<int> grasp_stage(static_cast<std::size_t>(core::kMaxRings), -1);
  int64_t stale_since = -1;
  bool first = true;

  // The pegs each ring was threaded on, in order (the simulator's ground truth, for a task of
  // stages: every ring must have been on its peg of each stage in turn).
  const std::vector<int> peg_slot = scene::peg_slots(sc.board);
  std::vector<std::vector<int>> visits(plant.rings().size());
  // A ring threaded on its peg of the stage it was taken in is that stage's transfer (a task of stages).
  auto note_transfer = [&](std::size_t i, int slot, int64_t t) {
    int ring_idx = -1;
    for (int j = 0; j < cfg.settings.task.ring_count; ++j)
      if (cfg.settings.task.ring_colour[static_cast<std::size_t>(j)] == static_cast<int>(plant.rings()[i].colour)) ring_idx = j;
    if (ring_idx < 0) return;
    const auto r = static_cast<std::size_t>(ring_idx);
    if (grasp_start[r] < 0 || grasp_stage[r] < 0 || slot != cfg.settings.task.peg_colour_in(grasp_stage[r], ring_idx)) return;
    for (std::size_t k = 0; k < sc.sequence.size(); ++k)
      if (sc.sequence[k] == static_cast<int>(plant.rings()[i].colour)) {
        double& v = res.transfer_times[static_cast<std::size_t>(grasp_stage[r]) * sc.sequence.size() + k];
        if (std::isnan(v)) v = core::seconds(t - grasp_start[r]);
      }
  };
  auto note_visits = [&](int64_t t) {
    for (std::size_t i = 0; i < plant.rings().size(); ++i) {
      if (plant.held_ring() == static_cast<int>(i)) continue;
      for (std::size_t k = 0; k < sc.board.pegs.size(); ++k)
        if (peg_slot[k] >= 0 && scene::ring_threaded_on(plant.rings()[i], sc.board.pegs[k]) &&
            (visits[i].empty() || visits[i].back() != peg_slot[k])) {
          visits[i].push_back(peg_slot[k]);
          if (t >= 0) note_transfer(i, peg_slot[k], t);
        }
    }
  };
  note_visits(-1);
  int checker_stage = -1;

  for (int64_t t = 0; t <= limit; t += period, ++cycle) {
    if (controller.stage() != checker_stage) {
      // The grasp check places each ring over its peg of the stage the core is in.
      checker_stage = controller.stage();
      std::array<int32_t, core::kMaxRings> target{};
      for (int i = 0; i < core::kMaxRings; ++i) target[static_cast<std::size_t>(i)] = i;
      for (int i = 0; i < cfg.settings.task.ring_count; ++i) {
        const int rc = cfg.settings.task.ring_colour[static_cast<std::size_t>(i)];
        if (rc >= 0 && rc < core::kMaxRings) target[static_cast<std::size_t>(rc)] = cfg.settings.task.peg_colour_in(checker_stage, i);
      }
      grasp_checker.set_targets(target);
    }
    if (opt.cancel && (cycle & 255) == 0 && opt.cancel->load(std::memory_order_relaxed)) {
      res.reason = "cancelled";
      break;
    }
    // --- camera: frames at camera_hz, rendered from the world as it is now -------------------------
    while (frame_time(frame_k) <= t) {
      bool dropped = false;
      int64_t delay = 0;
      for (const auto& f : sc.faults) {
        const double ts = core::seconds(t);
        if (f.kind == FaultKind::kDropFrames && ts >= f.from && ts < f.to) dropped = true;
        if (f.kind == FaultKind::kLateFrames && ts >= f.from && ts < f.to) delay = f.delay_ms * core::kNsPerMs;
      }
      if (!dropped) {
        camera::SceneSnapshot snap;
        snapshot_of(plant, t, first ? core::kColourNone : out.track_colour, snap);
        core::Percept p;
        camera::Frame full;
        const bool want_picture = opt.pictures && !opt.picture_dir.empty() && frame_k == 0;
        if (cam.frame(snap, frame_k, p, want_picture ? &full : nullptr)) {
          if (want_picture) {
            camera::Segmentation seg;
            const core::Percept shown = cam.perceiver().perceive(full, nullptr, &seg);
            camera::write_annotated_png(opt.picture_dir + "/camera_view.png", full, shown, seg);
          }
          const auto g0 = Clock::now();
          grasp_checker.check(p);
          tm.grasp_check += seconds_since(g0);
          late.push_back({t + delay, p});
        }
      }
      ++frame_k;
    }
    while (!late.empty() && late.front().due <= t) {
      percept = late.front().p;
      late.pop_front();
      have_percept = true;
      if (session) session->percepts.push_back(percept);
      ++percept_index;
    }

    // --- core: called every cycle the controller is not made to miss ---------------------------------
    bool missed = false;
    for (const auto& f : sc.faults)
      if (f.kind == FaultKind::kMissedCycles && core::seconds(t) >= f.from && core::seconds(t) < f.to && f.every > 0)
        missed = missed || (cycle % f.every) < f.length;
    pending_period += first ? 0 : period;
    if (!missed || first) {
      in.period_ns = pending_period;
      pending_period = 0;
      in.robot = plant.state();
      in.percept = have_percept ? percept : core::Percept{};
      const auto c0 = Clock::now();
      controller.step(in, out);
      const double core_s = seconds_since(c0);
      tm.core += core_s;
      tm.core_max_us = std::max(tm.core_max_us, core_s * 1e6);
      ++tm.core_ticks;
      ++res.ticks;
      if (session) session->ticks.push_back(session::tick_of(in, out.time_ns, have_percept ? percept_index : -1));
      if (outputs) outputs->push_back(session::format_output(out, setup.knowledge.action_names));
      first = false;

      // Timeline and segments.
      if (out.action != prev_action || out.target_ring != prev_ring) {
        const auto& names = setup.rule_names();
        TimelineEntry e{t, out.action, out.target_ring,
                        out.decided_by >= 0 && out.decided_by < static_cast<int>(names.size()) ? names[static_cast<std::size_t>(out.decided_by)]
                                                                                            : std::string(),
                        core::status_name(out.status)};
        res.timeline.push_back(e);
        if (core::motion_of(cfg.rules, out.action) == core::ActionMotion::kRelease) ++res.drops;
        if (core::motion_of(cfg.rules, out.action) == core::ActionMotion::kGrasp && out.target_ring >= 0) {
          const auto r = static_cast<std::size_t>(out.target_ring);
          if (grasp_start[r] < 0 || grasp_stage[r] != controller.stage()) {
            grasp_start[r] = t;
            grasp_stage[r] = controller.stage();
            grasps[r] = 0;  // a later stage's first grasp of the ring is no regrasp
          }
          if (++grasps[r] > 1) ++res.regrasps;
        }
        res.segments.push_back(RunResult::Segment{out.action, core::motion_of(cfg.rules, out.action), out.target_ring, {}, controller.motion_goal()});
        prev_action = out.action;
        prev_ring = out.target_ring;
        action_start = t;
      }
      if (!res.segments.empty()) {
        res.segments.back().goal = controller.motion_goal();
        if (t % (10 * core::kNsPerMs) < period) res.segments.back().setpoints.push_back(out.setpoint.position);
      }

      if (out.status == core::Status::kTaskDone) break;
      if (out.status == core::Status::kStalePercept) {
        // A transient hold: motion resumes with the next frame. Only a long outage ends the run.
        if (stale_since < 0) stale_since = t;
        if (t - stale_since > 2 * core::kNsPerS) {
          res.reason = "no fresh percept for 2 s (t = " + at_time(t) + " s)";
          break;
        }
      } else {
        stale_since = -1;
      }
      if (!core::is_ok(out.status) && out.status != core::Status::kStalePercept) {
        res.reason = std::string("safe stop: ") + core::status_name(out.status) + " at t = " + at_time(t) + " s during " +
                     setup.action_name(out.action);
        // The stops the task knowledge chose say what they mean.
        const bool awaited = out.status == core::Status::kRingNotFound || out.status == core::Status::kPegNotFound;
        const int named = awaited && controller.awaited_ring() >= 0 ? controller.awaited_ring() : out.target_ring;
        const std::string ring =
            named >= 0 ? std::string(scene::colour_name(static_cast<scene::Colour>(cfg.settings.task.ring_colour[static_cast<std::size_t>(named)]))) + " ring"
                       : std::string("ring");
        if (out.status == core::Status::kGraspAttemptsExhausted)
          res.reason = "safe stop: the " + ring + " cannot be grasped after " + std::to_string(controller.grasp_attempts(out.target_ring)) +
                       " attempts (the ontology's maximum), at t = " + at_time(t) + " s";
        if (out.status == core::Status::kRingOutOfReach) {
          // A ring that fell around another peg: the hand, closing across the tube, would meet it.
          // Or beside one: within the 8 cm the wide distribution keeps between rings and pegs.
          constexpr double kBesidePeg = 0.08;
          std::string around;
          const int rc = named >= 0 ? cfg.settings.task.ring_colour[static_cast<std::size_t>(named)] : -1;
          const core::RingPercept* rp = rc >= 0 ? &percept.rings[static_cast<std::size_t>(rc)] : nullptr;
          for (int i = 0; i < cfg.settings.task.ring_count && rp && rp->found && controller.pegs_calibrated(); ++i) {
            const core::Vec3 d = rp->centre - controller.peg_top(i);
            const std::string peg = scene::peg_label(sc.board, cfg.settings.task.peg_colour_in(controller.stage(), i));
            if (i != named && std::hypot(d.x(), d.y()) < cfg.settings.task.ring_major_radius[static_cast<std::size_t>(named)])
              around = " (it lies around " + peg + ": no top-down grasp clears that peg)";
            else if (around.empty() && std::hypot(d.x(), d.y()) < kBesidePeg)
              around = " (it lies beside " + peg + ": the hand, closing across the tube, cannot come down without meeting that peg)";
          }
          res.reason = "safe stop: the " + ring + " is out of reach (no grasp candidate passed the reachability check)" + around +
                       ", at t = " + at_time(t) + " s";
        }
        const std::string wait = io::format_double(core::seconds(cfg.settings.perception.ring_not_found_ns));
        if (out.status == core::Status::kRingNotFound) {
          // Perception leaves out a ring or peg the image border cuts (its fit would be off), and
          // the looks aside move the hand, not the camera: say so when the last frame had one.
          const bool at_edge = (percept.missing & core::kPerceptObjectAtImageEdge) != 0u;
          res.reason = "safe stop: the " + ring + " was not seen for " + wait + " s at each of three places when the rules wanted it (ring_not_found; " +
                       (at_edge ? "the last frame had an object cut by the image border, which perception does not report" : "is it in the camera's view?") +
                       "), at t = " + at_time(t) + " s during " + setup.action_name(out.action);
        }
        if (out.status == core::Status::kPegNotFound) {
          std::string missing;
          for (int st = 0; st < cfg.settings.task.stage_count; ++st)
            for (int i = 0; i < cfg.settings.task.ring_count; ++i) {
              const int c = cfg.settings.task.peg_colour_in(st, i);
              if (c >= 0 && c < static_cast<int>(percept.pegs.size()) && !percept.pegs[static_cast<std::size_t>(c)].found)
                missing = missing.empty() ? scene::peg_label(sc.board, c) : missing;
            }
          res.reason = "safe stop: " + (missing.empty() ? std::string("a peg") : missing) +
                       " was not seen after looking from the side, and no ring is picked up before every peg was (peg_not_found), at t = " +
                       at_time(t) + " s during " + setup.action_name(out.action);
        }
        if (out.status == core::Status::kNoProgress)
          res.reason = "safe stop: no action began for " + io::format_double(core::seconds(cfg.settings.task.stall_timeout_ns)) +
                       " s (no_progress), at t = " + at_time(t) + " s during " + setup.action_name(out.action);
        if (out.status == core::Status::kPlacementUnseen)
          res.reason = "safe stop: every ring was let go over its peg but not every one was seen there within " + wait +
                       " s at the start location and at two places aside (placement_unseen), at t = " + at_time(t) + " s";
        break;
      }
    }

    // --- faults -------------------------------------------------------------------------------------
    for (std::size_t fi = 0; fi < sc.faults.size(); ++fi) {
      const Fault& f = sc.faults[fi];
      if (fault_left[fi] <= 0) continue;
      const int target_colour = out.target_ring >= 0 ? cfg.settings.task.ring_colour[static_cast<std::size_t>(out.target_ring)] : -1;
      const bool ring_ok = f.ring < 0 || f.ring == target_colour;
      const double since = core::seconds(t - action_start);
      const bool at_due = f.at >= 0 && t <= std::llround(f.at * 1e9) && std::llround(f.at * 1e9) < t + period;
      if (f.kind == FaultKind::kDropRing) {
        const bool carrying = core::motion_of(cfg.rules, out.action) == core::ActionMotion::kPlace && plant.held_ring() >= 0 && ring_ok;
        const bool due = f.at >= 0 ? at_due : (carrying && since >= f.carry_fraction * carry_duration);
        if (due && carrying) {
          plant.drop_ring();
          --fault_left[fi];
          ++res.faults_applied;
          res.fault_marks.push_back({t, "ring dropped"});
        }
      } else if (f.kind == FaultKind::kMoveRing) {
        const bool approaching = core::motion_of(cfg.rules, out.action) == core::ActionMotion::kGrasp && ring_ok && out.target_ring >= 0 &&
                                 out.phase == core::MotionPhase::kDmp;
        const bool due = f.at >= 0 ? at_due : (approaching && since >= f.approach_fraction * grasp_duration);
        const int colour = f.ring >= 0 ? f.ring : target_colour;
        if (due && colour >= 0) {
          const int idx = ring_index_of_colour(colour);
          if (idx >= 0) {
            Eigen::Vector3d c = plant.rings()[static_cast<std::size_t>(idx)].centre;
            c.x() += f.by.x();
            c.y() += f.by.y();
            if (plant.move_ring(idx, c)) {
              --fault_left[fi];
              ++res.faults_applied;
              ++res.goal_changes;
              res.fault_marks.push_back({t, "ring moved"});
            }
          }
        }
      } else if (f.kind == FaultKind::kMissGrasp) {
        // The ring slides away just as the fingers start to close.
        if (core::motion_of(cfg.rules, out.action) == core::ActionMotion::kGrasp && out.gripper_event == core::GripperAction::kClose && ring_ok &&
            target_colour >= 0) {
          const int idx = ring_index_of_colour(target_colour);
          const scene::Ring& r = plant.rings()[static_cast<std::size_t>(idx)];
          Eigen::Vector3d c = r.centre;
          Eigen::Vector3d away = c - plant.state().tcp_position;
          away.z() = 0;
          if (away.norm() < 1e-9) away = Eigen::Vector3d::UnitX();
          c += away.normalized() * 0.02;
          if (plant.move_ring(idx, c)) {
            --fault_left[fi];
            ++res.faults_applied;
            res.fault_marks.push_back({t, "grasp missed"});
          }
        }
      }
    }

    // --- robot ----------------------------------------------------------------------------------------
    const auto i0 = Clock::now();
    // A missed cycle sends nothing new: the robot keeps the last joint target.
    const robot::IkOutcome ik = missed ? robot::IkOutcome{} : plant.command(out.setpoint, out.gripper_event, out.gripper_width);
    if (!ik.solved && plant.ik_failure_run() > 300) {
      res.reason = std::string("the arm cannot follow the set-point (IK: ") +
                   (static_cast<int>(ik.status) >= 0 ? "only far configurations" : robot::ik_status_name(ik.status)) +
                   (plant.obstruction().empty() ? "" : ", " + plant.obstruction()) + ") at t = " + at_time(t) + " s during " +
                   setup.action_name(out.action) + " " + core::phase_name(out.phase);
      break;
    }
    const auto i1 = Clock::now();
    tm.ik += std::chrono::duration<double>(i1 - i0).count();
    const robot::Joints q_before = plant.q();
    const double width_before = plant.state().gripper_width;
    plant.step(period);
    // Ground truth: rings threaded on their pegs.
    for (std::size_t i = 0; i < plant.rings().size(); ++i) {
      const bool on = plant.ring_placed(static_cast<int>(i));
      if (on && !placed[i] && stages == 1) {
        for (std::size_t k = 0; k < sc.sequence.size(); ++k)
          if (sc.sequence[k] == static_cast<int>(plant.rings()[i].colour)) {
            int ring_idx = -1;
            for (int j = 0; j < cfg.settings.task.ring_count; ++j)
              if (cfg.settings.task.ring_colour[static_cast<std::size_t>(j)] == sc.sequence[k]) ring_idx = j;
            if (ring_idx >= 0 && grasp_start[static_cast<std::size_t>(ring_idx)] >= 0)
              res.transfer_times[k] = core::seconds(t + period - grasp_start[static_cast<std::size_t>(ring_idx)]);
          }
      }
      placed[i] = on;
    }
    if (cfg.settings.task.stage_count > 1) note_visits(t + period);
    // Contacts, the simulator's verdict: every tick, and between ticks (the joint segment the arm
    // swept during the tick, certified by CollisionWorld::check_segment), arm, gripper and held
    // ring against pegs, table and itself. Clearance to each peg every 10 ms.
    {
      const double finger = std::min(plant.world().finger_max(), 0.5 * std::max(width_before, plant.state().gripper_width));
      const auto seg = plant.world().check_segment(q_before, plant.q(), finger);
      if (!seg.free) {
        const auto rep = plant.world().check(plant.q(), finger);
        const auto at = plant.world().check(q_before + seg.at * (plant.q() - q_before), finger);
        const auto& c = rep.free ? at : rep;
        if (res.collisions == 0)
          res.first_collision = (c.body_a >= 0 ? plant.world().body_name(c.body_a) + " and " + plant.world().body_name(c.body_b)
                                               : std::string("the swept segment")) +
                                " at t = " + at_time(t) + " s";
        ++res.collisions;
      }
      res.min_clearance = std::min(res.min_clearance, seg.min_distance);
      if (t % (10 * core::kNsPerMs) < period) clearance.update(plant.q(), finger, res.peg_clearance);
    }
    tm.arm += seconds_since(i1);
    if (!opt.quiet && t % core::kNsPerS < period) {
      std::fprintf(stderr, "\r  t = %5.1f s  %-14s ring %-6s  frames %lld   ", core::seconds(t), setup.action_name(out.action).c_str(),
                   out.target_ring >= 0
                       ? scene::colour_name(static_cast<scene::Colour>(cfg.settings.task.ring_colour[static_cast<std::size_t>(out.target_ring)]))
                       : "-",
                   static_cast<long long>(cam.timing().frames));
      std::fflush(stderr);
    }
  }
  if (!opt.quiet) std::fprintf(stderr, "\n");
  res.final_status = out.status;
  res.simulated_s = core::seconds(out.time_ns);
  res.ik_failures = plant.ik_failures();
  res.ik_obstructed = plant.ik_obstructed();
  tm.ik_calls = plant.ik_calls();
  tm.ik_sampled = plant.ik_sampled();
  tm.render = cam.timing().render_s;
  tm.perceive = cam.timing().perceive_s;
  tm.frames = cam.timing().frames;
  tm.full_frames = cam.timing().full_frames;
  res.rings_placed = plant.rings_on_pegs();
  res.final_rings = plant.rings();
  if (session) {
    // The simulator's verdict, recorded with the inputs: the board as the run left it.
    session::Verdict v;
    v.final_status = out.status;
    v.rings_placed = res.rings_placed;
    v.collisions = res.collisions;
    for (std::size_t i = 0; i < plant.rings().size(); ++i) {
      const scene::Ring& r = plant.rings()[i];
      v.rings.push_back({static_cast<int32_t>(r.colour), r.centre, r.axis, plant.ring_placed(static_cast<int>(i))});
    }
    session->verdict = v;
  }
  if (opt.pictures && !opt.picture_dir.empty()) {
    // What the camera sees, and what perception makes of it, when the run ends (camera_view.png
    // is the first frame): the picture to look at when a run stops.
    camera::SimScene last;
    last.board = sc.board;
    last.board.rings = plant.rings();
    camera::SceneSnapshot snap;
    snapshot_of(plant, out.time_ns, core::kColourNone, snap);
    last.gripper = snap.gripper;
    camera::RenderOptions ro;
    ro.seed = sc.camera_seed * 1000003ull + 999999ull;
    ro.time_ns = out.time_ns;
    ro.stride = cam.stride();
    const camera::Frame frame = camera::render(last, ro);
    camera::Segmentation seg;
    const core::Percept shown = cam.perceiver().perceive(frame, &snap.gripper, &seg);
    camera::write_annotated_png(opt.picture_dir + "/camera_final.png", frame, shown, seg);
  }
  // A task of stages: each ring on its peg of every stage, in turn (it ends where the last stage
  // puts it, which may be where it began).
  std::string stage_missed;
  for (int i = 0; i < cfg.settings.task.ring_count && cfg.settings.task.stage_count > 1 && stage_missed.empty(); ++i) {
    const int rc = cfg.settings.task.ring_colour[static_cast<std::size_t>(i)];
    const int ri = ring_index_of_colour(rc);
    if (ri < 0) continue;
    std::size_t at = 0;
    for (int st = 0; st < cfg.settings.task.stage_count && stage_missed.empty(); ++st) {
      const int want = cfg.settings.task.peg_colour_in(st, i);
      const auto& v = visits[static_cast<std::size_t>(ri)];
      while (at < v.size() && v[at] != want) ++at;
      if (at >= v.size())
        stage_missed = std::string("the ") + scene::colour_name(static_cast<scene::Colour>(rc)) + " ring was never on " +
                       scene::peg_label(sc.board, want) + " (its peg of stage " + std::to_string(st + 1) + ")";
      else
        ++at;
    }
  }
  if (out.status == core::Status::kTaskDone && !stage_missed.empty()) {
    res.reason = "the core declared the task done but " + stage_missed;
  } else if (out.status == core::Status::kTaskDone) {
    if (res.rings_placed == res.rings) {
      res.success = res.collisions == 0;
      res.reason = res.success ? "all rings on their pegs" : "all rings placed, but the arm collided " + std::to_string(res.collisions) + " time(s)";
    } else {
      res.reason = "the core declared the task done but only " + std::to_string(res.rings_placed) + " of " + std::to_string(res.rings) +
                   " rings are on their pegs";
    }
  } else if (res.reason.empty()) {
    res.reason = "time limit of " + io::format_double(sc.time_limit) + " s reached during " + setup.action_name(out.action);
  }
  tm.total = seconds_since(wall0);
  return res;
}

}  // namespace surgauto::harness
