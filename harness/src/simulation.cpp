#include "simulation.hpp"

#include "replay.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <sstream>

#include "surgauto/camera/annotate.hpp"
#include "surgauto/camera/perceiver.hpp"
#include "surgauto/camera/render.hpp"
#include "surgauto/io/dmp_json.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/knowledge/ontology_reader.hpp"
#include "surgauto/knowledge/rule_compiler.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/robot/simulated_arm.hpp"

namespace surgauto::harness {
namespace {

using Clock = std::chrono::steady_clock;
// Largest joint change (rad) accepted for an IK answer whose straight joint segment is not free.
constexpr double kMaxJointJump = 0.6;
double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

std::string slurp(const std::string& path) { return read_text(path); }

int colour_of_ring_name(const std::string& name) {
  for (int c = 0; c < scene::kColourCount; ++c)
    if (name.find(scene::colour_name(static_cast<scene::Colour>(c))) != std::string::npos) return c;
  return -1;
}

Settings settings_for(const LoopSetup& setup, const Scenario& sc) {
  Settings s;
  s.ring_count = static_cast<int>(setup.ring_names.size());
  for (int i = 0; i < s.ring_count; ++i) s.ring_colour[i] = colour_of_ring_name(setup.ring_names[static_cast<std::size_t>(i)]);
  if (static_cast<int>(sc.board.rings.size()) != s.ring_count)
    throw io::InputError(sc.name, 0, 0, "the board has " + std::to_string(sc.board.rings.size()) + " rings, the ontology " +
                                           std::to_string(s.ring_count));
  for (int i = 0; i < s.ring_count; ++i) {
    const int colour = sc.sequence[static_cast<std::size_t>(i)];
    int idx = -1;
    for (int j = 0; j < s.ring_count; ++j)
      if (s.ring_colour[j] == colour) idx = j;
    if (idx < 0) throw io::InputError(sc.name, 0, 0, std::string("the ontology has no ") + scene::colour_name(static_cast<scene::Colour>(colour)) + " ring");
    s.sequence[i] = static_cast<int8_t>(idx);
  }
  s.start = setup.base.start_position;
  s.ws_min = sc.board.workspace_min;
  s.ws_max = sc.board.workspace_max;
  s.peg_height = sc.board.pegs.empty() ? 0.08 : sc.board.pegs.front().height;
  s.ring_minor = sc.board.rings.front().minor_radius;
  s.table_height = sc.board.table_height;
  return s;
}

bool ring_on_its_peg(const scene::Ring& r, const scene::Board& b) {
  for (const auto& p : b.pegs) {
    if (p.colour != r.colour) continue;
    const double d = std::hypot(r.centre.x() - p.base.x(), r.centre.y() - p.base.y());
    return d <= r.major_radius - r.minor_radius - p.radius && r.centre.z() < p.base.z() + p.height;
  }
  return false;
}

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d y = q.toRotationMatrix().col(1);  // fingers close along the hand's y
  return std::atan2(-y.x(), y.y());
}

}  // namespace

LoopSetup load_setup(const std::string& fixtures_dir, const std::string& ontology, const std::string& grasp_dmp,
                     const std::string& carry_dmp) {
  LoopSetup s;
  s.fixtures_dir = fixtures_dir;
  s.grasp_dmp_text = slurp(grasp_dmp.empty() ? fixtures_dir + "/dmps/MoveAndGrasp.dmp.json" : grasp_dmp);
  s.carry_dmp_text = slurp(carry_dmp.empty() ? fixtures_dir + "/dmps/CarryAndLeave.dmp.json" : carry_dmp);
  const std::string onto_path = ontology.empty() ? fixtures_dir + "/ontology/peg_and_ring.owx" : ontology;
  s.ontology_text = slurp(onto_path);
  const auto k = knowledge::compile_rules(knowledge::read_ontology_text(s.ontology_text, onto_path));
  s.rule_names = k.rule_names;
  s.ring_names = k.ring_names;
  s.base.grasp_dmp = io::parse_dmp(s.grasp_dmp_text, "MoveAndGrasp.dmp.json").model;
  s.base.carry_dmp = io::parse_dmp(s.carry_dmp_text, "CarryAndLeave.dmp.json").model;
  s.base.rules = k.table;
  return s;
}

core::ControllerConfig controller_config(const LoopSetup& setup, const Scenario& scenario) {
  return config_from_blobs(setup.grasp_dmp_text, setup.carry_dmp_text, setup.ontology_text,
                           format_settings(settings_for(setup, scenario)));
}

RunResult run_scenario(const LoopSetup& setup, const Scenario& sc, const RunOptions& opt, Session* session,
                       std::vector<std::string>* outputs) {
  const auto wall0 = Clock::now();
  RunResult res;
  StageTiming& tm = res.timing;
  const Settings settings = settings_for(setup, sc);
  const std::string settings_text = format_settings(settings);
  const core::ControllerConfig cfg = config_from_blobs(setup.grasp_dmp_text, setup.carry_dmp_text, setup.ontology_text, settings_text);
  core::Controller controller;
  core::Status cs = controller.configure(cfg);
  if (cs != core::Status::kOk) throw io::InputError(sc.name, 0, 0, std::string("controller configuration rejected: ") + core::status_name(cs));
  if (session) {
    session->blobs["MoveAndGrasp.dmp.json"] = setup.grasp_dmp_text;
    session->blobs["CarryAndLeave.dmp.json"] = setup.carry_dmp_text;
    session->blobs["ontology.owx"] = setup.ontology_text;
    session->blobs["settings"] = settings_text;
  }

  // Robot: model, collision worlds (the full one, and one per peg for the clearance report).
  const robot::RobotModel model = robot::load_robot_model(robot::default_urdf_path());
  const auto skip = robot::load_skip_list(robot::default_skip_list_path(), &model);
  robot::CollisionWorld world(model, skip);
  world.set_board(sc.board);
  std::vector<std::string> links;
  for (const auto& sh : model.shapes)
    if (std::find(links.begin(), links.end(), sh.link) == links.end()) links.push_back(sh.link);
  std::vector<robot::LinkPair> all_pairs;  // every self pair skipped: only the peg counts
  for (std::size_t a = 0; a < links.size(); ++a)
    for (std::size_t b = a + 1; b < links.size(); ++b) all_pairs.push_back({links[a], links[b]});
  std::vector<std::unique_ptr<robot::CollisionWorld>> peg_worlds;
  for (const auto& p : sc.board.pegs) {
    scene::Board one = sc.board;
    one.pegs = {p};
    one.table_height = -10.0;  // the table far away: only the peg counts
    auto w = std::make_unique<robot::CollisionWorld>(model, all_pairs);
    w->set_board(one);
    peg_worlds.push_back(std::move(w));
  }
  res.peg_clearance.fill(INFINITY);
  res.min_clearance = INFINITY;
  robot::IkSolver ik(world);
  robot::RngState rng;
  rng.s = sc.ik_seed * 0x9E3779B97F4A7C15ull + 1;
  // The start configuration: the standard location, tool down, from the Panda's ready pose.
  robot::Joints q_ready;
  q_ready << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  robot::IkRequest rq;
  rq.target = Eigen::Isometry3d::Identity();
  rq.target.translation() = cfg.start_position;
  rq.mode = robot::IkTarget::kVerticalGrasp;
  rq.q_current = q_ready;
  rq.rng = rng;
  const robot::IkResult start_ik = ik.solve(rq);
  if (static_cast<int>(start_ik.status) < 0)
    throw io::InputError(sc.name, 0, 0, std::string("no collision-free configuration at the start position: ") + robot::ik_status_name(start_ik.status));
  rng = start_ik.rng;
  robot::SimulatedArm arm(world.kinematics(), sc.board, start_ik.q);
  arm.step(0);

  camera::Perceiver perceiver(sc.board);
  core::Percept percept;
  core::Percept last_full;
  bool have_percept = false, calibrated = false;
  int percept_index = -1;
  struct Pending {
    int64_t due;
    core::Percept p;
  };
  std::deque<Pending> late;
  int64_t frame_k = 0;
  auto frame_tick = [&](int64_t k) { return (k * 1000) / sc.camera_hz; };

  // Faults bookkeeping.
  std::vector<int> fault_left;
  for (const auto& f : sc.faults) fault_left.push_back(f.count);
  auto ring_index_of_colour = [&](int colour) {
    for (std::size_t i = 0; i < arm.rings().size(); ++i)
      if (static_cast<int>(arm.rings()[i].colour) == colour) return static_cast<int>(i);
    return -1;
  };

  core::ControllerInput in;
  core::ControllerOutput out;
  core::GripperAction sent_gripper = core::GripperAction::kNone;
  core::Vec3 last_ik_target = core::Vec3::Constant(NAN);
  double last_ik_yaw = NAN;
  int ik_flip = 0;
  robot::Joints q_target = start_ik.q;
  int held_before = -1;
  int64_t action_start = 0;
  core::TaskAction prev_action = core::TaskAction::kMoveToStart;
  int prev_ring = -2;
  std::vector<int64_t> grasp_start(static_cast<std::size_t>(core::kMaxRings), -1);
  std::vector<bool> placed(arm.rings().size(), false);
  std::vector<int> grasps(static_cast<std::size_t>(core::kMaxRings), 0);
  res.rings = static_cast<int>(arm.rings().size());
  res.transfer_times.assign(sc.sequence.size(), NAN);
  const int64_t limit = static_cast<int64_t>(std::llround(sc.time_limit * 1000.0));
  int64_t ik_fail_run = 0, stale_run = 0;
  bool done = false;

  for (int64_t tick = 0; tick <= limit && !done; ++tick) {
    // --- camera --------------------------------------------------------------------------------
    if (tick == frame_tick(frame_k)) {
      bool dropped = false;
      int delay = 0;
      for (const auto& f : sc.faults) {
        const double t = tick / 1000.0;
        if (f.kind == FaultKind::kDropFrames && t >= f.from && t < f.to) dropped = true;
        if (f.kind == FaultKind::kLateFrames && t >= f.from && t < f.to) delay = f.delay_ms;
      }
      const bool full = frame_k % sc.full_perception_every == 0;
      const bool tracking = out.track_colour != core::kColourNone;
      if (!dropped && (full || tracking)) {
        const auto t0 = Clock::now();
        camera::SimScene scene;
        scene.board = sc.board;
        scene.board.rings = arm.rings();
        camera::GripperPose gp;
        gp.tcp = arm.state().tcp_position;
        gp.yaw = yaw_of(arm.state().tcp_orientation);
        gp.opening = arm.state().gripper_width;
        scene.gripper = gp;
        // Render only what will be read: every stride-th pixel for the point-cloud pipeline, and the
        // tracking window around the projected TCP at full resolution (same bits as a full render).
        camera::RenderOptions ro;
        ro.seed = sc.camera_seed * 1000003ull + static_cast<uint64_t>(frame_k);
        ro.time_ms = tick;
        camera::Frame frame, window;
        if (full) {
          // The stride perception reads (its "auto" 0 means about 320 columns: perceive.cpp).
          ro.stride = perceiver.params().stride > 0 ? perceiver.params().stride
                                                    : std::max(1, (sc.board.camera.width + 160) / 320);
          frame = camera::render(scene, ro);
        }
        if (tracking) {
          camera::RenderOptions rw = ro;
          rw.stride = 1;
          double pu = 0, pv = 0;
          if (camera::project(sc.board.camera, arm.state().tcp_position, pu, pv)) {
            const int half = static_cast<int>(std::ceil(1.5 * perceiver.params().track_threshold_px)) + 2;
            rw.roi_u0 = static_cast<int>(pu) - half;
            rw.roi_u1 = static_cast<int>(pu) + half + 1;
            rw.roi_v0 = static_cast<int>(pv) - half;
            rw.roi_v1 = static_cast<int>(pv) + half + 1;
          }
          window = camera::render(scene, rw);
        }
        const auto t1 = Clock::now();
        tm.render += seconds(t0, t1);
        ++tm.frames;
        core::Percept p;
        if (full) {
          camera::Segmentation seg;
          p = calibrated ? perceiver.perceive(frame, &gp, opt.pictures && frame_k == 0 ? &seg : nullptr)
                         : perceiver.calibrate(frame, opt.pictures ? &seg : nullptr);
          if (!calibrated && opt.pictures && !opt.picture_dir.empty())
            camera::write_annotated_png(opt.picture_dir + "/camera_view.png", frame, p, seg);
          calibrated = true;
          last_full = p;
          ++tm.full_frames;
        } else {
          p = last_full;  // rings and pegs from the latest full perception
        }
        const auto t2 = Clock::now();
        tm.perceive += seconds(t1, t2);
        p.time_ms = tick;
        p.tracked_colour = core::kColourNone;
        p.tracking_valid = false;
        p.tracking_distance_px = 0;
        if (tracking) perceiver.track_into(p, window, arm.state().tcp_position, out.track_colour);
        tm.track += seconds(t2, Clock::now());
        late.push_back({tick + delay, p});
      }
      ++frame_k;
    }
    while (!late.empty() && late.front().due <= tick) {
      percept = late.front().p;
      late.pop_front();
      have_percept = true;
      if (session) session->percepts.push_back(percept);
      ++percept_index;
    }

    // --- core ----------------------------------------------------------------------------------
    in.tick = tick;
    in.robot = arm.state();
    in.robot.time_ms = tick;
    in.percept = have_percept ? percept : core::Percept{};
    const auto c0 = Clock::now();
    controller.step(in, out);
    const double core_s = seconds(c0, Clock::now());
    tm.core += core_s;
    tm.core_max_us = std::max(tm.core_max_us, core_s * 1e6);
    ++tm.core_ticks;
    if (session) {
      SessionTick st;
      st.tick = tick;
      st.percept = have_percept ? percept_index : -1;
      st.tcp = in.robot.tcp_position;
      st.gripper_width = in.robot.gripper_width;
      st.grasped = in.robot.gripper_grasped;
      session->ticks.push_back(st);
    }
    if (outputs) outputs->push_back(format_output(out));

    // Timeline and segments.
    if (out.action != prev_action || out.target_ring != prev_ring) {
      TimelineEntry e{tick, out.action, out.target_ring,
                      out.decided_by >= 0 && out.decided_by < static_cast<int>(setup.rule_names.size())
                          ? setup.rule_names[static_cast<std::size_t>(out.decided_by)] : std::string(),
                      core::status_name(out.status)};
      res.timeline.push_back(e);
      if (out.action == core::TaskAction::kDrop) ++res.drops;
      if (out.action == core::TaskAction::kMoveAndGrasp && out.target_ring >= 0) {
        const auto r = static_cast<std::size_t>(out.target_ring);
        if (grasp_start[r] < 0) grasp_start[r] = tick;
        if (++grasps[r] > 1) ++res.regrasps;
      }
      RunResult::Segment seg{out.action, out.target_ring, {}, controller.motion_goal()};
      res.segments.push_back(seg);
      prev_action = out.action;
      prev_ring = out.target_ring;
      action_start = tick;
    }
    if (!res.segments.empty()) {
      res.segments.back().goal = controller.motion_goal();
      if (tick % 10 == 0) res.segments.back().setpoints.push_back(out.setpoint);
    }

    if (out.status == core::Status::kTaskDone) {
      done = true;
      break;
    }
    if (out.status == core::Status::kStalePercept) {
      // A transient hold: motion resumes with the next frame. Only a long outage ends the run.
      if (++stale_run > 2000) {
        res.reason = "no fresh percept for 2 s (t = " + io::format_double(tick / 1000.0) + " s)";
        done = true;
        break;
      }
    } else {
      stale_run = 0;
    }
    if (!core::is_ok(out.status) && out.status != core::Status::kStalePercept) {
      res.reason = std::string("safe stop: ") + core::status_name(out.status) + " at t = " + io::format_double(tick / 1000.0) +
                   " s during " + core::action_name(out.action);
      done = true;
      break;
    }

    // --- faults ---------------------------------------------------------------------------------
    for (std::size_t fi = 0; fi < sc.faults.size(); ++fi) {
      const Fault& f = sc.faults[fi];
      if (fault_left[fi] <= 0) continue;
      const int target_colour = out.target_ring >= 0 ? cfg.ring_colour[out.target_ring] : -1;
      const bool ring_ok = f.ring < 0 || f.ring == target_colour;
      const double since = (tick - action_start) / 1000.0;
      if (f.kind == FaultKind::kDropRing) {
        const bool carrying = out.action == core::TaskAction::kCarryAndLeave && arm.held_ring() >= 0 && ring_ok;
        const double tau = cfg.carry_dmp.mean_duration;
        const bool due = f.at >= 0 ? tick == std::llround(f.at * 1000.0) : (carrying && since >= f.carry_fraction * tau);
        if (due && carrying) {
          arm.drop_ring();
          --fault_left[fi];
          ++res.faults_applied;
          res.fault_marks.push_back({tick, "ring dropped"});
        }
      } else if (f.kind == FaultKind::kMoveRing) {
        const bool approaching = out.action == core::TaskAction::kMoveAndGrasp && ring_ok && out.target_ring >= 0 &&
                                 out.phase == core::MotionPhase::kDmp;
        const double tau = cfg.grasp_dmp.mean_duration;
        const bool due = f.at >= 0 ? tick == std::llround(f.at * 1000.0) : (approaching && since >= f.approach_fraction * tau);
        const int colour = f.ring >= 0 ? f.ring : target_colour;
        if (due && colour >= 0) {
          const int idx = ring_index_of_colour(colour);
          if (idx >= 0) {
            Eigen::Vector3d c = arm.rings()[static_cast<std::size_t>(idx)].centre;
            c.x() += f.by.x();
            c.y() += f.by.y();
            if (arm.move_ring(idx, c)) {
              --fault_left[fi];
              ++res.faults_applied;
              ++res.goal_changes;
              res.fault_marks.push_back({tick, "ring moved"});
            }
          }
        }
      } else if (f.kind == FaultKind::kMissGrasp) {
        // The ring slides away just as the fingers start to close.
        if (out.action == core::TaskAction::kMoveAndGrasp && out.gripper == core::GripperAction::kClose &&
            sent_gripper != core::GripperAction::kClose && ring_ok && target_colour >= 0) {
          const int idx = ring_index_of_colour(target_colour);
          const scene::Ring& r = arm.rings()[static_cast<std::size_t>(idx)];
          Eigen::Vector3d c = r.centre;
          Eigen::Vector3d away = c - arm.state().tcp_position;
          away.z() = 0;
          if (away.norm() < 1e-9) away = Eigen::Vector3d::UnitX();
          c += away.normalized() * 0.02;
          if (arm.move_ring(idx, c)) {
            --fault_left[fi];
            ++res.faults_applied;
            res.fault_marks.push_back({tick, "grasp missed"});
          }
        }
      }
    }

    // --- robot ----------------------------------------------------------------------------------
    const auto i0 = Clock::now();
    if (!(out.setpoint.array() == last_ik_target.array()).all() || out.yaw != last_ik_yaw) {
      // Tool z straight down, the fingers' closing axis (tool y) at the commanded heading; the
      // fingers are symmetric, so the heading + pi is the same grasp: try it when the first has
      // no answer near the current configuration. An answer far from it in joint space (a jump
      // to another IK branch) would sweep the arm through the scene: refused.
      robot::IkResult best;
      bool found = false;
      for (int attempt = 0; attempt < 2 && !found; ++attempt) {
        const int flip = attempt == 0 ? ik_flip : 1 - ik_flip;  // the heading that worked last, first
        const double yaw = out.yaw + (flip ? 3.141592653589793 : 0.0);
        const double c = std::cos(yaw), s = std::sin(yaw);
        robot::IkRequest req;
        req.target = Eigen::Isometry3d::Identity();
        req.target.linear() << -c, -s, 0, -s, c, 0, 0, 0, -1;
        req.target.translation() = out.setpoint;
        req.mode = robot::IkTarget::kPose;
        req.q_current = arm.q();
        req.finger = 0.5 * arm.state().gripper_width;
        req.rng = rng;
        best = ik.solve(req);
        rng = best.rng;
        ++tm.ik_calls;
        const double jump = (best.q - arm.q()).cwiseAbs().maxCoeff();
        // kSolved: the straight joint segment to the answer was checked free, whatever its length.
        found = best.status == robot::IkStatus::kSolved || (static_cast<int>(best.status) >= 0 && jump <= kMaxJointJump);
        if (found) ik_flip = flip;
      }
      if (found) {
        q_target = best.q;
        ik_fail_run = 0;
      } else {
        ++res.ik_failures;
        if (++ik_fail_run > 300) {
          res.reason = std::string("the arm cannot follow the set-point (IK: ") +
                       (static_cast<int>(best.status) >= 0 ? "only far configurations" : robot::ik_status_name(best.status)) +
                       ") at t = " + io::format_double(tick / 1000.0) + " s";
          done = true;
          break;
        }
      }
      last_ik_target = out.setpoint;
      last_ik_yaw = out.yaw;
    }
    const auto i1 = Clock::now();
    tm.ik += seconds(i0, i1);
    core::RobotCommand cmd;
    for (int i = 0; i < core::kJoints; ++i) cmd.q_target[i] = q_target[i];
    cmd.gripper = out.gripper != sent_gripper ? out.gripper : core::GripperAction::kNone;
    cmd.gripper_width = out.gripper_width;
    if (out.gripper != core::GripperAction::kNone) sent_gripper = out.gripper;
    arm.command(cmd);
    arm.step(1);
    // The held ring enlarges the collision set.
    if (arm.held_ring() != held_before) {
      if (arm.held_ring() >= 0) {
        const auto& r = arm.rings()[static_cast<std::size_t>(arm.held_ring())];
        world.attach_ring(arm.tcp_from_held_ring(), r.major_radius, r.minor_radius);
      } else {
        world.detach_ring();
      }
      held_before = arm.held_ring();
    }
    // Ground truth: rings on their pegs.
    for (std::size_t i = 0; i < arm.rings().size(); ++i) {
      const bool on = static_cast<int>(i) != arm.held_ring() && ring_on_its_peg(arm.rings()[i], sc.board);
      if (on && !placed[i]) {
        for (std::size_t k = 0; k < sc.sequence.size(); ++k)
          if (sc.sequence[k] == static_cast<int>(arm.rings()[i].colour)) {
            int ring_idx = -1;
            for (int j = 0; j < cfg.ring_count; ++j)
              if (cfg.ring_colour[j] == sc.sequence[k]) ring_idx = j;
            if (ring_idx >= 0 && grasp_start[static_cast<std::size_t>(ring_idx)] >= 0)
              res.transfer_times[k] = (tick - grasp_start[static_cast<std::size_t>(ring_idx)]) / 1000.0;
          }
      }
      placed[i] = on;
    }
    // Clearance and collisions, every 10 ms.
    if (tick % 10 == 0) {
      const double finger = 0.5 * arm.state().gripper_width;
      const auto rep = world.check(arm.q(), finger);
      if (!rep.free) {
        if (res.collisions == 0)
          res.first_collision = world.body_name(rep.body_a) + " and " + world.body_name(rep.body_b) + " at t = " +
                                io::format_double(tick / 1000.0) + " s";
        ++res.collisions;
      }
      res.min_clearance = std::min(res.min_clearance, rep.min_distance);
      for (std::size_t p = 0; p < peg_worlds.size(); ++p) {
        const auto pr = peg_worlds[p]->check(arm.q(), finger);
        const int colour = static_cast<int>(sc.board.pegs[p].colour);
        res.peg_clearance[static_cast<std::size_t>(colour)] = std::min(res.peg_clearance[static_cast<std::size_t>(colour)], pr.min_distance);
      }
    }
    tm.arm += seconds(i1, Clock::now());
    if (!opt.quiet && tick % 1000 == 0) {
      std::fprintf(stderr, "\r  t = %5.1f s  %-14s ring %-6s  frames %lld   ", tick / 1000.0, core::action_name(out.action),
                   out.target_ring >= 0 ? scene::colour_name(static_cast<scene::Colour>(cfg.ring_colour[out.target_ring])) : "-",
                   static_cast<long long>(tm.frames));
      std::fflush(stderr);
    }
    res.ticks = tick + 1;
  }
  if (!opt.quiet) std::fprintf(stderr, "\n");
  res.final_status = out.status;
  res.ticks = out.tick + 1;
  for (std::size_t i = 0; i < arm.rings().size(); ++i) res.rings_placed += ring_on_its_peg(arm.rings()[i], sc.board) ? 1 : 0;
  if (out.status == core::Status::kTaskDone) {
    if (res.rings_placed == res.rings) {
      res.success = res.collisions == 0;
      res.reason = res.success ? "all rings on their pegs" : "all rings placed, but the arm collided " + std::to_string(res.collisions) + " time(s)";
    } else {
      res.reason = "the core declared the task done but only " + std::to_string(res.rings_placed) + " of " +
                   std::to_string(res.rings) + " rings are on their pegs";
    }
  } else if (res.reason.empty()) {
    res.reason = "time limit of " + io::format_double(sc.time_limit) + " s reached during " + core::action_name(out.action);
  }
  tm.total = seconds(wall0, Clock::now());
  return res;
}

}  // namespace surgauto::harness
