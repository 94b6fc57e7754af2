// Robot descriptions from flags and scenarios (robot_options.hpp).
#include "robot_options.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <mutex>

#include "cli_common.hpp"
#include "surgauto/io/number_format.hpp"
#include "surgauto/robot/collision_world.hpp"

namespace surgauto::harness {

bool RobotDescription::is_default() const {
  const robot::LoadOptions def;
  return urdf.empty() && skip.empty() && base_link == def.base_link && tcp_link == def.tcp_link && tcp_offset.empty() &&
         package_paths.empty();
}

void add_robot_flags(CLI::App* cmd, RobotFlags& f) {
  cmd->add_option("--urdf", f.urdf, "robot model (default: <fixtures>/robots/panda/panda.urdf)");
  cmd->add_option("--skip", f.skip, "self-collision skip list (default: <fixtures>/robots/panda/self_collision_skip.txt)");
  cmd->add_option("--base-link", f.base_link, "URDF link of the base frame (default panda_link0)");
  cmd->add_option("--tcp-link", f.tcp_link, "URDF link carrying the tool (default panda_hand_tcp; e.g. panda_link8 for the flange)");
  cmd->add_option("--tcp-offset", f.tcp_offset,
                  "tool centre point in the --tcp-link frame: x,y,z or x,y,z,qw,qx,qy,qz (m; unit quaternion)");
  cmd->add_option("--package-path", f.package_paths,
                  "directory searched for package://NAME/... meshes (as DIR/NAME/... or DIR/... when DIR is NAME); repeatable")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

void apply_robot_flags(const RobotFlags& f, RobotDescription& d) {
  // Paths absolute, so that a scenario written from them (a failed Monte Carlo episode) runs anywhere.
  auto absolute = [](const std::string& p) { return std::filesystem::absolute(p).lexically_normal().string(); };
  if (!f.urdf.empty()) d.urdf = absolute(f.urdf);
  if (!f.skip.empty()) d.skip = absolute(f.skip);
  if (!f.base_link.empty()) d.base_link = f.base_link;
  if (!f.tcp_link.empty()) d.tcp_link = f.tcp_link;
  if (!f.package_paths.empty()) {
    d.package_paths.clear();
    for (const std::string& p : f.package_paths) d.package_paths.push_back(absolute(p));
  }
  if (!f.tcp_offset.empty()) {
    const auto commas = std::count(f.tcp_offset.begin(), f.tcp_offset.end(), ',');
    if (commas != 2 && commas != 6)
      throw UsageError("--tcp-offset: expected x,y,z or x,y,z,qw,qx,qy,qz, got '" + f.tcp_offset + "'");
    const std::vector<double> v = parse_list("--tcp-offset", f.tcp_offset, commas == 2 ? 3 : 7);
    Eigen::Isometry3d t;
    std::string why;
    if (!robot::tcp_offset_from(v, t, why)) throw UsageError("--tcp-offset: " + why);
    d.tcp_offset = v;
  }
}

robot::LoadOptions load_options(const RobotDescription& d) {
  robot::LoadOptions o;
  o.base_link = d.base_link;
  o.tcp_link = d.tcp_link;
  o.package_paths = d.package_paths;
  if (!d.tcp_offset.empty()) {
    std::string why;
    if (!robot::tcp_offset_from(d.tcp_offset, o.tcp_offset, why)) throw UsageError("tool offset: " + why);
  }
  return o;
}

robot::RobotModel load_robot(const RobotDescription& d, const std::string& fixtures_dir) {
  const std::string path = d.urdf.empty() ? fixtures_dir + "/robots/panda/panda.urdf" : d.urdf;
  return robot::load_robot_model(path, load_options(d));
}

std::vector<robot::LinkPair> load_robot_skip(const RobotDescription& d, const robot::RobotModel& model,
                                             const std::string& fixtures_dir, std::string* note) {
  if (!d.skip.empty()) return robot::load_skip_list(d.skip, &model);
  // No list given: the Panda's when the model has every link it names (the project's Panda, or a
  // copy of it), else one derived from the model (neighbouring joints, and pairs touching in at
  // least 10 % of the sampled configurations: robot::derive_skip_list).
  std::vector<robot::LinkPair> panda = robot::load_skip_list(fixtures_dir + "/robots/panda/self_collision_skip.txt");
  auto has = [&](const std::string& link) {
    return std::any_of(model.shapes.begin(), model.shapes.end(), [&](const robot::CollisionShape& s) { return s.link == link; });
  };
  if (std::all_of(panda.begin(), panda.end(), [&](const robot::LinkPair& p) { return has(p.a) && has(p.b); })) return panda;
  // Derived once per description and process: a Monte Carlo loads the robot for every episode.
  static std::mutex mutex;
  static std::map<std::string, std::vector<robot::LinkPair>> derived_lists;
  std::string key = model.source + '\n' + d.base_link + '\n' + d.tcp_link;
  for (double v : d.tcp_offset) key += '\n' + io::format_double(v);
  for (const std::string& p : d.package_paths) key += '\n' + p;
  std::vector<robot::LinkPair> derived;
  {
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = derived_lists.find(key);
    if (it == derived_lists.end()) it = derived_lists.emplace(key, robot::derive_skip_list(model)).first;
    derived = it->second;
  }
  if (note)
    *note = "no --skip (robot.skip) for " + model.source + " and the Panda's list names links it does not have: " +
            std::to_string(derived.size()) +
            " pairs derived from the model (neighbouring joints, and pairs touching in at least 10 % of 500 sampled "
            "configurations: overlaps by design); `surgauto skip-list` prints them";
  return derived;
}

void print_model_warnings(const std::string& command, const robot::RobotModel& model) {
  for (const std::string& w : model.warnings) std::fprintf(stderr, "surgauto %s: warning: %s\n", command.c_str(), w.c_str());
}

void print_robot_notes(const std::string& command, const RobotDescription& d, const std::string& fixtures_dir) {
  const robot::RobotModel model = load_robot(d, fixtures_dir);
  print_model_warnings(command, model);
  std::string note;
  (void)load_robot_skip(d, model, fixtures_dir, &note);
  if (!note.empty()) std::fprintf(stderr, "surgauto %s: note: %s\n", command.c_str(), note.c_str());
}

}  // namespace surgauto::harness
