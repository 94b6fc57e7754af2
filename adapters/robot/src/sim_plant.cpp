// The simulated plant (sim_plant.hpp).
#include "surgauto/robot/sim_plant.hpp"

#include <algorithm>
#include <cmath>

#include "surgauto/io/input_error.hpp"

namespace surgauto::robot {
namespace {

Eigen::Isometry3d target_of(const core::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = p.orientation.normalized().toRotationMatrix();
  t.translation() = p.position;
  return t;
}

bool same(const core::Pose& a, const core::Pose& b) {
  return (a.position.array() == b.position.array()).all() && (a.orientation.coeffs().array() == b.orientation.coeffs().array()).all();
}

}  // namespace

SimPlant::SimPlant(const RobotModel& model, const std::vector<LinkPair>& skip, const scene::Board& board,
                   const Eigen::Vector3d& start, PlantOptions options, const PlantArmFactory& world)
    : board_(board), model_(model), options_(options) {
  if (!world) throw io::InputError("robot", 0, 0, "the plant was given no world to drive (a PlantArmFactory, sim::physics_world)");
  world_ = std::make_unique<CollisionWorld>(model_, skip);
  world_->set_board(board_);
  ik_ = std::make_unique<IkSolver>(*world_, options_.ik);
  planner_ = std::make_unique<JointPlanner>(*world_, options_.planner);
  // A far answer's straight path, densified, fits without allocating: 2 pi on a joint at path_step.
  path_.reserve(static_cast<std::size_t>(std::ceil(2.0 * 3.141592653589793 / options_.path_step)) + 16);
  rng_.s = options_.ik_seed * 0x9E3779B97F4A7C15ull + 1;
  // The start configuration: tool straight down at the start position, found from the Panda's
  // ready pose (the heading is what the nearest answer gives).
  Joints q_ready;
  q_ready << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  IkRequest rq;
  rq.target = Eigen::Isometry3d::Identity();
  rq.target.translation() = start;
  rq.mode = IkTarget::kVerticalGrasp;
  rq.q_current = q_ready.cwiseMax(world_->kinematics().soft_lower()).cwiseMin(world_->kinematics().soft_upper());
  rq.rng = rng_;
  const IkResult r = ik_->solve(rq);
  if (static_cast<int>(r.status) < 0)
    throw io::InputError("robot", 0, 0, std::string("no collision-free configuration at the start position: ") + ik_status_name(r.status));
  rng_ = r.rng;
  q_target_ = q_start_ = r.q;
  arm_ = world(world_->kinematics(), board_, r.q);
  arm_->step(0);
}

SimPlant::~SimPlant() = default;

bool SimPlant::acceptable(const IkResult& r, const Joints& q_current) const noexcept {
  // kSolved: the straight joint segment to the answer was checked free, whatever its length.
  const double jump = (r.q - q_current).cwiseAbs().maxCoeff();
  return r.status == IkStatus::kSolved || (static_cast<int>(r.status) >= 0 && jump <= options_.max_joint_jump);
}

IkResult SimPlant::solve_pose(const core::Pose& setpoint, const Joints& q_current, double finger,
                              const Joints* hint) noexcept {
  IkRequest req;
  req.target = target_of(setpoint);
  req.mode = IkTarget::kPose;
  req.q_current = q_current;
  req.finger = finger;
  if (hint != nullptr) {
    req.has_hint = true;
    req.q_hint = *hint;
  }
  req.rng = rng_;
  const IkResult r = ik_->solve(req);
  rng_ = r.rng;
  ++ik_calls_;
  if (r.starts > 1) ++ik_sampled_;
  if (r.status == IkStatus::kObstructed) ++ik_obstructed_;
  return r;
}

bool SimPlant::plan_around(const Joints& to) noexcept {
  if (!options_.plan_blocked_moves) return false;
  PlanRequest req;
  req.from = arm_->q();
  req.to = to;
  req.finger = 0.5 * arm_->state().gripper_width;
  req.seed = options_.ik_seed * 0x9E3779B97F4A7C15ull + static_cast<uint64_t>(plans_) + 1;
  JointPath p;
  try {
    p = planner_->plan(req);
  } catch (...) {  // std::bad_alloc: no path
    return false;
  }
  if (static_cast<int>(p.status) < 0 || p.waypoints.size() < 2) return false;
  ++plans_;
  path_.clear();
  for (std::size_t k = 1; k < p.waypoints.size(); ++k) add_to_path(p.waypoints[k - 1], p.waypoints[k]);
  path_next_ = 0;
  return true;
}

void SimPlant::add_to_path(const Joints& a, const Joints& b) noexcept {
  // Densified: the arm moves each joint on its own toward a target, so closely spaced targets
  // keep it on the certified straight pieces.
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).cwiseAbs().maxCoeff() / options_.path_step)));
  for (int i = 1; i <= n; ++i) path_.push_back(a + (b - a) * (static_cast<double>(i) / n));
}

IkOutcome SimPlant::command(const core::Pose& commanded, core::GripperAction gripper_event, double width) noexcept {
  IkOutcome o;
  core::Pose setpoint = commanded;
  setpoint.position += tool_offset_;
  if (path_next_ < path_.size()) {
    // Following a planned path: the next target once the arm reached this one; new set-points wait.
    if ((arm_->q() - path_[path_next_]).cwiseAbs().maxCoeff() <= options_.path_arrive) ++path_next_;
    if (path_next_ < path_.size()) {
      q_target_ = path_[path_next_];
      have_setpoint_ = false;  // the set-point is solved afresh after the path
      command_joints(q_target_, gripper_event, width);
      return o;
    }
    q_target_ = path_.back();
  }
  if (!have_setpoint_ || !same(setpoint, last_setpoint_)) {
    o.changed = true;
    // The answer the arm is moving to, while the last set-point was solved: the next answer
    // continues from it rather than from whichever random start lands nearest.
    const bool continuing = have_setpoint_ && ik_fail_run_ == 0;
    const IkResult r = solve_pose(setpoint, arm_->q(), 0.5 * arm_->state().gripper_width,
                                  continuing ? &q_target_ : nullptr);
    o.status = r.status;
    o.solved = acceptable(r, arm_->q());
    if (!o.solved && static_cast<int>(r.status) >= 0 && plan_around(r.q)) {
      o.solved = true;  // reached, the straight move blocked: the robot's planner goes around
      last_setpoint_ = setpoint;
      have_setpoint_ = false;
      ik_fail_run_ = 0;
      q_target_ = path_[path_next_];
      command_joints(q_target_, gripper_event, width);
      return o;
    }
    if (!o.solved) {
      // What is in the way: the pair of bodies closest at the best attempt (for the failure's reason).
      const CollisionReport c = world_->check(r.q, 0.5 * arm_->state().gripper_width);
      if (!c.free && c.body_a >= 0 && c.body_b >= 0) obstruction_ = world_->body_name(c.body_a) + " against " + world_->body_name(c.body_b);
      else obstruction_ = r.status == IkStatus::kSegmentBlocked ? "the straight joint move" : "";
    }
    if (o.solved && (r.q - arm_->q()).cwiseAbs().maxCoeff() > options_.follow_above) {
      // A far answer: followed along the segment that was checked, before any new set-point.
      path_.clear();
      add_to_path(arm_->q(), r.q);
      path_next_ = 0;
      ik_fail_run_ = 0;
      last_setpoint_ = setpoint;
      have_setpoint_ = false;
      q_target_ = path_[path_next_];
      command_joints(q_target_, gripper_event, width);
      return o;
    }
    if (o.solved) {
      q_target_ = r.q;
      ik_fail_run_ = 0;
    } else {
      ++ik_failures_;
      ++ik_fail_run_;
    }
    last_setpoint_ = setpoint;
    have_setpoint_ = true;
  } else {
    o.solved = ik_fail_run_ == 0;
  }
  command_joints(q_target_, gripper_event, width);
  return o;
}

void SimPlant::command_joints(const Joints& q_target, core::GripperAction gripper_event, double width) noexcept {
  // Within the soft limits, as a joint controller saturates its target: the arm, braking at its
  // acceleration limit, can stop a few microradians past a soft limit, and a path leaving from
  // there began with a target the arm refuses (JointReference::command); it kept the last one, and
  // the robot stood still for good (a Monte Carlo episode: the core waiting on it for 20 s).
  const Kinematics& kin = world_->kinematics();
  const Joints t = q_target.cwiseMax(kin.soft_lower()).cwiseMin(kin.soft_upper());
  core::RobotCommand cmd;
  for (int i = 0; i < core::kJoints; ++i) cmd.q_target[static_cast<std::size_t>(i)] = t[i];
  cmd.gripper = gripper_event;
  cmd.gripper_width = width;
  arm_->command(cmd);
}

void SimPlant::sync_held_ring() noexcept {
  const double finger = 0.5 * arm_->state().gripper_width;
  if (arm_->held_ring() == held_before_) {
    if (held_before_ >= 0) world_->update_ring_allowance(arm_->q(), finger, kRingTouchClear);
    return;
  }
  if (arm_->held_ring() >= 0) {
    const auto& r = arm_->rings()[static_cast<std::size_t>(arm_->held_ring())];
    world_->attach_ring(arm_->tcp_from_held_ring(), r.major_radius, r.minor_radius);
    world_->allow_ring_touches(arm_->q(), finger, kRingTouch);
  } else {
    world_->detach_ring();
  }
  held_before_ = arm_->held_ring();
}

void SimPlant::step(int64_t period_ns) noexcept {
  arm_->step(period_ns);
  if (!async_ik_) sync_held_ring();  // with async IK, solve() keeps the collision world
}

void SimPlant::ik_job(const core::Pose& setpoint, int64_t seq, IkJob& job) const noexcept {
  job.seq = seq;
  job.setpoint = setpoint;
  job.setpoint.position += tool_offset_;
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
    if (job.held >= 0) {
      world_->attach_ring(job.tcp_from_ring, job.ring_major, job.ring_minor);
      world_->allow_ring_touches(job.q_current, job.finger, kRingTouch);
    } else {
      world_->detach_ring();
    }
    held_before_ = job.held;
  } else if (job.held >= 0) {
    world_->update_ring_allowance(job.q_current, job.finger, kRingTouchClear);
  }
  const IkResult r = solve_pose(job.setpoint, job.q_current, job.finger);
  answer.seq = job.seq;
  answer.solved = acceptable(r, job.q_current);
  if (answer.solved) answer.q = r.q;
  else ++ik_failures_;
}

int SimPlant::rings_on_pegs() const noexcept {
  int n = 0;
  for (std::size_t i = 0; i < arm_->rings().size(); ++i) n += ring_placed(static_cast<int>(i)) ? 1 : 0;
  return n;
}

bool SimPlant::ring_placed(int index) const noexcept {
  if (index < 0 || index >= static_cast<int>(arm_->rings().size()) || index == arm_->held_ring()) return false;
  return arm_->ring_on_its_peg(index);
}

}  // namespace surgauto::robot
