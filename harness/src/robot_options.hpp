#pragma once
// Which robot description a command uses: the URDF, its self-collision skip list, the base and
// tool links and the tool offset, and where package:// meshes are looked for. The same on every
// robot command (fk, ik, run, montecarlo: --urdf, --skip, --base-link, --tcp-link, --tcp-offset,
// --package-path) and in scenario files (the `robot:` mapping).
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "surgauto/robot/robot_model.hpp"

namespace surgauto::harness {

struct RobotDescription {
  std::string urdf;  ///< empty: <fixtures>/robots/panda/panda.urdf
  std::string skip;  ///< empty: <fixtures>/robots/panda/self_collision_skip.txt
  std::string base_link = robot::LoadOptions{}.base_link;
  std::string tcp_link = robot::LoadOptions{}.tcp_link;
  std::vector<double> tcp_offset;          ///< empty: none; else x,y,z or x,y,z,qw,qx,qy,qz (checked)
  std::vector<std::string> package_paths;  ///< searched first for package:// meshes
  /// The project's own Panda with its own tool: nothing given.
  bool is_default() const;
};

/// The command-line flags of a robot description, written into `d` when given.
struct RobotFlags {
  std::string urdf, skip, base_link, tcp_link, tcp_offset;
  std::vector<std::string> package_paths;
};
void add_robot_flags(CLI::App* cmd, RobotFlags& flags);
/// Applies the flags that were given over `d` (a scenario's, or the default); a malformed
/// --tcp-offset is a UsageError naming the flag.
void apply_robot_flags(const RobotFlags& flags, RobotDescription& d);

robot::LoadOptions load_options(const RobotDescription& d);
/// Loads the URDF (the fixtures' Panda when d.urdf is empty) with d's links and offset.
robot::RobotModel load_robot(const RobotDescription& d, const std::string& fixtures_dir);
/// The skip list of d, its link names checked against model. When d.skip is empty: the fixtures'
/// Panda list if the model has every link it names, else one derived from the model
/// (robot::derive_skip_list), and then `note` (when given) says so.
std::vector<robot::LinkPair> load_robot_skip(const RobotDescription& d, const robot::RobotModel& model,
                                             const std::string& fixtures_dir, std::string* note = nullptr);
/// "surgauto <command>: warning: ..." on stderr for each of the model's warnings.
void print_model_warnings(const std::string& command, const robot::RobotModel& model);
/// The model's warnings and, when its skip list is derived, a note saying so (stderr).
void print_robot_notes(const std::string& command, const RobotDescription& d, const std::string& fixtures_dir);

}  // namespace surgauto::harness
