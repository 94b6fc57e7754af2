#include "surgauto/sim/sim_world.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <mutex>

#include <mujoco/mujoco.h>

#include "names.hpp"

namespace surgauto::sim {
namespace {

/// MuJoCo's default error handler prints and calls exit(); this one throws, so that a model or a
/// step MuJoCo cannot do becomes a SimError (the step is then abandoned and the data reset).
[[noreturn]] void throw_mujoco_error(const char* msg) { throw SimError(std::string("MuJoCo: ") + msg); }
/// The default warning handler prints and appends to MUJOCO_LOG.TXT in the working directory;
/// warnings are counted in mjData::warning, which the world checks after every step.
void ignore_mujoco_warning(const char*) {}

void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &throw_mujoco_error;
    mju_user_warning = &ignore_mujoco_warning;
  });
}

int id_of(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw SimError(std::string("sim: the compiled world has no '") + name + "'");
  return id;
}

/// Moves `value` toward `goal` by at most `max_step`; returns the rate it moved at (per second).
double ramp(double& value, double goal, double max_step, double dt) {
  const double d = goal - value;
  if (std::abs(d) <= max_step) {
    value = goal;
    return d / dt;
  }
  value += d > 0 ? max_step : -max_step;
  return (d > 0 ? max_step : -max_step) / dt;
}

constexpr int kCheckedWarnings[] = {mjWARN_INERTIA, mjWARN_CONTACTFULL, mjWARN_CNSTRFULL,
                                    mjWARN_BADQPOS, mjWARN_BADQVEL,     mjWARN_BADQACC};
const char* warning_text(int w) {
  switch (w) {
    case mjWARN_INERTIA: return "singular inertia";
    case mjWARN_CONTACTFULL: return "contact list full (raise size.nconmax)";
    case mjWARN_CNSTRFULL: return "constraint rows full (raise size.njmax)";
    case mjWARN_BADQPOS: return "bad number in qpos";
    case mjWARN_BADQVEL: return "bad number in qvel";
    case mjWARN_BADQACC: return "bad number in qacc (unstable: MuJoCo reset the data)";
    default: return "warning";
  }
}

}  // namespace

struct SimWorld::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int hand_body = -1;
  int hand_qpos[4]{}, hand_dof[4]{}, hand_act[4]{};
  int finger_qpos[2]{}, finger_dof[2]{}, finger_act[2]{}, pad_geom[2]{}, finger_body[2]{-1, -1};
  // The arm (arm == true): its joints' addresses, limits and targets; the tag of each RobotModel shape.
  bool arm = false;
  ArmStart arm_start;
  std::array<std::string, robot::kJoints> arm_names;
  int arm_qpos[robot::kJoints]{}, arm_dof[robot::kJoints]{}, arm_act[robot::kJoints]{}, tcp_site = -1;
  ArmJoints arm_lower, arm_upper, arm_max_velocity, goal_q, goal_dq;
  std::vector<std::pair<BodyKind, int>> arm_shape_tag;
  std::vector<int> ring_body, ring_qpos, ring_dof;
  std::vector<std::pair<BodyKind, int>> geom_tag;  ///< by geom id
  // Commands: the goal the caller set and the commanded (ramped) value the servos track.
  Eigen::Vector3d goal_pos, cmd_pos;
  double goal_yaw = 0, cmd_yaw = 0, goal_opening = 0, cmd_opening = 0;
  std::vector<int64_t> rest_steps;
  bool pad_on_ring = false;  ///< a pad touched a ring at the end of the last step
  // The push in progress (push_ring): ring, target, settings, steps left.
  int push_ring = -1;
  Eigen::Vector3d push_target = Eigen::Vector3d::Zero();
  Push push{};
  int64_t push_steps = 0;
  int warnings[mjNWARNING]{};

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

const char* status_name(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kNonFiniteCommand: return "non-finite command";
    case Status::kOutOfRange: return "out of range";
    case Status::kBadDuration: return "bad duration";
    case Status::kPhysicsError: return "physics error";
    case Status::kFailed: return "failed (reset first)";
    case Status::kBadSize: return "bad size";
    case Status::kWrongWorld: return "wrong world";
  }
  return "unknown";
}

const char* body_kind_name(BodyKind k) noexcept {
  switch (k) {
    case BodyKind::kTable: return "table";
    case BodyKind::kFloor: return "floor";
    case BodyKind::kPeg: return "peg";
    case BodyKind::kRing: return "ring";
    case BodyKind::kPad: return "pad";
    case BodyKind::kPalm: return "palm";
    case BodyKind::kArm: return "arm";
  }
  return "unknown";
}

namespace {
void check_rest_rule(const RestRule& rest) {
  if (!(rest.max_linear_speed_m_s > 0) || !(rest.max_angular_speed_rad_s > 0) || !(rest.min_rest_s >= 0) ||
      !std::isfinite(rest.max_linear_speed_m_s + rest.max_angular_speed_rad_s + rest.min_rest_s))
    throw SimError("sim: rest rule: speeds must be > 0 and the duration >= 0, all finite");
}
}  // namespace

SimWorld::SimWorld(const scene::Board& board, const PhysicsSettings& settings, const HandStart& hand, const RestRule& rest)
    : board_(board), settings_(settings), hand_start_(hand), rest_(rest), impl_(std::make_unique<Impl>()) {
  check_rest_rule(rest);
  mjcf_ = world_mjcf(board, settings, hand);
  load();
}

SimWorld::SimWorld(const scene::Board& board, const robot::RobotModel& robot, const ArmStart& start,
                   const PhysicsSettings& settings, const RestRule& rest)
    : board_(board), settings_(settings), rest_(rest), impl_(std::make_unique<Impl>()) {
  check_rest_rule(rest);
  mjcf_ = world_mjcf(board, settings, robot, start);
  Impl& w = *impl_;
  w.arm = true;
  w.arm_start = start;
  hand_start_.opening = start.opening;
  for (int j = 0; j < robot::kJoints; ++j) {
    const auto& spec = robot.joints[static_cast<size_t>(j)];
    w.arm_names[static_cast<size_t>(j)] = spec.name;
    w.arm_lower[j] = spec.hard_lower;
    w.arm_upper[j] = spec.hard_upper;
    w.arm_max_velocity[j] = spec.max_velocity;
  }
  for (const auto& c : robot.shapes) {
    const bool hand = std::find(robot.hand_links.begin(), robot.hand_links.end(), c.link) != robot.hand_links.end();
    w.arm_shape_tag.push_back(hand ? std::pair{BodyKind::kPalm, 0} : std::pair{BodyKind::kArm, c.moving_frame});
  }
  load();
}

void SimWorld::load() {
  install_handlers();
  Impl& w = *impl_;
  const scene::Board& board = board_;
  // The model from memory: a VFS holding the one file (the struct is ~2 MB in 2.2.2: on the heap).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* file = "surgauto_world.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(mjcf_.size())) != 0)
    throw SimError("sim: could not make the model's file in MuJoCo's VFS");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), file)], mjcf_.data(), mjcf_.size());
  char error[1000] = "";
  try {
    w.m = mj_loadXML(file, vfs.get(), error, sizeof error);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  if (!w.m) throw SimError(std::string("sim: MuJoCo refused the world: ") + error);
  w.d = mj_makeData(w.m);
  if (!w.d) throw SimError("sim: MuJoCo could not allocate the world's data");

  if (w.arm) {
    for (int j = 0; j < robot::kJoints; ++j) {
      const char* name = w.arm_names[static_cast<size_t>(j)].c_str();
      const int jid = id_of(w.m, mjOBJ_JOINT, name);
      w.arm_qpos[j] = w.m->jnt_qposadr[jid];
      w.arm_dof[j] = w.m->jnt_dofadr[jid];
      w.arm_act[j] = id_of(w.m, mjOBJ_ACTUATOR, name);
    }
    w.tcp_site = id_of(w.m, mjOBJ_SITE, kTcpSite);
  } else {
    w.hand_body = id_of(w.m, mjOBJ_BODY, kHandBody);
    for (int j = 0; j < 4; ++j) {
      const int jid = id_of(w.m, mjOBJ_JOINT, kHandJoints[j]);
      w.hand_qpos[j] = w.m->jnt_qposadr[jid];
      w.hand_dof[j] = w.m->jnt_dofadr[jid];
      w.hand_act[j] = id_of(w.m, mjOBJ_ACTUATOR, kHandJoints[j]);
    }
  }
  for (int s = 0; s < 2; ++s) {
    const int jid = id_of(w.m, mjOBJ_JOINT, kFingerJoints[s]);
    w.finger_qpos[s] = w.m->jnt_qposadr[jid];
    w.finger_dof[s] = w.m->jnt_dofadr[jid];
    w.finger_act[s] = id_of(w.m, mjOBJ_ACTUATOR, kFingerJoints[s]);
    w.pad_geom[s] = id_of(w.m, mjOBJ_GEOM, kPadGeoms[s]);
    w.finger_body[s] = id_of(w.m, mjOBJ_BODY, kFingerBodies[s]);
  }
  for (size_t i = 0; i < board.rings.size(); ++i) {
    const int b = id_of(w.m, mjOBJ_BODY, ring_body_name(static_cast<int>(i)).c_str());
    const int jid = w.m->body_jntadr[b];
    w.ring_body.push_back(b);
    w.ring_qpos.push_back(w.m->jnt_qposadr[jid]);
    w.ring_dof.push_back(w.m->jnt_dofadr[jid]);
  }
  w.geom_tag.assign(static_cast<size_t>(w.m->ngeom), {BodyKind::kTable, 0});
  for (int g = 0; g < w.m->ngeom; ++g) {
    const int b = w.m->geom_bodyid[g];
    const char* name = mj_id2name(w.m, mjOBJ_GEOM, g);
    const std::string n = name ? name : "";
    auto& tag = w.geom_tag[static_cast<size_t>(g)];
    if (n == kFloorGeom) tag = {BodyKind::kFloor, 0};
    else if (n == kTableGeom) tag = {BodyKind::kTable, 0};
    else if (n == kPalmGeom) tag = {BodyKind::kPalm, 0};
    else if (b == w.finger_body[0]) tag = {BodyKind::kPad, 0};
    else if (b == w.finger_body[1]) tag = {BodyKind::kPad, 1};
    else if (n.rfind("arm", 0) == 0 && n.size() > 3 && std::isdigit(static_cast<unsigned char>(n[3])))
      tag = w.arm_shape_tag.at(std::stoul(n.substr(3)));
    else if (auto it = std::find(w.ring_body.begin(), w.ring_body.end(), b); it != w.ring_body.end())
      tag = {BodyKind::kRing, static_cast<int>(it - w.ring_body.begin())};
    else
      for (size_t p = 0; p < board.pegs.size(); ++p)
        if (n == peg_geom_name(static_cast<int>(p))) tag = {BodyKind::kPeg, static_cast<int>(p)};
  }
  restart();
}

SimWorld::~SimWorld() = default;

void SimWorld::reset() { restart(); }

void SimWorld::restart() {
  Impl& w = *impl_;
  mj_resetData(w.m, w.d);
  for (int s = 0; s < 2; ++s) {
    w.m->actuator_forcerange[2 * w.finger_act[s]] = -settings_.finger_force_limit_n;
    w.m->actuator_forcerange[2 * w.finger_act[s] + 1] = settings_.finger_force_limit_n;
    w.d->qpos[w.finger_qpos[s]] = hand_start_.opening / 2;
  }
  if (w.arm) {
    for (int j = 0; j < robot::kJoints; ++j) w.d->qpos[w.arm_qpos[j]] = w.d->ctrl[w.arm_act[j]] = w.arm_start.q[j];
    w.goal_q = w.arm_start.q;
    w.goal_dq.setZero();
  } else {
    w.d->qpos[w.hand_qpos[3]] = hand_start_.yaw;
    for (int j = 0; j < 3; ++j) w.d->ctrl[w.hand_act[j]] = 0;
    w.d->ctrl[w.hand_act[3]] = hand_start_.yaw;
  }
  w.goal_pos = w.cmd_pos = hand_start_.position;
  w.goal_yaw = w.cmd_yaw = hand_start_.yaw;
  w.goal_opening = w.cmd_opening = hand_start_.opening;
  w.rest_steps.assign(board_.rings.size(), 0);
  w.pad_on_ring = false;
  w.push_ring = -1;
  w.push_steps = 0;
  std::fill(std::begin(w.warnings), std::end(w.warnings), 0);
  for (int s = 0; s < 2; ++s) w.d->ctrl[w.finger_act[s]] = hand_start_.opening / 2;
  mj_forward(w.m, w.d);
  steps_ = 0;
  failed_ = false;
  last_error_.clear();
  command_error_.clear();
}

Status SimWorld::set_hand_target(const HandPose& target) {
  if (impl_->arm) {
    command_error_ = "set_hand_target: this world has the arm; give it joint targets";
    return Status::kWrongWorld;
  }
  if (!target.position.allFinite() || !std::isfinite(target.yaw)) return Status::kNonFiniteCommand;
  impl_->goal_pos = target.position;
  impl_->goal_yaw = target.yaw;
  return Status::kOk;
}

Status SimWorld::set_joint_targets(std::span<const double> q, std::span<const double> dq) {
  Impl& w = *impl_;
  auto refuse = [&](Status s, std::string why) {
    command_error_ = "set_joint_targets: " + std::move(why);
    return s;
  };
  if (!w.arm) return refuse(Status::kWrongWorld, "this world has the free-floating gripper, not an arm");
  const size_t n = robot::kJoints;
  if (q.size() != n)
    return refuse(Status::kBadSize, std::to_string(q.size()) + " positions, the arm has " + std::to_string(n) + " joints");
  if (!dq.empty() && dq.size() != n)
    return refuse(Status::kBadSize, std::to_string(dq.size()) + " velocities, the arm has " + std::to_string(n) + " joints");
  for (size_t j = 0; j < n; ++j) {
    const int i = static_cast<int>(j);
    if (!std::isfinite(q[j]) || (!dq.empty() && !std::isfinite(dq[j])))
      return refuse(Status::kNonFiniteCommand, "joint " + std::to_string(j + 1) + " (" + w.arm_names[j] + ") target is not finite");
    if (q[j] < w.arm_lower[i] || q[j] > w.arm_upper[i])
      return refuse(Status::kOutOfRange, "joint " + std::to_string(j + 1) + " (" + w.arm_names[j] + ") position " +
                                             std::to_string(q[j]) + " outside [" + std::to_string(w.arm_lower[i]) + ", " +
                                             std::to_string(w.arm_upper[i]) + "]");
    if (!dq.empty() && std::abs(dq[j]) > w.arm_max_velocity[i])
      return refuse(Status::kOutOfRange, "joint " + std::to_string(j + 1) + " (" + w.arm_names[j] + ") velocity " +
                                             std::to_string(dq[j]) + " beyond " + std::to_string(w.arm_max_velocity[i]));
  }
  for (int j = 0; j < robot::kJoints; ++j) {
    w.goal_q[j] = q[static_cast<size_t>(j)];
    w.goal_dq[j] = dq.empty() ? 0.0 : dq[static_cast<size_t>(j)];
  }
  return Status::kOk;
}

Status SimWorld::set_finger_opening(double opening_m) {
  if (!std::isfinite(opening_m)) return Status::kNonFiniteCommand;
  if (opening_m < 0 || opening_m > settings_.finger_max_opening_m) return Status::kOutOfRange;
  // A new opening starts from where the pads are, as a real gripper's move does (not from the
  // last command: pads closed on a tube to a command of 0 would first wait out the ramp from 0 up
  // to the tube before letting it go).
  if (opening_m != impl_->goal_opening) impl_->cmd_opening = std::clamp(finger_opening(), 0.0, settings_.finger_max_opening_m);
  impl_->goal_opening = opening_m;
  return Status::kOk;
}

Status SimWorld::set_grip_force_limit(double force_n) {
  if (!std::isfinite(force_n)) return Status::kNonFiniteCommand;
  if (force_n < 0 || force_n > settings_.finger_force_limit_n) return Status::kOutOfRange;
  for (int s = 0; s < 2; ++s) {
    impl_->m->actuator_forcerange[2 * impl_->finger_act[s]] = -force_n;
    impl_->m->actuator_forcerange[2 * impl_->finger_act[s] + 1] = force_n;
  }
  return Status::kOk;
}

Status SimWorld::step(double duration_s) {
  if (failed_) return Status::kFailed;
  const double dt = settings_.timestep_s;
  const double n = duration_s / dt;
  if (!std::isfinite(n) || n < 0.5 || n > 1e9) return Status::kBadDuration;
  const double whole = std::round(n);
  if (std::abs(n - whole) > 1e-9 * whole) return Status::kBadDuration;
  try {
    for (int64_t k = 0; k < static_cast<int64_t>(whole); ++k) one_step();
  } catch (const SimError& e) {
    last_error_ = e.what();
    failed_ = true;
    mj_resetData(impl_->m, impl_->d);  // the data's stack was left mid-step
    return Status::kPhysicsError;
  }
  return Status::kOk;
}

void SimWorld::one_step() {
  Impl& w = *impl_;
  mjModel* m = w.m;
  mjData* d = w.d;
  const double dt = settings_.timestep_s;
  // The free gripper's commanded pose moves toward the goal at bounded speed; its rate is fed
  // forward. The arm's servos track the joint targets as given (the robot side plans them).
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();
  double yaw_rate = 0;
  if (w.arm) {
    for (int j = 0; j < robot::kJoints; ++j) d->ctrl[w.arm_act[j]] = w.goal_q[j];
  } else {
    const Eigen::Vector3d to_goal = w.goal_pos - w.cmd_pos;
    const double dist = to_goal.norm(), max_step = settings_.hand_max_speed_m_s * dt;
    if (dist <= max_step) {
      vel = to_goal / dt;
      w.cmd_pos = w.goal_pos;
    } else {
      vel = to_goal * (settings_.hand_max_speed_m_s / dist);
      w.cmd_pos += to_goal * (max_step / dist);
    }
    yaw_rate = ramp(w.cmd_yaw, w.goal_yaw, settings_.hand_max_yaw_rate_rad_s * dt, dt);
    for (int j = 0; j < 3; ++j) d->ctrl[w.hand_act[j]] = w.cmd_pos[j] - hand_start_.position[j];
    d->ctrl[w.hand_act[3]] = w.cmd_yaw;
  }
  const double open_rate = ramp(w.cmd_opening, w.goal_opening, settings_.finger_speed_m_s * dt, dt);
  for (int s = 0; s < 2; ++s) d->ctrl[w.finger_act[s]] = w.cmd_opening / 2;
  m->opt.noslip_iterations = (!settings_.noslip_only_while_gripping || w.pad_on_ring) ? settings_.noslip_iterations : 0;

  if (w.push_ring >= 0) {
    // The push: a bounded horizontal spring-damper on the ring's centre, then nothing.
    double* f = d->xfrc_applied + 6 * w.ring_body[static_cast<size_t>(w.push_ring)];
    if (w.push_steps > 0) {
      const double* x = d->xipos + 3 * w.ring_body[static_cast<size_t>(w.push_ring)];
      const double* v = d->qvel + w.ring_dof[static_cast<size_t>(w.push_ring)];
      Eigen::Vector2d force(w.push.stiffness_n_per_m * (w.push_target.x() - x[0]) - w.push.damping_n_s_per_m * v[0],
                            w.push.stiffness_n_per_m * (w.push_target.y() - x[1]) - w.push.damping_n_s_per_m * v[1]);
      if (force.norm() > w.push.max_force_n) force *= w.push.max_force_n / force.norm();
      f[0] = force.x();
      f[1] = force.y();
      --w.push_steps;
    } else {
      f[0] = f[1] = 0.0;
      w.push_ring = -1;
    }
  }
  mj_step1(m, d);
  // Gravity (and Coriolis) compensation and velocity feed-forward, at the current state:
  // qfrc_applied = qfrc_bias + damping * commanded rate, so the joint damping acts on the rate error.
  if (w.arm) {
    for (int j = 0; j < robot::kJoints; ++j)
      d->qfrc_applied[w.arm_dof[j]] = d->qfrc_bias[w.arm_dof[j]] + settings_.arm_damping_n_m_s_per_rad * w.goal_dq[j];
  } else {
    for (int j = 0; j < 3; ++j)
      d->qfrc_applied[w.hand_dof[j]] = d->qfrc_bias[w.hand_dof[j]] + settings_.hand_damping_n_s_per_m * vel[j];
    d->qfrc_applied[w.hand_dof[3]] = d->qfrc_bias[w.hand_dof[3]] + settings_.hand_yaw_damping_n_m_s_per_rad * yaw_rate;
  }
  for (int s = 0; s < 2; ++s)
    d->qfrc_applied[w.finger_dof[s]] = d->qfrc_bias[w.finger_dof[s]] + settings_.finger_damping_n_s_per_m * open_rate / 2;
  mj_step2(m, d);
  ++steps_;

  for (int warning : kCheckedWarnings) {
    if (d->warning[warning].number > w.warnings[warning]) {
      w.warnings[warning] = d->warning[warning].number;
      throw SimError(std::string("MuJoCo: ") + warning_text(warning) + " at step " + std::to_string(steps_));
    }
  }
  w.pad_on_ring = false;
  for (int i = 0; i < d->ncon; ++i) {
    const auto& a = w.geom_tag[static_cast<size_t>(d->contact[i].geom1)];
    const auto& b = w.geom_tag[static_cast<size_t>(d->contact[i].geom2)];
    if ((a.first == BodyKind::kPad && b.first == BodyKind::kRing) || (a.first == BodyKind::kRing && b.first == BodyKind::kPad))
      w.pad_on_ring = true;
  }
  for (size_t r = 0; r < w.ring_dof.size(); ++r) {
    const double* v = d->qvel + w.ring_dof[r];
    const double lin = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    const double ang = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
    w.rest_steps[r] = (lin < rest_.max_linear_speed_m_s && ang < rest_.max_angular_speed_rad_s) ? w.rest_steps[r] + 1 : 0;
  }
}

Status SimWorld::push_ring(int index, const Eigen::Vector3d& target, const Push& push) {
  Impl& w = *impl_;
  if (index < 0 || index >= static_cast<int>(w.ring_body.size())) return Status::kOutOfRange;
  if (!target.allFinite() || !std::isfinite(push.stiffness_n_per_m) || !std::isfinite(push.damping_n_s_per_m) ||
      !std::isfinite(push.max_force_n) || !std::isfinite(push.duration_s))
    return Status::kNonFiniteCommand;
  if (w.push_ring >= 0) {  // the one before lets go
    double* f = w.d->xfrc_applied + 6 * w.ring_body[static_cast<size_t>(w.push_ring)];
    f[0] = f[1] = 0.0;
  }
  w.push_ring = index;
  w.push_target = target;
  w.push = push;
  w.push_steps = std::max<int64_t>(1, std::llround(push.duration_s / settings_.timestep_s));
  return Status::kOk;
}

bool SimWorld::pushing() const noexcept { return impl_->push_ring >= 0; }

std::size_t SimWorld::ring_count() const noexcept { return impl_->ring_body.size(); }

RingState SimWorld::ring(std::size_t r) const noexcept {
  const Impl& w = *impl_;
  RingState rs;
  if (r >= w.ring_body.size()) return rs;
  const double* x = w.d->xpos + 3 * w.ring_body[r];
  const double* R = w.d->xmat + 9 * w.ring_body[r];
  rs.centre = {x[0], x[1], x[2]};
  rs.axis = Eigen::Vector3d(R[2], R[5], R[8]).normalized();
  const double* v = w.d->qvel + w.ring_dof[r];
  rs.linear_speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  rs.angular_speed = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
  rs.rest_s = static_cast<double>(w.rest_steps[r]) * settings_.timestep_s;
  return rs;
}

int SimWorld::contact_count() const noexcept { return impl_->d->ncon; }
int SimWorld::max_contacts_used() const noexcept { return impl_->d->maxuse_con; }
int SimWorld::max_rows_used() const noexcept { return impl_->d->maxuse_efc; }

Contact SimWorld::contact(int i, bool with_force) const noexcept {
  const Impl& w = *impl_;
  Contact k;
  if (i < 0 || i >= w.d->ncon) return k;
  const mjContact& c = w.d->contact[i];
  std::tie(k.kind1, k.index1) = w.geom_tag[static_cast<size_t>(c.geom1)];
  std::tie(k.kind2, k.index2) = w.geom_tag[static_cast<size_t>(c.geom2)];
  k.depth_m = -c.dist;
  if (!with_force) return k;
  mjtNum f[6];
  mj_contactForce(w.m, w.d, i, f);
  k.normal_force_n = f[0];
  k.friction_force_n = std::hypot(f[1], f[2]);
  return k;
}

int SimWorld::ring_between_pads() const noexcept {
  const Impl& w = *impl_;
  // Which ring each pad touches (the first found); the grasp is a ring both touch.
  int touched[2][2] = {{-1, -1}, {-1, -1}};  // [pad][slot]: up to two rings per pad
  for (int i = 0; i < w.d->ncon; ++i) {
    const auto& a = w.geom_tag[static_cast<size_t>(w.d->contact[i].geom1)];
    const auto& b = w.geom_tag[static_cast<size_t>(w.d->contact[i].geom2)];
    const std::pair<BodyKind, int>* pad = a.first == BodyKind::kPad ? &a : b.first == BodyKind::kPad ? &b : nullptr;
    const std::pair<BodyKind, int>* ring = a.first == BodyKind::kRing ? &a : b.first == BodyKind::kRing ? &b : nullptr;
    if (!pad || !ring || pad->second < 0 || pad->second > 1) continue;
    int* t = touched[pad->second];
    if (t[0] < 0 || t[0] == ring->second) t[0] = ring->second;
    else if (t[1] < 0) t[1] = ring->second;
  }
  for (int r : touched[0])
    if (r >= 0 && (r == touched[1][0] || r == touched[1][1])) return r;
  return -1;
}

WorldState SimWorld::state() const {
  const Impl& w = *impl_;
  WorldState s;
  s.time_s = time_s();
  s.table_height = board_.table_height;
  for (size_t r = 0; r < w.ring_body.size(); ++r) s.rings.push_back(ring(r));
  return s;
}

std::vector<Contact> SimWorld::contacts() const {
  const Impl& w = *impl_;
  std::vector<Contact> out;
  for (int i = 0; i < w.d->ncon; ++i) out.push_back(contact(i));
  return out;
}

HandPose SimWorld::hand_pose() const {
  if (impl_->arm) {
    const Eigen::Isometry3d tcp = arm_state().tcp;
    return {tcp.translation(), std::atan2(tcp.linear()(1, 0), tcp.linear()(0, 0))};
  }
  const double* x = impl_->d->xpos + 3 * impl_->hand_body;
  return {{x[0], x[1], x[2]}, impl_->d->qpos[impl_->hand_qpos[3]]};
}

bool SimWorld::has_arm() const noexcept { return impl_->arm; }

ArmState SimWorld::arm_state() const {
  const Impl& w = *impl_;
  ArmState a;
  a.time_s = time_s();
  a.finger_opening = finger_opening();
  if (!w.arm) return a;
  for (int j = 0; j < robot::kJoints; ++j) {
    a.q[j] = w.d->qpos[w.arm_qpos[j]];
    a.dq[j] = w.d->qvel[w.arm_dof[j]];
  }
  const double* p = w.d->site_xpos + 3 * w.tcp_site;
  const double* R = w.d->site_xmat + 9 * w.tcp_site;  // row-major
  a.tcp.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  a.tcp.linear() << R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8];
  const double finger_speed = std::abs(w.d->qvel[w.finger_dof[0]]) + std::abs(w.d->qvel[w.finger_dof[1]]);
  a.grasped = w.cmd_opening == w.goal_opening && a.finger_opening > w.cmd_opening + 0.001 && finger_speed < 0.005;
  return a;
}

core::RobotState SimWorld::robot_state() const {
  const ArmState a = arm_state();
  core::RobotState r;
  r.time_ns = steps_ * static_cast<int64_t>(std::llround(settings_.timestep_s * 1e9));
  for (int j = 0; j < robot::kJoints; ++j) {
    r.q[static_cast<size_t>(j)] = a.q[j];
    r.dq[static_cast<size_t>(j)] = a.dq[j];
  }
  r.tcp_position = a.tcp.translation();
  r.tcp_orientation = Eigen::Quaterniond(a.tcp.linear()).normalized();
  r.gripper_width = a.finger_opening;
  r.gripper_grasped = a.grasped;
  return r;
}

double SimWorld::finger_opening() const {
  return impl_->d->qpos[impl_->finger_qpos[0]] + impl_->d->qpos[impl_->finger_qpos[1]];
}

double SimWorld::time_s() const noexcept { return static_cast<double>(steps_) * settings_.timestep_s; }
std::span<const double> SimWorld::qpos() const noexcept { return {impl_->d->qpos, static_cast<size_t>(impl_->m->nq)}; }
std::span<const double> SimWorld::qvel() const noexcept { return {impl_->d->qvel, static_cast<size_t>(impl_->m->nv)}; }
const mjModel_* SimWorld::model() const noexcept { return impl_->m; }
const mjData_* SimWorld::data() const noexcept { return impl_->d; }

}  // namespace surgauto::sim
