// `surgauto ik` and `surgauto fk`: the robot adapter from the command line.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "cli_common.hpp"
#include "robot_options.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/robot/collision_world.hpp"
#include "surgauto/robot/ik.hpp"
#include "surgauto/robot/kinematics.hpp"
#include "surgauto/robot/robot_model.hpp"
#include "surgauto/scene/board.hpp"

namespace surgauto::harness {
namespace {

struct RobotFiles {
  std::string fixtures;  // --fixtures, else SURGAUTO_FIXTURES_DIR (environment, then compiled in)
  RobotFlags flags;      // --urdf, --skip, --base-link, --tcp-link, --tcp-offset, --package-path
  RobotDescription robot;
};

void add_file_options(CLI::App* cmd, RobotFiles& f) {
  cmd->add_option("--fixtures", f.fixtures, "fixtures directory (default: $SURGAUTO_FIXTURES_DIR or the source tree's)");
  add_robot_flags(cmd, f.flags);
}

std::string resolve(RobotFiles& f) {
  apply_robot_flags(f.flags, f.robot);
  return f.fixtures.empty() ? robot::default_fixtures_dir() : f.fixtures;
}

robot::Joints to_joints(const std::vector<double>& v) {
  robot::Joints q;
  for (int i = 0; i < robot::kJoints; ++i) q[i] = v[static_cast<std::size_t>(i)];
  return q;
}

std::string join(const robot::Joints& q) {
  std::string s;
  for (int i = 0; i < robot::kJoints; ++i) {
    if (i) s += ',';
    io::append_double(s, q[i]);
  }
  return s;
}

void print_pose(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  const Eigen::Vector3d p = t.translation();
  std::printf("position: %s,%s,%s\n", io::format_double(p.x()).c_str(), io::format_double(p.y()).c_str(),
              io::format_double(p.z()).c_str());
  Eigen::Quaterniond qc = q.normalized();
  if (qc.w() < 0) qc.coeffs() = -qc.coeffs();
  std::printf("orientation_wxyz: %s,%s,%s,%s\n", io::format_double(qc.w()).c_str(),
              io::format_double(qc.x()).c_str(), io::format_double(qc.y()).c_str(), io::format_double(qc.z()).c_str());
}

}  // namespace

void register_robot_commands(CLI::App& app) {
  // ---- fk -----------------------------------------------------------------------------------
  auto fk_files = std::make_shared<RobotFiles>();
  auto fk_joints = std::make_shared<std::string>();
  CLI::App* fk = app.add_subcommand("fk", "tool centre point pose of a joint configuration");
  fk->add_option("--joints", *fk_joints, "q1,...,q7 in rad")->required();
  add_file_options(fk, *fk_files);
  fk->callback([fk_files, fk_joints] {
    command_exit_code() = run_guarded("fk", [&] {
      const std::string dir = resolve(*fk_files);
      const robot::RobotModel model = load_robot(fk_files->robot, dir);
      print_model_warnings("fk", model);
      const robot::Kinematics kin(model);
      const robot::Joints q = to_joints(parse_list("--joints", *fk_joints, robot::kJoints));
      print_pose(kin.tcp(q));
      if (!kin.within_soft_limits(q)) std::printf("note: outside the soft joint limits\n");
      return static_cast<int>(kExitOk);
    });
  });

  // ---- skip-list ----------------------------------------------------------------------------
  auto sl_files = std::make_shared<RobotFiles>();
  CLI::App* sl = app.add_subcommand("skip-list", "self-collision skip list of a robot description (the one run and montecarlo use)");
  add_file_options(sl, *sl_files);
  sl->callback([sl_files] {
    command_exit_code() = run_guarded("skip-list", [&] {
      const std::string dir = resolve(*sl_files);
      const robot::RobotModel model = load_robot(sl_files->robot, dir);
      print_model_warnings("skip-list", model);
      std::string note;
      const auto skip = load_robot_skip(sl_files->robot, model, dir, &note);
      std::printf("# self-collision skip list of %s (%zu pairs)\n", model.source.c_str(), skip.size());
      if (!note.empty()) std::printf("# %s\n", note.c_str());
      for (const robot::LinkPair& p : skip) std::printf("%s %s\n", p.a.c_str(), p.b.c_str());
      return static_cast<int>(kExitOk);
    });
  });

  // ---- ik -----------------------------------------------------------------------------------
  struct IkArgs {
    RobotFiles files;
    std::string pose, from, obstacles;
    uint64_t seed = 1;
    double width = 0.08;
    double clearance = 0.0;
    int samples = robot::IkOptions{}.max_samples;
  };
  auto a = std::make_shared<IkArgs>();
  CLI::App* ik = app.add_subcommand("ik", "collision-free joint configuration for a tool pose");
  ik->add_option("--pose", a->pose,
                 "x,y,z (vertical grasp: tool z down, yaw free) or x,y,z,qw,qx,qy,qz (full pose)")->required();
  ik->add_option("--seed", a->seed, "seed of the sampling generator (same seed, same answer)");
  ik->add_option("--obstacles", a->obstacles, "scene YAML: its table and pegs are obstacles (default: none)");
  ik->add_option("--from", a->from, "current configuration q1,...,q7 (default: the ready pose)");
  ik->add_option("--width", a->width, "gripper width, m (default 0.08: open)");
  ik->add_option("--clearance", a->clearance, "minimum distance counted as free, m (default 0)");
  ik->add_option("--samples", a->samples, "sampled starts after the warm start");
  add_file_options(ik, a->files);
  ik->callback([a] {
    command_exit_code() = run_guarded("ik", [&] {
      const std::string dir = resolve(a->files);
      const robot::RobotModel model = load_robot(a->files.robot, dir);
      print_model_warnings("ik", model);
      const auto skip = load_robot_skip(a->files.robot, model, dir);
      robot::CollisionWorld world(model, skip);
      if (!a->obstacles.empty()) world.set_board(scene::load_board(a->obstacles));
      if (!(a->width >= 0 && a->width <= 2 * model.finger_max))
        throw UsageError("--width: expected 0 .. " + io::format_double(2 * model.finger_max) + " m");
      if (!(a->clearance >= 0 && std::isfinite(a->clearance))) throw UsageError("--clearance: expected >= 0");
      if (a->samples < 0 || a->samples > 10000) throw UsageError("--samples: expected 0 .. 10000");

      robot::IkRequest req;
      req.finger = 0.5 * a->width;
      req.rng.s = a->seed;
      req.q_current = a->from.empty() ? robot::Joints((robot::Joints() << 0, -0.785398163397448, 0, -2.35619449019234,
                                                          0, 1.5707963267949, 0.785398163397448).finished())
                                      : to_joints(parse_list("--from", a->from, robot::kJoints));
      const auto commas = std::count(a->pose.begin(), a->pose.end(), ',');
      if (commas != 2 && commas != 6)
        throw UsageError("--pose: expected x,y,z or x,y,z,qw,qx,qy,qz, got '" + a->pose + "'");
      const std::vector<double> p = parse_list("--pose", a->pose, commas == 2 ? 3 : 7);
      req.target.setIdentity();
      req.target.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
      if (p.size() == 7) {
        Eigen::Quaterniond q(p[3], p[4], p[5], p[6]);
        if (!(q.norm() > 1e-9)) throw UsageError("--pose: the quaternion must not be zero");
        req.target.linear() = q.normalized().toRotationMatrix();
        req.mode = robot::IkTarget::kPose;
      } else {
        req.target.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // tool z down
        req.mode = robot::IkTarget::kVerticalGrasp;
      }
      robot::IkOptions opt;
      opt.clearance = a->clearance;
      opt.max_samples = a->samples;
      opt.local_samples = std::min(opt.local_samples, a->samples);
      const robot::IkSolver solver(world, opt);
      const robot::IkResult r = solver.solve(req);
      const bool answer = static_cast<int>(r.status) >= 0;
      std::printf("status: %s\n", robot::ik_status_name(r.status));
      std::printf("mode: %s\n", req.mode == robot::IkTarget::kPose ? "pose" : "vertical_grasp");
      std::printf("%s: %s\n", answer ? "joints" : "best_attempt", join(r.q).c_str());
      std::printf("position_error_m: %s\n", io::format_double(r.position_error).c_str());
      std::printf("orientation_error_deg: %s\n", io::format_double(r.orientation_error * 180.0 / 3.14159265358979323846).c_str());
      std::printf("clearance_m: %s\n", io::format_double(r.clearance).c_str());
      std::printf("segment_free: %s\n", r.segment_free ? "yes" : "no");
      std::printf("starts: %d\n", r.starts);
      if (!answer) {
        const char* why = r.status == robot::IkStatus::kUnreachable
                              ? "no start converged to the pose within the soft joint limits"
                              : "every configuration reaching the pose collides";
        std::printf("why: %s\n", why);
        return static_cast<int>(kExitTaskFailed);
      }
      return static_cast<int>(kExitOk);
    });
  });
}

}  // namespace surgauto::harness
