// The closed loop of one run (sim_loop.hpp).
#include "sim_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "plant_setup.hpp"
#include "robot_options.hpp"
#include "stop_reason.hpp"
#include "surgauto/io/input_error.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/session/replay.hpp"
#include "surgauto/sim/physics_arm.hpp"
#include "surgauto/sim/world_builder.hpp"

namespace surgauto::harness {
namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); }

Scenario with_task_goals(Scenario sc, const core::ControllerSettings& settings) {
  apply_task_goals(sc, settings);
  return sc;
}
}  // namespace

SimLoop::SimLoop(const LoopSetup& setup, const Scenario& scenario, const RunOptions& opt, session::Session* session,
                 std::vector<std::string>* outputs)
    : wall0_(Clock::now()),
      setup_(setup),
      opt_(opt),
      session_(session),
      settings_(controller_settings(setup, scenario)),
      sc_(with_task_goals(scenario, settings_)),
      cfg_(config::config_from_texts(setup.texts, settings_)),
      period_(core::period_of_rate(sc_.robot_hz)),
      faults_(sc_.faults, cfg_),
      record_(setup, cfg_.rules, res_, session, outputs) {
  if (controller_.configure(cfg_) != core::Status::kOk)
    throw io::InputError(sc_.name, 0, 0, std::string("controller configuration rejected: ") + controller_.config_error().field + ": " +
                                             controller_.config_error().reason);
  if (session_) session::put_config_blobs(*session_, setup.texts, settings_);
  // The plant: the scenario's robot in the physics world.
  PlantSetup ps = make_plant(sc_, setup.fixtures_dir, settings_.motion.start_position, period_,
                                opt_.physics_step_s != 0 ? opt_.physics_step_s : sc_.physics_step_s);
  plant_ = std::move(ps.plant);
  skip_ = std::move(ps.skip);
  physics_ = dynamic_cast<const sim::PhysicsArm*>(&plant_->arm());
  // The world the run happened in, with every physics setting (replay reads none of it).
  if (session_ && physics_) session_->blobs["physics"] = sim::format_physics_settings(physics_->world().settings());
  camera_ = std::make_unique<CameraFeed>(sc_, *plant_, skip_, settings_, opt_);
  verdict_ = std::make_unique<RunVerdict>(sc_, cfg_.settings.task, *plant_, res_);
  if (opt_.world_trace != nullptr) trace_world_setup();
}

RunResult SimLoop::run() {
  const int64_t limit = static_cast<int64_t>(std::llround(sc_.time_limit * 1e9));
  int64_t cycle = 0;
  if (opt_.world_trace != nullptr) trace_world(0);
  for (int64_t t = 0; t <= limit; t += period_, ++cycle) {
    camera_->set_stage(controller_.stage(), cfg_.settings.task);
    if (cancelled(cycle)) {
      res_.reason = "cancelled";
      break;
    }
    camera_->advance(t, *plant_, first_ ? core::kColourNone : out_.track_colour, faults_, session_, res_.timing);
    // The core: called every cycle the controller is not made to miss.
    // A missed cycle: the controller is not called and the robot gets nothing new. The first cycle
    // always runs, and what it commanded reaches the robot (its gripper event too: a dropped first
    // "open to 4.5 cm" left the fingers at 8 cm for the whole first grasp).
    const bool missed = faults_.cycle_missed(t, cycle) && !first_;
    pending_period_ += first_ ? 0 : period_;
    if (!missed) {
      step_controller();
      record_.tick(t, period_, in_, out_, camera_->percept_index(), controller_.stage(), controller_.motion_goal());
      if (stopped(t)) break;
    }
    faults_.apply(t, period_, record_.action_start(), out_, *plant_, res_);
    ArmTick arm;
    if (!step_robot(t, missed, arm)) break;
    verdict_->after_tick(*plant_, t, period_, record_.grasps(),
                         out_.target_ring >= 0 ? cfg_.settings.task.ring_colour[static_cast<std::size_t>(out_.target_ring)] : -1);
    res_.timing.arm += seconds_since(arm.commanded);  // the arm's step and the verdict's checks (arm_and_checks_s)
    if (opt_.ring_trace != nullptr && (t + period_) % (10 * core::kNsPerMs) < period_) trace_rings(t + period_);
    if (opt_.world_trace != nullptr && (t + period_) % opt_.world_trace->sample_period_ns < period_) trace_world(t + period_);
    progress(t);
  }
  finish();
  return std::move(res_);
}

void SimLoop::trace_rings(int64_t t) const {
  const core::RobotState& s = plant_->state();
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.3f %.5f %.5f %.5f %.5f %d", core::seconds(t), s.tcp_position.x(), s.tcp_position.y(),
                s.tcp_position.z(), s.gripper_width, plant_->held_ring());
  std::string line = buf;
  for (const scene::Ring& r : plant_->rings()) {
    std::snprintf(buf, sizeof buf, " %s %.5f %.5f %.5f %.4f %.4f %.4f", scene::colour_name(r.colour), r.centre.x(), r.centre.y(),
                  r.centre.z(), r.axis.x(), r.axis.y(), r.axis.z());
    line += buf;
  }
  opt_.ring_trace->push_back(std::move(line));
}

void SimLoop::trace_world_setup() {
  WorldTrace& w = *opt_.world_trace;
  const robot::RobotModel& model = plant_->model();
  trace_kin_ = std::make_unique<robot::Kinematics>(model);
  w.shapes.clear();
  for (const robot::CollisionShape& c : model.shapes) {
    WorldTrace::Shape s;
    s.name = c.link + "/" + c.name;
    s.radius = c.radius;
    s.length = c.length;
    s.box_size = c.box_size;
    switch (c.type) {
      case robot::ShapeType::kBox: s.kind = WorldTrace::Shape::Kind::kBox; break;
      case robot::ShapeType::kSphere: s.kind = WorldTrace::Shape::Kind::kSphere; break;
      case robot::ShapeType::kCylinder: s.kind = WorldTrace::Shape::Kind::kCylinder; break;
      case robot::ShapeType::kCapsule: s.kind = WorldTrace::Shape::Kind::kCapsule; break;
      case robot::ShapeType::kMesh:
        s.kind = WorldTrace::Shape::Kind::kMesh;
        if (c.mesh)
          for (const auto& tri : c.mesh->triangles)
            for (const int v : tri) s.triangles.push_back(c.mesh->vertices[static_cast<std::size_t>(v)]);
        break;
    }
    w.shapes.push_back(std::move(s));
  }
  w.pegs.clear();
  for (const scene::Peg& p : sc_.board.pegs) w.pegs.push_back({static_cast<int32_t>(p.colour), p.base, p.radius, p.height});
  const sim::TableBox table = sim::table_box(sc_.board);
  w.table_centre = table.centre;
  w.table_half = table.half;
  // The images are every stride-th pixel: pixel (i, j) is the camera's (i s, j s).
  const scene::CameraModel& cam = sc_.board.camera;
  const int s = camera_->camera().stride();
  w.camera.width = (cam.width + s - 1) / s;
  w.camera.height = (cam.height + s - 1) / s;
  w.camera.fx = cam.fx / s;
  w.camera.fy = cam.fy / s;
  w.camera.cx = cam.cx / s;
  w.camera.cy = cam.cy / s;
  w.camera.base_from_camera = cam.base_from_camera;
}

void SimLoop::trace_world(int64_t t) {
  WorldTrace& w = *opt_.world_trace;
  const core::RobotState& s = plant_->state();
  robot::Frames frames;
  trace_kin_->frames(robot::to_joints(s.q), frames);
  WorldTrace::Sample sample;
  sample.time_ns = t;
  for (const robot::CollisionShape& c : plant_->model().shapes) sample.shape_poses.push_back(robot::shape_pose(c, frames, 0.5 * s.gripper_width));
  for (const scene::Ring& r : plant_->rings())
    sample.rings.push_back({static_cast<int32_t>(r.colour), r.centre, r.axis, r.major_radius, r.minor_radius});
  w.samples.push_back(std::move(sample));
}

bool SimLoop::cancelled(int64_t cycle) const {
  return opt_.cancel && (cycle & 255) == 0 && opt_.cancel->load(std::memory_order_relaxed);
}

void SimLoop::step_controller() {
  StageTiming& tm = res_.timing;
  in_.period_ns = pending_period_;
  pending_period_ = 0;
  in_.robot = plant_->reported_state();
  in_.percept = camera_->have_percept() ? camera_->percept() : core::Percept{};
  const auto c0 = Clock::now();
  controller_.step(in_, out_);
  const double core_s = seconds_since(c0);
  tm.core += core_s;
  tm.core_max_us = std::max(tm.core_max_us, core_s * 1e6);
  ++tm.core_ticks;
  first_ = false;
}

bool SimLoop::stopped(int64_t t) {
  if (out_.status == core::Status::kTaskDone) return true;
  if (out_.status == core::Status::kStalePercept) {
    // A transient hold: motion resumes with the next frame. Only a long outage ends the run.
    if (stale_since_ < 0) stale_since_ = t;
    if (t - stale_since_ > 2 * core::kNsPerS) {
      res_.reason = stale_percept_reason(t);
      return true;
    }
    return false;
  }
  stale_since_ = -1;
  if (core::is_ok(out_.status)) return false;
  res_.reason = stop_reason(out_.status, stop_facts(cfg_.settings, sc_.board, controller_, out_, camera_->percept(), t,
                                                    setup_.action_name(out_.action)));
  return true;
}

bool SimLoop::step_robot(int64_t t, bool missed, ArmTick& arm) {
  const auto i0 = Clock::now();
  // A missed cycle sends nothing new: the robot keeps the last joint target.
  const robot::IkOutcome ik = missed ? robot::IkOutcome{} : plant_->command(out_.setpoint, out_.gripper_event, out_.gripper_width);
  if (!ik.solved && plant_->ik_failure_run() > 300) {
    res_.reason = arm_stop_reason(ik.status, plant_->obstruction(), t, setup_.action_name(out_.action), out_.phase);
    return false;
  }
  arm.commanded = Clock::now();
  res_.timing.ik += std::chrono::duration<double>(arm.commanded - i0).count();
  plant_->step(period_);
  if (physics_ != nullptr && !physics_->fault_text().empty()) {
    res_.reason = physics_->fault_text() + " at t = " + at_time(t) + " s";
    return false;
  }
  return true;
}

void SimLoop::progress(int64_t t) const {
  if (opt_.quiet || t % core::kNsPerS >= period_) return;
  const int ring = out_.target_ring;
  std::fprintf(stderr, "\r  t = %5.1f s  %-14s ring %-6s  frames %lld   ", core::seconds(t), setup_.action_name(out_.action).c_str(),
               ring >= 0 ? scene::colour_name(static_cast<scene::Colour>(cfg_.settings.task.ring_colour[static_cast<std::size_t>(ring)])) : "-",
               static_cast<long long>(camera_->camera().timing().frames));
  std::fflush(stderr);
}

void SimLoop::finish() {
  if (!opt_.quiet) std::fprintf(stderr, "\n");
  StageTiming& tm = res_.timing;
  res_.final_status = out_.status;
  res_.simulated_s = core::seconds(out_.time_ns);
  res_.ik_failures = plant_->ik_failures();
  res_.ik_obstructed = plant_->ik_obstructed();
  tm.ik_calls = plant_->ik_calls();
  tm.ik_sampled = plant_->ik_sampled();
  const camera::CameraTiming& ct = camera_->camera().timing();
  tm.render = ct.render_s;
  tm.perceive = ct.perceive_s;
  tm.frames = ct.frames;
  tm.full_frames = ct.full_frames;
  verdict_->finish(*plant_, out_.status, setup_.action_name(out_.action), session_);
  // The picture to look at when a run stops (camera_view.png is the first frame). The run's last
  // use of the board, so it is handed over, not copied.
  if (opt_.pictures && !opt_.picture_dir.empty())
    camera_->write_final_picture(*plant_, std::move(sc_.board), out_.time_ns, opt_.picture_dir + "/camera_final.png");
  tm.total = seconds_since(wall0_);
}

}  // namespace surgauto::harness
