#include "surgauto/robot/simulated_arm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace surgauto::robot {
namespace {

constexpr int64_t kMaxSubstepNs = 1000000;  // integration sub-step: at most 1 ms

Eigen::Isometry3d ring_pose(const scene::Ring& r) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), r.axis.normalized()).toRotationMatrix();
  t.translation() = r.centre;
  return t;
}


}  // namespace

SimulatedArm::SimulatedArm(const Kinematics& kinematics, const scene::Board& board, const Joints& q_start,
                           ArmOptions options)
    : kin_(kinematics), options_(options), board_(board), rings_(board.rings),
      q_(q_start.cwiseMax(kinematics.soft_lower()).cwiseMin(kinematics.soft_upper())),
      dq_(Joints::Zero()), target_(q_), width_(options.max_width), width_target_(options.max_width) {
  publish();
}

RobotStatus SimulatedArm::command(const core::RobotCommand& c) noexcept {
  if (!core::is_finite(c)) return RobotStatus::kRejectedNonFinite;
  Joints t;
  for (int i = 0; i < kJoints; ++i) t[i] = c.q_target[i];
  if (!kin_.within_soft_limits(t)) return RobotStatus::kRejectedLimits;
  // A new far target is approached on the straight segment to it, all the way (tick()); the same
  // target again keeps the mode it had.
  if (t != target_) synchronized_ = (t - q_).cwiseAbs().maxCoeff() > options_.synchronize_above;
  target_ = t;
  switch (c.gripper) {
    case core::GripperAction::kNone: break;
    case core::GripperAction::kOpen:
      closing_ = false;
      stalled_ = false;
      width_target_ = std::clamp(c.gripper_width, 0.0, options_.max_width);
      if (held_ >= 0) release();
      break;
    case core::GripperAction::kClose:
      closing_ = true;
      stalled_ = false;
      width_target_ = 0.0;
      break;
  }
  return RobotStatus::kOk;
}

RobotStatus SimulatedArm::step(int64_t period_ns) noexcept {
  if (period_ns > 0) {
    const int64_t n = (period_ns + kMaxSubstepNs - 1) / kMaxSubstepNs;
    const double dt = static_cast<double>(period_ns) / static_cast<double>(n) / 1e9;
    for (int64_t k = 0; k < n; ++k) tick(dt);
    time_ns_ += period_ns;
  }
  publish();
  return RobotStatus::kOk;
}

void SimulatedArm::drop_ring() noexcept {
  if (held_ < 0) return;
  release();
  stalled_ = false;  // nothing between the fingers now: they close on
}

bool SimulatedArm::move_ring(int index, const Eigen::Vector3d& centre) noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size()) || index == held_ || !centre.allFinite()) return false;
  rings_[index].centre = centre;
  return true;
}

void SimulatedArm::release() noexcept {
  scene::Ring& r = rings_[held_];
  r.centre.z() = board_.table_height + r.minor_radius;
  r.axis = Eigen::Vector3d::UnitZ();
  // A ring cannot come to rest through a peg: one whose tube would cut a peg slides off it, into
  // the threaded position when the peg is nearer the hole's middle than the tube's, else outward.
  // It rests clear of the peg by what the collision model of a held ring resolves: its capsules
  // reach up to 1 mm into the hole and 0.5 mm beyond the rim (CollisionWorld, ring_capsule_sagitta),
  // so a ring that comes down nearer than 2 mm inside or 1 mm outside rests there, against the peg
  // (one taken from 0.8 mm inside its peg was in contact with it in the model before it moved).
  for (const auto& p : board_.pegs) {
    Eigen::Vector2d d(r.centre.x() - p.base.x(), r.centre.y() - p.base.y());
    const double dist = d.norm(), inner = r.major_radius - r.minor_radius - p.radius,
                 outer = r.major_radius + r.minor_radius + p.radius;
    if (dist <= inner - 2e-3 || dist >= outer + 1e-3) continue;
    if (dist < 1e-9) d = Eigen::Vector2d(1, 0);
    const double to = dist < r.major_radius ? std::max(0.0, inner - 2e-3) : outer + 1e-3;
    const Eigen::Vector2d c = Eigen::Vector2d(p.base.x(), p.base.y()) + d.normalized() * to;
    r.centre.x() = c.x();
    r.centre.y() = c.y();
  }
  held_ = -1;
}

void SimulatedArm::tick(double dt) noexcept {
  // Joints: move toward the target, never faster than v_max, never accelerating faster than
  // a_max, braking in time (v <= sqrt(2 a |e|)) and landing exactly (v <= |e| / dt).
  // A far target (a wrist turning through its range): every joint at the same fraction of its
  // error per second, the slowest joint's pace, so the arm stays on the straight joint segment the
  // IK certified free (each joint on its own, one such move took the hand 13 cm off it, into a peg).
  const Joints err = target_ - q_;
  double pace = std::numeric_limits<double>::infinity();  // 1/s: speed / error, common to every joint
  if (synchronized_) {
    for (int i = 0; i < kJoints; ++i) {
      const double ei = std::abs(err[i]);
      if (ei < 1e-12) continue;
      const double vmax = options_.velocity_scale * kin_.max_velocity()[i];
      const double amax = options_.acceleration_scale * options_.max_acceleration[i];
      pace = std::min(pace, std::min({vmax, std::sqrt(2.0 * amax * ei), ei / dt}) / ei);
      pace = std::min(pace, (std::abs(dq_[i]) + amax * dt) / ei);  // what it can reach this tick: speeds stay in proportion
    }
  }
  for (int i = 0; i < kJoints; ++i) {
    const double vmax = options_.velocity_scale * kin_.max_velocity()[i];
    const double amax = options_.acceleration_scale * options_.max_acceleration[i];
    const double e = target_[i] - q_[i];
    double speed = std::min({vmax, std::sqrt(2.0 * amax * std::abs(e)), std::abs(e) / dt});
    if (std::isfinite(pace)) speed = std::min(speed, pace * std::abs(e));
    const double v_des = e >= 0 ? speed : -speed;
    const double v = std::clamp(v_des, dq_[i] - amax * dt, dq_[i] + amax * dt);
    q_[i] = std::clamp(q_[i] + v * dt, kin_.hard_lower()[i], kin_.hard_upper()[i]);
    dq_[i] = v;
  }
  // Gripper.
  if (!stalled_) {
    const double step = options_.finger_speed * dt;
    if (width_ < width_target_) width_ = std::min(width_target_, width_ + step);
    else if (width_ > width_target_) width_ = std::max(width_target_, width_ - step);
  }
  Frames f;
  kin_.frames(q_, f);
  const Eigen::Isometry3d tcp = kin_.tcp_from(f);
  if (closing_ && !stalled_ && held_ < 0) {
    for (std::size_t k = 0; k < rings_.size(); ++k) {
      scene::Ring& r = rings_[k];
      const double tube = 2.0 * r.minor_radius;
      if (width_ > tube) continue;
      // In the ring's plane: how far the TCP is from the tube's centre circle (radially), and the
      // height of the tube's centre relative to the TCP along the ring's axis (flat: vertical).
      const Eigen::Vector3d n = r.axis.normalized();
      const Eigen::Vector3d v = tcp.translation() - r.centre;
      const double h = v.dot(n);
      const Eigen::Vector3d in_plane = v - h * n;
      const double rho = in_plane.norm();
      if (rho < 1e-9) continue;
      const Eigen::Vector3d radial = in_plane / rho;
      const double across = std::abs(radial.dot(tcp.linear().col(1)));
      const double tube_above_tcp = -h;  // the tube's centre above the TCP (tool z down)
      if (std::abs(rho - r.major_radius) <= options_.grasp_capture && tube_above_tcp >= -options_.finger_tip_below &&
          tube_above_tcp <= options_.finger_pad_above && across >= std::cos(options_.grasp_max_misalignment)) {
        // The first finger to touch pushed the ring until the tube sits centred between the pads,
        // unless a peg inside the ring stops it (a ring resting against its peg): then it stays,
        // held off-centre between the pads.
        scene::Ring pushed = r;
        pushed.centre += radial * (rho - r.major_radius);
        bool blocked = false;
        for (const auto& p : board_.pegs) {
          const double d = std::hypot(pushed.centre.x() - p.base.x(), pushed.centre.y() - p.base.y());
          const double before = std::hypot(r.centre.x() - p.base.x(), r.centre.y() - p.base.y());
          const double inner = r.major_radius - r.minor_radius - p.radius;
          blocked = blocked || (before < r.major_radius && d > inner - 2e-3 && d > before);
        }
        if (!blocked) r.centre = pushed.centre;
        width_ = tube;
        stalled_ = true;
        held_ = static_cast<int>(k);
        tcp_from_ring_ = tcp.inverse() * ring_pose(r);
        break;
      }
    }
  }
  if (held_ >= 0) {
    const Eigen::Isometry3d pose = tcp * tcp_from_ring_;
    rings_[held_].centre = pose.translation();
    rings_[held_].axis = pose.linear().col(2);
  }
}

bool SimulatedArm::ring_on_its_peg(int index) const noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size()) || index == held_) return false;
  return scene::ring_on_its_peg(rings_[static_cast<std::size_t>(index)], board_);
}

bool SimulatedArm::ring_on_peg(int index, const scene::Peg& peg) const noexcept {
  if (index < 0 || index >= static_cast<int>(rings_.size()) || index == held_) return false;
  return scene::ring_threaded_on(rings_[static_cast<std::size_t>(index)], peg);
}

void SimulatedArm::publish() noexcept {
  state_.time_ns = time_ns_;
  for (int i = 0; i < kJoints; ++i) {
    state_.q[i] = q_[i];
    state_.dq[i] = dq_[i];
  }
  const Eigen::Isometry3d tcp = kin_.tcp(q_);
  state_.tcp_position = tcp.translation();
  state_.tcp_orientation = Eigen::Quaterniond(tcp.linear()).normalized();
  state_.gripper_width = width_;
  state_.gripper_grasped = closing_ && stalled_;
}

}  // namespace surgauto::robot
