// The physics world as a plant's world side (physics_arm.hpp).
#include "surgauto/sim/physics_arm.hpp"

#include <algorithm>
#include <cmath>

#include "surgauto/sim/verdict.hpp"

namespace surgauto::sim {
namespace {

ArmStart start_of(const robot::Joints& q, double opening) {
  ArmStart s;
  s.q = q;
  s.opening = opening;
  return s;
}

Eigen::Isometry3d ring_pose(const RingState& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), r.axis).toRotationMatrix();
  t.translation() = r.centre;
  return t;
}

}  // namespace

PhysicsArm::PhysicsArm(const robot::RobotModel& model, const robot::Kinematics& kinematics, const scene::Board& board,
                       const robot::Joints& q_start, const PhysicsArmOptions& options)
    : kin_(kinematics), options_(options), board_(board), rings_(board.rings) {
  world_ = std::make_unique<SimWorld>(board_, model, start_of(q_start, options.physics.finger_max_opening_m), options.physics,
                                      options.rest);
  reference_ = std::make_unique<robot::JointReference>(kin_, q_start, options.reference);
  step_ns_ = std::llround(options.physics.timestep_s * 1e9);
  held_hold_steps_ = std::max<int64_t>(1, std::llround(options.held_hold_s / options.physics.timestep_s));
  rings_before_ = rings_;
  goal_slot_.reserve(board_.rings.size());
  for (const auto& r : board_.rings) goal_slot_.push_back(r.target ? *r.target : scene::slot_of_peg(board_, scene::colour_name(r.colour)));
  publish();
}

robot::RobotStatus PhysicsArm::command(const core::RobotCommand& c) noexcept {
  if (!fault_.empty()) return robot::RobotStatus::kFault;
  // The reference refuses a non-finite command and a target outside the soft limits.
  const robot::RobotStatus s = reference_->command(c);
  if (s != robot::RobotStatus::kOk) return s;
  switch (c.gripper) {
    case core::GripperAction::kNone: break;
    case core::GripperAction::kOpen:
      world_->set_finger_opening(std::clamp(c.gripper_width, 0.0, options_.physics.finger_max_opening_m));
      break;
    case core::GripperAction::kClose: world_->set_finger_opening(0.0); break;
  }
  return robot::RobotStatus::kOk;
}

robot::RobotStatus PhysicsArm::step(int64_t period_ns) noexcept {
  if (!fault_.empty()) return robot::RobotStatus::kFault;
  if (period_ns > 0) time_ns_ += period_ns;
  const double dt = options_.physics.timestep_s;
  // The physics steps until it has reached the tick's time (it may end up to one step past it:
  // a step longer than the tick). Before the step that passes the tick, the state is kept to
  // interpolate from.
  while (physics_ns_ < time_ns_) {
    if (physics_ns_ + step_ns_ > time_ns_) keep_before_step();
    reference_->step(step_ns_);
    ArmJoints dq;
    for (int i = 0; i < robot::kJoints; ++i) dq[i] = reference_->dq()[i];
    Status st = world_->set_joint_targets(reference_->q(), dq);
    if (grip_off_steps_ > 0 && --grip_off_steps_ == 0) world_->set_grip_force_limit(options_.physics.finger_force_limit_n);
    if (st == Status::kOk) st = world_->step(dt);
    physics_ns_ += step_ns_;
    if (st != Status::kOk) {
      fault_ = std::string("physics: ") + status_name(st) + ": " +
               (world_->last_error().empty() ? world_->command_error() : world_->last_error());
      break;
    }
    update_held();
  }
  publish();
  return fault_.empty() ? robot::RobotStatus::kOk : robot::RobotStatus::kFault;
}

void PhysicsArm::keep_before_step() noexcept { read_world(before_, rings_before_); }

void PhysicsArm::read_world(core::RobotState& state, std::vector<scene::Ring>& rings) const noexcept {
  state = world_->robot_state();
  // A gripper reports no width below zero: pads closed on nothing press into their joint stops by
  // the constraint's softness (a fraction of a mm), which read as a negative, invalid width.
  state.gripper_width = std::max(0.0, state.gripper_width);
  for (std::size_t r = 0; r < rings.size(); ++r) {
    const RingState s = world_->ring(r);
    rings[r].centre = s.centre;
    rings[r].axis = s.axis;
  }
}

void PhysicsArm::update_held() noexcept {
  const int between = world_->ring_between_pads();
  if (between >= 0) {
    held_lost_steps_ = 0;
    if (held_ != between) {
      held_ = between;
      const ArmState a = world_->arm_state();
      tcp_from_ring_ = a.tcp.inverse() * ring_pose(world_->ring(static_cast<std::size_t>(held_)));
    }
  } else if (held_ >= 0 && ++held_lost_steps_ >= held_hold_steps_) {
    held_ = -1;
    held_lost_steps_ = 0;
  }
}

void PhysicsArm::publish() noexcept {
  read_world(state_, rings_);
  // Between two physics steps (a step longer than the tick): the state measured at the tick's time
  // is interpolated between the steps' states, so that it is new at every tick (a width held for
  // several ticks reads as a gripper that stopped). Exactly the step's state when the times meet.
  if (physics_ns_ > time_ns_ && physics_ns_ - step_ns_ < time_ns_) {
    const double f = static_cast<double>(time_ns_ - (physics_ns_ - step_ns_)) / static_cast<double>(step_ns_);
    const core::RobotState& a = before_;
    core::RobotState& b = state_;
    for (std::size_t j = 0; j < b.q.size(); ++j) {
      b.q[j] = a.q[j] + f * (b.q[j] - a.q[j]);
      b.dq[j] = a.dq[j] + f * (b.dq[j] - a.dq[j]);
    }
    b.tcp_position = a.tcp_position + f * (b.tcp_position - a.tcp_position);
    b.tcp_orientation = a.tcp_orientation.slerp(f, b.tcp_orientation).normalized();
    b.gripper_width = a.gripper_width + f * (b.gripper_width - a.gripper_width);
    if (f < 0.5) b.gripper_grasped = a.gripper_grasped;  // the nearer step's
    for (std::size_t r = 0; r < rings_.size(); ++r) {
      rings_[r].centre = rings_before_[r].centre + f * (rings_[r].centre - rings_before_[r].centre);
      const Eigen::Vector3d axis = rings_before_[r].axis + f * (rings_[r].axis - rings_before_[r].axis);
      if (axis.norm() > 1e-9) rings_[r].axis = axis.normalized();
    }
  }
  state_.time_ns = time_ns_;
  for (int i = 0; i < robot::kJoints; ++i) q_[i] = state_.q[static_cast<std::size_t>(i)];
}

bool PhysicsArm::ring_on_peg(int index, const scene::Peg& peg) const noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size()) || index == held_) return false;
  const std::size_t i = static_cast<std::size_t>(index);
  const RingState s = world_->ring(i);
  return s.rest_s >= options_.rest.min_rest_s && hole_around_peg_axis(s, board_.rings[i], peg, board_.table_height);
}

bool PhysicsArm::ring_on_its_peg(int index) const noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size())) return false;
  const scene::Peg* peg = scene::peg_in_slot(board_, goal_slot_[static_cast<std::size_t>(index)]);
  return peg != nullptr && ring_on_peg(index, *peg);
}

void PhysicsArm::drop_ring() noexcept {
  if (held_ < 0) return;
  world_->set_grip_force_limit(0.0);
  grip_off_steps_ = std::max<int64_t>(1, std::llround(options_.drop_force_off_s / options_.physics.timestep_s));
}

bool PhysicsArm::move_ring(int index, const Eigen::Vector3d& centre) noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size()) || index == held_ || !centre.allFinite()) return false;
  return world_->push_ring(index, centre, options_.push) == Status::kOk;
}

robot::PlantArmFactory physics_world(const robot::RobotModel& model, const PhysicsArmOptions& options) {
  return [model, options](const robot::Kinematics& kin, const scene::Board& board, const robot::Joints& q_start) {
    return std::unique_ptr<robot::PlantArm>(std::make_unique<PhysicsArm>(model, kin, board, q_start, options));
  };
}

}  // namespace surgauto::sim
