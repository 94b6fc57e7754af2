#include "sim_plant.hpp"

#include <cmath>

#include "surgauto/camera/render.hpp"
#include "surgauto/io/input_error.hpp"

namespace surgauto::examples {

double finger_yaw(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Vector3d y = q.toRotationMatrix().col(1);  // the fingers close along the hand's y
  return std::atan2(-y.x(), y.y());
}

TaskSetup load_task(const std::string& fixtures_dir, const std::string& scenario_path) {
  TaskSetup t;
  t.loop = harness::load_setup(fixtures_dir);
  t.scenario = scenario_path.empty() ? harness::paper_scenario() : harness::load_scenario(scenario_path);
  t.config = harness::controller_config(t.loop, t.scenario);
  return t;
}

SimPlant::SimPlant(const harness::Scenario& sc, const core::Vec3& start)
    : board_(sc.board), model_(robot::load_robot_model(robot::default_urdf_path())) {
  const auto skip = robot::load_skip_list(robot::default_skip_list_path(), &model_);
  world_ = std::make_unique<robot::CollisionWorld>(model_, skip);
  world_->set_board(board_);
  ik_ = std::make_unique<robot::IkSolver>(*world_);
  rng_.s = sc.ik_seed * 0x9E3779B97F4A7C15ull + 1;
  robot::Joints q_ready;
  q_ready << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  robot::IkRequest rq;
  rq.target = Eigen::Isometry3d::Identity();
  rq.target.translation() = start;
  rq.mode = robot::IkTarget::kVerticalGrasp;
  rq.q_current = q_ready;
  rq.rng = rng_;
  const robot::IkResult r = ik_->solve(rq);
  if (static_cast<int>(r.status) < 0)
    throw io::InputError(sc.name, 0, 0, std::string("no collision-free configuration at the start position: ") +
                                            robot::ik_status_name(r.status));
  rng_ = r.rng;
  q_target_ = r.q;
  q_start_ = r.q;
  arm_ = std::make_unique<robot::SimulatedArm>(world_->kinematics(), board_, r.q);
  arm_->step(0);
}

SimPlant::~SimPlant() = default;

void SimPlant::command(const core::Vec3& setpoint, double yaw, core::GripperAction gripper, double width) noexcept {
  if (!(setpoint.array() == last_target_.array()).all() || yaw != last_yaw_) {
    robot::IkRequest req;
    const double c = std::cos(yaw), s = std::sin(yaw);
    req.target = Eigen::Isometry3d::Identity();
    req.target.linear() << -c, -s, 0, -s, c, 0, 0, 0, -1;  // tool z down, tool y at the heading
    req.target.translation() = setpoint;
    req.mode = robot::IkTarget::kPose;
    req.q_current = arm_->q();
    req.finger = 0.5 * arm_->state().gripper_width;
    req.rng = rng_;
    const robot::IkResult r = ik_->solve(req);
    rng_ = r.rng;
    ++ik_calls_;
    if (static_cast<int>(r.status) >= 0) q_target_ = r.q;
    else ++ik_failures_;
    last_target_ = setpoint;
    last_yaw_ = yaw;
  }
  core::RobotCommand cmd;
  for (int i = 0; i < core::kJoints; ++i) cmd.q_target[i] = q_target_[i];
  cmd.gripper = gripper != sent_gripper_ ? gripper : core::GripperAction::kNone;
  cmd.gripper_width = width;
  if (gripper != core::GripperAction::kNone) sent_gripper_ = gripper;
  arm_->command(cmd);
}

void SimPlant::step(int64_t period_ms) noexcept {
  arm_->step(period_ms);
  if (async_ik_) return;  // the IK thread keeps the collision world (solve())
  if (arm_->held_ring() != held_before_) {  // the held ring enlarges the collision set of the IK
    if (arm_->held_ring() >= 0) {
      const auto& r = arm_->rings()[static_cast<std::size_t>(arm_->held_ring())];
      world_->attach_ring(arm_->tcp_from_held_ring(), r.major_radius, r.minor_radius);
    } else {
      world_->detach_ring();
    }
    held_before_ = arm_->held_ring();
  }
}

void SimPlant::snapshot(SceneSnapshot& s, int64_t tick, int32_t track_colour) const noexcept {
  s.tick = tick;
  const auto& rings = arm_->rings();
  s.ring_count = static_cast<int>(rings.size() < s.rings.size() ? rings.size() : s.rings.size());
  for (int i = 0; i < s.ring_count; ++i) s.rings[static_cast<std::size_t>(i)] = rings[static_cast<std::size_t>(i)];
  s.tcp = arm_->state().tcp_position;
  s.yaw = finger_yaw(arm_->state().tcp_orientation);
  s.opening = arm_->state().gripper_width;
  s.track_colour = track_colour;
}

int SimPlant::rings_on_pegs() const noexcept {
  int n = 0;
  for (std::size_t i = 0; i < arm_->rings().size(); ++i) {
    if (static_cast<int>(i) == arm_->held_ring()) continue;
    const scene::Ring& r = arm_->rings()[i];
    for (const auto& p : board_.pegs) {
      if (p.colour != r.colour) continue;
      const double d = std::hypot(r.centre.x() - p.base.x(), r.centre.y() - p.base.y());
      if (d <= r.major_radius - r.minor_radius - p.radius && r.centre.z() < p.base.z() + p.height) ++n;
    }
  }
  return n;
}

SimCamera::SimCamera(const harness::Scenario& sc) : scenario_(sc), perceiver_(sc.board) {}

bool SimCamera::frame(const SceneSnapshot& s, int64_t frame_k, core::Percept& out) {
  const bool full = frame_k % scenario_.full_perception_every == 0;
  const bool tracking = s.track_colour != core::kColourNone;
  if (s.tick < 0 || !(full || tracking)) return false;
  camera::SimScene scene;
  scene.board = scenario_.board;
  scene.board.rings.assign(s.rings.begin(), s.rings.begin() + s.ring_count);
  camera::GripperPose gp;
  gp.tcp = s.tcp;
  gp.yaw = s.yaw;
  gp.opening = s.opening;
  scene.gripper = gp;
  camera::RenderOptions ro;
  ro.seed = scenario_.camera_seed * 1000003ull + static_cast<uint64_t>(frame_k);
  ro.time_ms = s.tick;
  core::Percept p;
  if (full) {
    ro.stride = perceiver_.params().stride > 0 ? perceiver_.params().stride : 1;
    const camera::Frame f = camera::render(scene, ro);
    p = calibrated_ ? perceiver_.perceive(f, &gp) : perceiver_.calibrate(f);
    calibrated_ = true;
    last_full_ = p;
  } else {
    p = last_full_;  // rings and pegs from the latest full perception
  }
  p.time_ms = s.tick;
  p.tracked_colour = core::kColourNone;
  p.tracking_valid = false;
  p.tracking_distance_px = 0;
  if (tracking) {
    camera::RenderOptions rw = ro;
    rw.stride = 1;
    double pu = 0, pv = 0;
    if (camera::project(scenario_.board.camera, s.tcp, pu, pv)) {
      const int half = static_cast<int>(std::ceil(1.5 * perceiver_.params().track_threshold_px)) + 2;
      rw.roi_u0 = static_cast<int>(pu) - half;
      rw.roi_u1 = static_cast<int>(pu) + half + 1;
      rw.roi_v0 = static_cast<int>(pv) - half;
      rw.roi_v1 = static_cast<int>(pv) + half + 1;
    }
    perceiver_.track_into(p, camera::render(scene, rw), s.tcp, s.track_colour);
  }
  out = p;
  return true;
}

void SimPlant::ik_job(const core::Vec3& setpoint, double yaw, int64_t seq, IkJob& job) const noexcept {
  job.seq = seq;
  job.setpoint = setpoint;
  job.yaw = yaw;
  job.q_current = arm_->q();
  job.finger = 0.5 * arm_->state().gripper_width;
  job.held = arm_->held_ring();
  if (job.held >= 0) {
    const scene::Ring& r = arm_->rings()[static_cast<std::size_t>(job.held)];
    job.tcp_from_ring = arm_->tcp_from_held_ring();
    job.ring_major = r.major_radius;
    job.ring_minor = r.minor_radius;
  }
}

void SimPlant::solve(const IkJob& job, IkAnswer& answer) noexcept {
  if (job.held != held_before_) {
    if (job.held >= 0) world_->attach_ring(job.tcp_from_ring, job.ring_major, job.ring_minor);
    else world_->detach_ring();
    held_before_ = job.held;
  }
  robot::IkRequest req;
  const double c = std::cos(job.yaw), s = std::sin(job.yaw);
  req.target = Eigen::Isometry3d::Identity();
  req.target.linear() << -c, -s, 0, -s, c, 0, 0, 0, -1;
  req.target.translation() = job.setpoint;
  req.mode = robot::IkTarget::kPose;
  req.q_current = job.q_current;
  req.finger = job.finger;
  req.rng = rng_;
  const robot::IkResult r = ik_->solve(req);
  rng_ = r.rng;
  ++ik_calls_;
  answer.seq = job.seq;
  answer.solved = static_cast<int>(r.status) >= 0;
  if (answer.solved) answer.q = r.q;
  else ++ik_failures_;
}

void SimPlant::command_joints(const robot::Joints& q_target, core::GripperAction gripper, double width) noexcept {
  core::RobotCommand cmd;
  for (int i = 0; i < core::kJoints; ++i) cmd.q_target[i] = q_target[i];
  cmd.gripper = gripper != sent_gripper_ ? gripper : core::GripperAction::kNone;
  cmd.gripper_width = width;
  if (gripper != core::GripperAction::kNone) sent_gripper_ = gripper;
  arm_->command(cmd);
}

}  // namespace surgauto::examples
