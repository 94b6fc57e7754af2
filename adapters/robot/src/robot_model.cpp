#include "surgauto/robot/robot_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include "surgauto/io/input_error.hpp"
#include "surgauto/io/read_file.hpp"

namespace surgauto::robot {
namespace {

namespace fs = std::filesystem;

// Line numbers of <link>, <joint> and <collision> elements (urdfdom does not keep them).
struct Lines {
  std::map<std::string, int64_t> link, joint, collision;  // collision key: link + "/" + name
  // Per link, the lines of its <collision> and <visual> elements in file order (urdfdom keeps
  // that order; unnamed elements are common in URDFs from xacro).
  std::map<std::string, std::vector<int64_t>> collisions, visuals;
  int64_t nth(const std::map<std::string, std::vector<int64_t>>& m, const std::string& l, std::size_t k) const {
    auto it = m.find(l);
    return it == m.end() || k >= it->second.size() ? of_link(l) : it->second[k];
  }
  int64_t of_link(const std::string& n) const { auto it = link.find(n); return it == link.end() ? 0 : it->second; }
  int64_t of_joint(const std::string& n) const { auto it = joint.find(n); return it == joint.end() ? 0 : it->second; }
  int64_t of_collision(const std::string& l, const std::string& c) const {
    auto it = collision.find(l + "/" + c);
    return it == collision.end() ? of_link(l) : it->second;
  }
};

// Captures urdfdom's console_bridge messages instead of printing them.
class CaptureOutput : public console_bridge::OutputHandler {
 public:
  CaptureOutput() { console_bridge::useOutputHandler(this); }
  ~CaptureOutput() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) last_error = text;
  }
  std::string last_error;
};

bool parse_number(const char* text, double& out) {
  if (text == nullptr) return false;
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0' && std::isfinite(out);
}

// Syntax check with line numbers, the checks urdfdom reports badly (joints without limits),
// and the line map for later messages.
Lines pre_parse(const std::string& xml, const std::string& name) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw io::InputError(name, doc.ErrorLineNum(), 0,
                         std::string("not well-formed XML: ") + doc.ErrorStr());
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (robot == nullptr) throw io::InputError(name, 1, 0, "expected a <robot> root element (URDF)");
  Lines lines;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const char* ln = l->Attribute("name");
    if (ln == nullptr) throw io::InputError(name, l->GetLineNum(), 0, "<link> without a name");
    lines.link[ln] = l->GetLineNum();
    for (auto* c = l->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision")) {
      const char* cn = c->Attribute("name");
      if (cn) lines.collision[std::string(ln) + "/" + cn] = c->GetLineNum();
      lines.collisions[ln].push_back(c->GetLineNum());
    }
    for (auto* v = l->FirstChildElement("visual"); v; v = v->NextSiblingElement("visual"))
      lines.visuals[ln].push_back(v->GetLineNum());
  }
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const char* jn = j->Attribute("name");
    const char* type = j->Attribute("type");
    if (jn == nullptr) throw io::InputError(name, j->GetLineNum(), 0, "<joint> without a name");
    lines.joint[jn] = j->GetLineNum();
    const std::string t = type ? type : "";
    if (t == "revolute" || t == "prismatic") {
      const tinyxml2::XMLElement* lim = j->FirstChildElement("limit");
      if (lim == nullptr)
        throw io::InputError(name, j->GetLineNum(), 0,
                             "joint '" + std::string(jn) + "' (" + t + ") has no <limit>");
      double v = 0;
      for (const char* attr : {"lower", "upper", "velocity"})
        if (!parse_number(lim->Attribute(attr), v))
          throw io::InputError(name, lim->GetLineNum(), 0,
                               "joint '" + std::string(jn) + "': <limit> needs a finite '" + attr + "'");
    }
  }
  // The joints must form a tree: urdfdom links a cycle with shared pointers that are never freed.
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const tinyxml2::XMLElement* pe = j->FirstChildElement("parent");
    const tinyxml2::XMLElement* ce = j->FirstChildElement("child");
    const char* parent = pe ? pe->Attribute("link") : nullptr;
    const char* child = ce ? ce->Attribute("link") : nullptr;
    if (parent == nullptr || child == nullptr) continue;  // urdfdom says which is missing
    const std::string jn = j->Attribute("name");
    if (std::string(parent) == child)
      throw io::InputError(name, j->GetLineNum(), 0, "joint '" + jn + "': link '" + child + "' is its own parent");
    if (!parent_of.emplace(child, parent).second)
      throw io::InputError(name, j->GetLineNum(), 0, "joint '" + jn + "': link '" + child + "' already has a parent");
  }
  for (const auto& [start, first_parent] : parent_of) {
    (void)first_parent;
    std::string at = start;
    for (std::size_t steps = 0; parent_of.count(at); ++steps) {
      at = parent_of.at(at);
      if (at == start || steps > parent_of.size())
        throw io::InputError(name, lines.link.count(start) ? lines.link.at(start) : 0, 0,
                             "the joints form a cycle through link '" + start + "'");
    }
  }
  return lines;
}

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

// Resolves a mesh reference (relative to the URDF's directory, absolute, file:// or package://);
// empty when not found. package://NAME/REST: each search directory D as D/NAME/REST, or D/REST
// when D is named NAME; then the URDF's directory and its parents the same way; then
// $ROS_PACKAGE_PATH.
std::string resolve_mesh(const std::string& ref, const std::string& base_dir, const std::vector<std::string>& package_paths) {
  std::string s = ref;
  if (s.rfind("file://", 0) == 0) s = s.substr(7);
  if (s.rfind("package://", 0) == 0) {
    const std::string rest = s.substr(10);
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos) return {};
    const std::string pkg = rest.substr(0, slash), inner = rest.substr(slash + 1);
    std::error_code ec;
    auto in = [&](const fs::path& d) -> std::string {
      if (d.filename() == pkg && fs::is_regular_file(d / inner, ec)) return (d / inner).lexically_normal().string();
      if (fs::is_regular_file(d / pkg / inner, ec)) return (d / pkg / inner).lexically_normal().string();
      return {};
    };
    for (const std::string& d : package_paths)
      if (std::string hit = in(fs::path(d)); !hit.empty()) return hit;
    for (fs::path d = fs::absolute(base_dir.empty() ? "." : base_dir, ec); !d.empty(); d = d.parent_path()) {
      if (std::string hit = in(d); !hit.empty()) return hit;
      if (d == d.parent_path()) break;
    }
    if (const char* env = std::getenv("ROS_PACKAGE_PATH"); env && *env) {
      std::stringstream dirs(env);
      for (std::string d; std::getline(dirs, d, ':');)
        if (!d.empty())
          if (std::string hit = in(fs::path(d)); !hit.empty()) return hit;
    }
    return {};
  }
  fs::path p(s);
  if (p.is_relative()) p = fs::path(base_dir.empty() ? "." : base_dir) / p;
  std::error_code ec;
  return fs::is_regular_file(p, ec) ? p.lexically_normal().string() : std::string();
}

struct Place {  // where a link sits: see CollisionShape
  int frame = 0;
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  bool slid = false;
};

struct Piece {
  const urdf::Collision* c;
  Eigen::Isometry3d pose;
  bool used = false;
};

// What reading collision meshes needs: where to look, and the meshes read so far (a file used
// twice at the same scale is read once).
struct MeshContext {
  std::string base_dir;
  const std::vector<std::string>* package_paths;
  std::map<std::pair<std::string, std::array<double, 3>>, std::shared_ptr<const MeshData>> cache;
};

void add_link_shapes(const urdf::Link& link, const Place& place, const std::string& name,
                     const Lines& lines, MeshContext& meshes, RobotModel& model) {
  std::vector<Piece> cylinders, spheres;
  auto make = [&](ShapeType type, const std::string& cname, const Eigen::Isometry3d& pose) {
    CollisionShape s;
    s.link = link.name;
    s.name = cname;
    s.type = type;
    s.moving_frame = place.frame;
    if (place.slid) {
      s.frame_from_slide = place.a;
      s.slide_axis = place.axis;
      s.slide_from_shape = place.b * pose;
    } else {
      s.frame_from_slide = place.a * pose;
    }
    return s;
  };
  for (std::size_t k = 0; k < link.collision_array.size(); ++k) {
    const auto& c = link.collision_array[k];
    if (!c || !c->geometry) continue;
    const Eigen::Isometry3d pose = to_iso(c->origin);
    const int64_t line = lines.nth(lines.collisions, link.name, k);
    const std::string cname = c->name.empty() ? "collision" + std::to_string(k) : c->name;
    switch (c->geometry->type) {
      case urdf::Geometry::CYLINDER: cylinders.push_back({c.get(), pose}); break;
      case urdf::Geometry::SPHERE: spheres.push_back({c.get(), pose}); break;
      case urdf::Geometry::BOX: {
        const auto& box = static_cast<const urdf::Box&>(*c->geometry);
        CollisionShape s = make(ShapeType::kBox, cname, pose);
        s.box_size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
        if (!(s.box_size.minCoeff() > 0))
          throw io::InputError(name, line, 0, "link '" + link.name + "': box with a non-positive side");
        model.shapes.push_back(s);
        break;
      }
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(*c->geometry);
        const std::string resolved = resolve_mesh(mesh.filename, meshes.base_dir, *meshes.package_paths);
        if (resolved.empty())
          throw io::InputError(name, line, 0, "link '" + link.name + "': collision mesh '" + mesh.filename +
                               "' not found (relative to " + (meshes.base_dir.empty() ? "." : meshes.base_dir) +
                               ", or package:// in the package path, the URDF's directory and its parents, $ROS_PACKAGE_PATH)");
        const std::array<double, 3> scale{mesh.scale.x, mesh.scale.y, mesh.scale.z};
        std::shared_ptr<const MeshData>& data = meshes.cache[{resolved, scale}];
        if (!data) {
          try {
            data = std::make_shared<const MeshData>(read_mesh(resolved, Eigen::Vector3d(scale[0], scale[1], scale[2])));
          } catch (const io::InputError& e) {
            throw io::InputError(name, line, 0, "link '" + link.name + "': collision mesh '" + mesh.filename +
                                 "' does not read: " + e.what());
          }
        }
        CollisionShape s = make(ShapeType::kMesh, cname, pose);
        s.mesh = data;
        model.shapes.push_back(s);
        model.meshes.push_back(resolved);
        break;
      }
    }
  }
  constexpr double kTol = 1e-6;
  for (auto& cyl : cylinders) {
    const auto& g = static_cast<const urdf::Cylinder&>(*cyl.c->geometry);
    const Eigen::Vector3d axis = cyl.pose.linear().col(2);
    const Eigen::Vector3d c = cyl.pose.translation();
    const Eigen::Vector3d ends[2] = {c + 0.5 * g.length * axis, c - 0.5 * g.length * axis};
    Piece* found[2] = {nullptr, nullptr};
    for (int e = 0; e < 2; ++e)
      for (auto& sp : spheres) {
        const auto& sg = static_cast<const urdf::Sphere&>(*sp.c->geometry);
        if (!sp.used && std::abs(sg.radius - g.radius) < 1e-9 &&
            (sp.pose.translation() - ends[e]).norm() < kTol && &sp != found[0]) {
          found[e] = &sp;
          break;
        }
      }
    if (!found[0] || !found[1] || !(g.radius > 0) || !(g.length >= 0)) {
      std::ostringstream msg;
      msg << "link '" << link.name << "': cylinder '" << cyl.c->name
          << "' is not a capsule triple (needs two spheres of radius " << g.radius
          << " centred on its end faces, within " << kTol << " m)";
      throw io::InputError(name, lines.of_collision(link.name, cyl.c->name), 0, msg.str());
    }
    found[0]->used = found[1]->used = true;
    CollisionShape s = make(ShapeType::kCapsule, cyl.c->name, cyl.pose);
    s.radius = g.radius;
    s.length = g.length;
    model.shapes.push_back(s);
  }
  for (const auto& sp : spheres)
    if (!sp.used)
      throw io::InputError(name, lines.of_collision(link.name, sp.c->name), 0,
                           "link '" + link.name + "': sphere '" + sp.c->name +
                           "' is not part of a capsule triple (no cylinder ends at its centre)");
}

}  // namespace

RobotModel parse_robot_model(const std::string& xml, const std::string& name,
                             const std::string& base_dir, const LoadOptions& options) {
  const Lines lines = pre_parse(xml, name);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    CaptureOutput capture;
    try {
      urdf = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      throw io::InputError(name, 0, 0, std::string("not a valid URDF: ") + e.what());
    }
    if (!urdf)
      throw io::InputError(name, 0, 0, "not a valid URDF: " +
                           (capture.last_error.empty() ? std::string("urdfdom rejected it") : capture.last_error));
  }
  RobotModel model;
  model.name = urdf->getName();
  model.source = name;
  model.base_link = options.base_link;
  model.tcp_link = options.tcp_link;

  urdf::LinkConstSharedPtr base = urdf->getLink(options.base_link);
  urdf::LinkConstSharedPtr tcp = urdf->getLink(options.tcp_link);
  if (!base || !tcp) {
    std::vector<urdf::LinkSharedPtr> links;
    urdf->getLinks(links);
    std::vector<std::string> names;
    for (const auto& l : links) names.push_back(l->name);
    std::sort(names.begin(), names.end());
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    if (!base)
      throw io::InputError(name, 0, 0, "no link named '" + options.base_link +
                           "' for the base (--base-link, robot.base_link); the links are: " + list);
    throw io::InputError(name, 0, 0, "no link named '" + options.tcp_link +
                         "' for the tool centre point (--tcp-link, robot.tcp_link; a franka_ros Panda: --tcp-link "
                         "panda_hand --tcp-offset 0,0,0.1034); the links are: " + list);
  }

  // The chain: walk up from the tool centre point to the base.
  std::vector<urdf::JointConstSharedPtr> chain;
  std::vector<urdf::LinkSharedPtr> all_links;
  urdf->getLinks(all_links);
  for (urdf::LinkConstSharedPtr l = tcp; l != base;) {
    if (!l) throw io::InputError(name, 0, 0, "a joint on the chain names a missing parent link");
    urdf::JointConstSharedPtr j = l->parent_joint;
    if (chain.size() > all_links.size())  // a link made its own ancestor
      throw io::InputError(name, lines.of_link(l->name), 0, "the links above '" + l->name + "' form a loop");
    if (!j)
      throw io::InputError(name, lines.of_link(options.tcp_link), 0,
                           "link '" + options.tcp_link + "' is not below '" + options.base_link + "'");
    chain.insert(chain.begin(), j);
    l = urdf->getLink(j->parent_link_name);
  }
  int revolute = 0;
  for (const auto& j : chain) {
    if (j->type == urdf::Joint::REVOLUTE) {
      ++revolute;
    } else if (j->type != urdf::Joint::FIXED) {
      throw io::InputError(name, lines.of_joint(j->name), 0, "joint '" + j->name +
                           "' on the chain to the tool must be revolute (with limits) or fixed");
    }
  }
  if (revolute != kJoints)
    throw io::InputError(name, 0, 0, "expected " + std::to_string(kJoints) +
                         " revolute joints from '" + options.base_link + "' to '" + options.tcp_link +
                         "', found " + std::to_string(revolute));

  // Fold fixed joints in, record the joint specs, then place every link below the base.
  std::map<std::string, bool> on_chain;
  for (const auto& j : chain) on_chain[j->name] = true;
  std::map<std::string, Place> places;
  Place p0;
  places[base->name] = p0;
  std::vector<urdf::LinkConstSharedPtr> stack{base};
  std::set<std::string> hand_parents;  // links a finger joint rides on
  int next_joint = 0;
  std::size_t visited = 0;
  while (!stack.empty()) {
    urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    if (++visited > all_links.size())
      throw io::InputError(name, lines.of_link(link->name), 0, "the link tree has a loop at '" + link->name + "'");
    const Place here = places.at(link->name);
    for (const auto& j : link->child_joints) {
      const Eigen::Isometry3d origin = to_iso(j->parent_to_joint_origin_transform);
      const int64_t line = lines.of_joint(j->name);
      Place p = here;
      if (j->type == urdf::Joint::FIXED) {
        if (p.slid) p.b = p.b * origin; else p.a = p.a * origin;
      } else if (j->type == urdf::Joint::REVOLUTE && on_chain.count(j->name) && !here.slid) {
        if (next_joint >= kJoints) throw io::InputError(name, line, 0, "more than 7 revolute joints on the chain");
        JointSpec& spec = model.joints[next_joint];
        spec.name = j->name;
        spec.origin = here.a * origin;
        spec.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
        if (!(spec.axis.norm() > 0.5)) throw io::InputError(name, line, 0, "joint '" + j->name + "': zero axis");
        spec.axis.normalize();
        if (!j->limits) throw io::InputError(name, line, 0, "joint '" + j->name + "' has no limits");
        spec.hard_lower = j->limits->lower;
        spec.hard_upper = j->limits->upper;
        spec.max_velocity = j->limits->velocity;
        spec.max_effort = j->limits->effort;
        spec.soft_lower = spec.hard_lower;
        spec.soft_upper = spec.hard_upper;
        if (j->safety) {
          spec.soft_lower = j->safety->soft_lower_limit;
          spec.soft_upper = j->safety->soft_upper_limit;
        }
        if (!(spec.hard_lower < spec.hard_upper) || !(spec.soft_lower < spec.soft_upper) ||
            spec.soft_lower < spec.hard_lower || spec.soft_upper > spec.hard_upper || !(spec.max_velocity > 0))
          throw io::InputError(name, line, 0, "joint '" + j->name +
                               "': limits must satisfy hard_lower <= soft_lower < soft_upper <= hard_upper and velocity > 0");
        ++next_joint;
        p = Place{};
        p.frame = next_joint;
      } else if (j->type == urdf::Joint::PRISMATIC && !here.slid && !on_chain.count(j->name)) {
        if (!j->limits || j->limits->lower != 0.0 || !(j->limits->upper > 0))
          throw io::InputError(name, line, 0, "finger joint '" + j->name + "' needs limits 0 .. open (> 0)");
        p.a = p.a * origin;
        p.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
        p.b = Eigen::Isometry3d::Identity();
        p.slid = true;
        if (model.finger_joints.empty() || j->limits->upper < model.finger_max) model.finger_max = j->limits->upper;
        model.finger_joints.push_back(j->name);
        hand_parents.insert(link->name);
      } else {
        throw io::InputError(name, line, 0, "joint '" + j->name +
                             "' is neither on the arm chain nor a finger (prismatic on the hand)");
      }
      places[j->child_link_name] = p;
      urdf::LinkConstSharedPtr child = urdf->getLink(j->child_link_name);
      if (child) stack.push_back(child);
    }
  }
  // What the collision world exempts, from the tree (not by name): the links whose height never
  // changes (on the base, or moved only by a first joint about the vertical) and the hand.
  const Eigen::Vector3d first_axis = model.joints[0].origin.linear() * model.joints[0].axis;
  const bool first_vertical = std::abs(first_axis.z()) > 1.0 - 1e-9;
  for (const auto& entry : places) {
    const Place& pl = entry.second;
    if (!pl.slid && (pl.frame == 0 || (pl.frame == 1 && first_vertical))) model.mounted_links.push_back(entry.first);
    if (pl.slid || hand_parents.count(entry.first)) model.hand_links.push_back(entry.first);
  }
  model.flange_from_tcp = places.at(tcp->name).a;
  // The offset only when given: a product with the identity could still turn a -0 into +0.
  if (!(options.tcp_offset.matrix().array() == Eigen::Matrix4d::Identity().array()).all()) {
    if (!options.tcp_offset.matrix().allFinite())
      throw io::InputError(name, 0, 0, "the tool centre point offset is not finite");
    model.flange_from_tcp = model.flange_from_tcp * options.tcp_offset;
  }

  // Shapes, in a fixed order (the file's link order would do, but sort by name for stability).
  MeshContext meshes{base_dir, &options.package_paths, {}};
  for (const auto& entry : places) {
    const std::string& lname = entry.first;
    const auto& place = entry.second;
    urdf::LinkConstSharedPtr link = urdf->getLink(lname);
    add_link_shapes(*link, place, name, lines, meshes, model);
    // Visual meshes are not used: one that does not resolve is a warning.
    for (std::size_t k = 0; k < link->visual_array.size(); ++k) {
      const auto& v = link->visual_array[k];
      if (!v || !v->geometry || v->geometry->type != urdf::Geometry::MESH) continue;
      const auto& mesh = static_cast<const urdf::Mesh&>(*v->geometry);
      const std::string resolved = resolve_mesh(mesh.filename, base_dir, options.package_paths);
      if (resolved.empty())
        model.warnings.push_back(name + ":" + std::to_string(lines.nth(lines.visuals, lname, k)) + ": link '" + lname +
                                 "': visual mesh '" + mesh.filename + "' not found (not used: only collision geometry counts)");
      else
        model.meshes.push_back(resolved);
    }
  }
  return model;
}

RobotModel load_robot_model(const std::string& path, const LoadOptions& options) {
  return parse_robot_model(io::read_input_file(path, "cannot open the URDF file"), path, fs::path(path).parent_path().string(), options);
}

std::vector<LinkPair> load_skip_list(const std::string& path, const RobotModel* model) {
  return parse_skip_list(io::read_input_file(path, "cannot open the self-collision skip list"), path, model);
}

std::vector<LinkPair> parse_skip_list(const std::string& text, const std::string& name, const RobotModel* model) {
  std::vector<LinkPair> pairs;
  std::istringstream in(text);
  std::string line;
  int64_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream fields(line);
    std::string a, b, extra;
    if (!(fields >> a)) continue;
    if (!(fields >> b) || (fields >> extra))
      throw io::InputError(name, number, 0, "expected two link names separated by spaces");
    if (model) {
      for (const std::string* n : {&a, &b}) {
        bool known = false;
        for (const auto& s : model->shapes) known = known || s.link == *n;
        if (!known)
          throw io::InputError(name, number, 0, "link '" + *n + "' has no collision shape in " + model->source);
      }
    }
    pairs.push_back({a, b});
  }
  return pairs;
}

std::string default_fixtures_dir() {
  if (const char* env = std::getenv("SURGAUTO_FIXTURES_DIR"); env && *env) return env;
  return SURGAUTO_FIXTURES_DIR;
}
std::string default_urdf_path() { return default_fixtures_dir() + "/robots/panda/panda.urdf"; }
std::string default_skip_list_path() { return default_fixtures_dir() + "/robots/panda/self_collision_skip.txt"; }

}  // namespace surgauto::robot
