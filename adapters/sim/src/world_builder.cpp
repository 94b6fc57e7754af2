#include "surgauto/sim/world_builder.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "names.hpp"

namespace surgauto::sim {
namespace {

std::string num(double v) { return shortest(v); }
std::string nums(std::initializer_list<double> vs) {
  std::string s;
  for (double v : vs) {
    if (!s.empty()) s += ' ';
    s += num(v);
  }
  return s;
}
std::string vec(const Eigen::Vector3d& v) { return nums({v.x(), v.y(), v.z()}); }
std::string friction(const Friction& f) { return nums({f.sliding, f.torsional, f.rolling}); }
std::string rgba(scene::Colour c) {
  const auto rgb = scene::colour_rgb(c);
  return nums({rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 1.0});
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

/// Who touches whom (MJCF contype / conaffinity; two geoms meet when either's contype shares a bit
/// with the other's conaffinity). The table, floor and pegs keep MuJoCo's default (1, 1).
/// - the robot (links, palm, pads): type 2, affinity 1: the table, the pegs and the rings' robot
///   polygon, not itself;
/// - a ring's world polygon: type 4, affinity 1|4: the table, the pegs, the other rings;
/// - a ring's robot polygon: type 8, affinity 2: the robot only.
struct Bits {
  static constexpr const char* kRobot = "contype=\"2\" conaffinity=\"1\"";
  static constexpr const char* kRingWorld = "contype=\"4\" conaffinity=\"5\"";
  static constexpr const char* kRingRobot = "contype=\"8\" conaffinity=\"2\"";
};

/// The links that ride on the finger joints, in the order their shapes come (the first: the left pad).
std::vector<std::string> finger_links(const robot::RobotModel& robot) {
  std::vector<std::string> links;
  for (const auto& c : robot.shapes)
    if (!c.slide_axis.isZero() && std::find(links.begin(), links.end(), c.link) == links.end()) links.push_back(c.link);
  return links;
}

/// Writes the MJCF in parts: the world (table, pegs, rings), then either the free-floating gripper
/// or the arm's links carrying the fingers.
struct MjcfWriter {
  const scene::Board& board;
  const PhysicsSettings& s;
  const HandStart& hand;
  std::string out;

  void line(const std::string& l) { out += l + '\n'; }

  void header() {
    line("<mujoco model=\"surgauto_world\">");
    line("  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>");
    line("  <option jacobian=\"" + std::string(s.sparse_jacobian ? "sparse" : "auto") + "\" timestep=\"" + num(s.timestep_s) + "\" integrator=\"Euler\" cone=\"" +
         (s.cone == Cone::kElliptic ? "elliptic" : "pyramidal") + "\" impratio=\"" + num(s.impratio) +
         "\" noslip_iterations=\"" + std::to_string(s.noslip_iterations) + "\" gravity=\"0 0 " +
         num(s.gravity_z_m_s2) + "\"/>");
    line("  <size njmax=\"" + std::to_string(s.njmax) + "\" nconmax=\"" + std::to_string(s.nconmax) +
         "\" nstack=\"" + std::to_string(s.nstack) + "\"/>");
    if (robot) arm_assets();
    line("  <worldbody>");
  }

  void table() {
    const double z = board.table_height;
    line("    <geom name=\"" + std::string(kFloorGeom) + "\" type=\"plane\" pos=\"0 0 " + num(z - Geometry::kFloorDepth) +
         "\" size=\"3 3 0.1\" friction=\"" + friction(s.table_friction) + "\"/>");
    const TableBox t = table_box(board);
    line("    <geom name=\"" + std::string(kTableGeom) + "\" type=\"box\" pos=\"" + nums({t.centre.x(), t.centre.y(), t.centre.z()}) +
         "\" size=\"" + nums({t.half.x(), t.half.y(), t.half.z()}) + "\" friction=\"" + friction(s.table_friction) +
         "\" rgba=\"0.85 0.85 0.8 1\"/>");
  }

  void pegs() {
    for (size_t i = 0; i < board.pegs.size(); ++i) {
      const auto& p = board.pegs[i];
      const Eigen::Vector3d c(p.base.x(), p.base.y(), board.table_height + p.height / 2);
      line("    <geom name=\"" + peg_geom_name(static_cast<int>(i)) + "\" type=\"cylinder\" pos=\"" + vec(c) + "\" size=\"" +
           nums({p.radius, p.height / 2}) + "\" friction=\"" + friction(s.peg_friction) + "\" rgba=\"" + rgba(p.colour) + "\"/>");
    }
  }

  /// A ring: a free body whose inertia is the solid torus's, collision by N capsules whose axes
  /// are the chords of the tube's centre circle.
  void rings() {
    for (size_t i = 0; i < board.rings.size(); ++i) {
      const auto& r = board.rings[i];
      const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), r.axis.normalized());
      const auto in = torus_inertia(s.ring_density_kg_m3, r.major_radius, r.minor_radius);
      const std::string name = ring_body_name(static_cast<int>(i));
      line("    <body name=\"" + name + "\" pos=\"" + vec(r.centre) + "\" quat=\"" + nums({q.w(), q.x(), q.y(), q.z()}) + "\">");
      line("      <freejoint name=\"" + name + "\"/>");
      line("      <inertial pos=\"0 0 0\" mass=\"" + num(in.mass) + "\" diaginertia=\"" +
           nums({in.diametral, in.diametral, in.axial}) + "\"/>");
      // Two polygons of the same tube: one the world touches, a finer one the robot touches.
      const auto polygon = [&](int n, const char* suffix, const char* bits) {
        for (int k = 0; k < n; ++k) {
          const double a0 = 2 * std::numbers::pi * k / n, a1 = 2 * std::numbers::pi * (k + 1) / n;
          line("      <geom name=\"" + name + suffix + std::to_string(k) + "\" type=\"capsule\" fromto=\"" +
               nums({r.major_radius * std::cos(a0), r.major_radius * std::sin(a0), 0, r.major_radius * std::cos(a1),
                     r.major_radius * std::sin(a1), 0}) +
               "\" size=\"" + num(r.minor_radius) + "\" " + bits + " friction=\"" + friction(s.ring_friction) + "\" rgba=\"" +
               rgba(r.colour) + "\"/>");
        }
      };
      polygon(s.ring_capsules, "_", Bits::kRingWorld);
      polygon(s.ring_robot_capsules, "_robot_", Bits::kRingRobot);
      line("    </body>");
    }
  }

  /// The free-floating gripper: a hand body on x, y, z slides and a yaw hinge (world-aligned at
  /// the start pose), a palm box, and two box pads on slides along the hand's y. A joint's value
  /// is the pad's inner face's distance from the tool centre point.
  void gripper() {
    const double mh = s.hand_mass_kg;
    const double ax = 2 * Geometry::kPalmHalfX, ay = 2 * Geometry::kPalmHalfY, az = 2 * Geometry::kPalmHalfZ;
    const double palm_z = Geometry::kPadHalfZ + Geometry::kPalmHalfZ;
    line("    <body name=\"" + std::string(kHandBody) + "\" pos=\"" + vec(hand.position) + "\">");
    const std::string damp = num(s.hand_damping_n_s_per_m);
    line("      <joint name=\"" + std::string(kHandJoints[0]) + "\" type=\"slide\" axis=\"1 0 0\" damping=\"" + damp + "\"/>");
    line("      <joint name=\"" + std::string(kHandJoints[1]) + "\" type=\"slide\" axis=\"0 1 0\" damping=\"" + damp + "\"/>");
    line("      <joint name=\"" + std::string(kHandJoints[2]) + "\" type=\"slide\" axis=\"0 0 1\" damping=\"" + damp + "\"/>");
    line("      <joint name=\"" + std::string(kHandJoints[3]) + "\" type=\"hinge\" axis=\"0 0 1\" damping=\"" +
         num(s.hand_yaw_damping_n_m_s_per_rad) + "\" armature=\"" + num(s.hand_yaw_armature_kg_m2) + "\"/>");
    line("      <inertial pos=\"0 0 " + num(palm_z) + "\" mass=\"" + num(mh) + "\" diaginertia=\"" +
         nums({mh / 12 * (ay * ay + az * az), mh / 12 * (ax * ax + az * az), mh / 12 * (ax * ax + ay * ay)}) + "\"/>");
    line("      <geom name=\"" + std::string(kPalmGeom) + "\" type=\"box\" pos=\"0 0 " + num(palm_z) + "\" size=\"" +
         nums({Geometry::kPalmHalfX, Geometry::kPalmHalfY, Geometry::kPalmHalfZ}) + "\" " + Bits::kRobot + " rgba=\"0.9 0.9 0.9 1\"/>");
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      line("      <body name=\"" + std::string(kFingerBodies[side]) + "\">");
      line("        <joint name=\"" + std::string(kFingerJoints[side]) + "\" type=\"slide\" axis=\"0 " + num(sign) +
           " 0\" limited=\"true\" range=\"0 " + num(s.finger_max_opening_m / 2) + "\" damping=\"" +
           num(s.finger_damping_n_s_per_m) + "\"/>");
      line("        <geom name=\"" + std::string(kPadGeoms[side]) + "\" type=\"box\" pos=\"0 " + num(sign * Geometry::kPadHalfY) +
           " 0\" size=\"" + nums({Geometry::kPadHalfX, Geometry::kPadHalfY, Geometry::kPadHalfZ}) + "\" " + Bits::kRobot + " mass=\"" +
           num(s.finger_mass_kg) + "\" friction=\"" + friction(s.pad_friction) + "\" condim=\"" + std::to_string(s.pad_condim) +
           "\" priority=\"1\" solref=\"" + nums({s.pad_solref_timeconst_s, s.pad_solref_dampratio}) + "\" solimp=\"" +
           nums({s.pad_solimp_dmin, s.pad_solimp_dmax, s.pad_solimp_width_m}) + "\" rgba=\"0.3 0.3 0.3 1\"/>");
      line("      </body>");
    }
    line("    </body>");
  }

  // ---- The arm (a world built from a robot::RobotModel) ----
  const robot::RobotModel* robot = nullptr;
  const ArmStart* arm = nullptr;

  static std::string pose(const Eigen::Isometry3d& p) {
    const Eigen::Quaterniond q(p.linear());
    return "pos=\"" + vec(p.translation()) + "\" quat=\"" + nums({q.w(), q.x(), q.y(), q.z()}) + "\"";
  }
  /// Arm geoms collide with the world's and the rings' robot polygons, not with each other (Bits).
  std::string shape_geom(const robot::CollisionShape& c, const Eigen::Isometry3d& at, const std::string& name, size_t k) const {
    std::string g = "<geom name=\"" + name + "\" " + pose(at) + " " + Bits::kRobot + " ";
    switch (c.type) {
      case robot::ShapeType::kCapsule: g += "type=\"capsule\" size=\"" + nums({c.radius, c.length / 2}) + "\""; break;
      case robot::ShapeType::kCylinder: g += "type=\"cylinder\" size=\"" + nums({c.radius, c.length / 2}) + "\""; break;
      case robot::ShapeType::kSphere: g += "type=\"sphere\" size=\"" + num(c.radius) + "\""; break;
      case robot::ShapeType::kBox: g += "type=\"box\" size=\"" + vec(c.box_size / 2) + "\""; break;
      case robot::ShapeType::kMesh: g += "type=\"mesh\" mesh=\"" + arm_mesh_name(static_cast<int>(k)) + "\""; break;
    }
    return g;
  }

  /// The collision meshes as MuJoCo meshes from their vertices (MuJoCo collides with their hulls).
  void arm_assets() {
    bool any = false;
    for (size_t k = 0; k < robot->shapes.size(); ++k) {
      const auto& c = robot->shapes[k];
      if (c.type != robot::ShapeType::kMesh) continue;
      if (!any) line("  <asset>");
      any = true;
      std::string v;
      for (const auto& p : c.mesh->vertices) {
        if (!v.empty()) v += ' ';
        v += vec(p);
      }
      line("    <mesh name=\"" + arm_mesh_name(static_cast<int>(k)) + "\" vertex=\"" + v + "\"/>");
    }
    if (any) line("  </asset>");
  }

  /// The links as nested bodies, one per moving frame, each on its hinge (hard limits, damping,
  /// armature); the TCP site and the two fingers (slides carrying the pads) on the last.
  void arm_links() {
    const auto& shapes = robot->shapes;
    const std::string common = "density=\"" + num(s.arm_density_kg_m3) + "\" friction=\"" + friction(s.arm_friction) +
                               "\" priority=\"1\" solref=\"" + nums({s.arm_solref_timeconst_s, s.arm_solref_dampratio}) +
                               "\" solimp=\"" + nums({s.arm_solimp_dmin, s.arm_solimp_dmax, s.arm_solimp_width_m}) +
                               "\" rgba=\"0.95 0.95 0.95 1\"/>";
    auto link_geoms = [&](int frame, const std::string& indent) {
      for (size_t k = 0; k < shapes.size(); ++k)
        if (shapes[k].moving_frame == frame && shapes[k].slide_axis.isZero())
          line(indent + shape_geom(shapes[k], shapes[k].frame_from_slide, arm_geom_name(static_cast<int>(k)), k) + " " + common);
    };
    link_geoms(0, "    ");
    std::string indent = "    ";
    for (int i = 0; i < robot::kJoints; ++i) {
      const auto& j = robot->joints[static_cast<size_t>(i)];
      line(indent + "<body name=\"" + arm_body_name(i + 1) + "\" " + pose(j.origin) + ">");
      indent += "  ";
      line(indent + "<joint name=\"" + j.name + "\" type=\"hinge\" axis=\"" + vec(j.axis) + "\" limited=\"true\" range=\"" +
           nums({j.hard_lower, j.hard_upper}) + "\" damping=\"" + num(s.arm_damping_n_m_s_per_rad) + "\" armature=\"" +
           num(s.arm_armature_kg_m2) + "\"/>");
      link_geoms(i + 1, indent);
    }
    line(indent + "<site name=\"" + std::string(kTcpSite) + "\" " + pose(robot->flange_from_tcp) + " size=\"0.005\"/>");
    const std::vector<std::string> fingers = finger_links();
    for (int f = 0; f < 2; ++f) {
      const std::string& link = fingers[static_cast<size_t>(f)];
      const robot::CollisionShape* first = nullptr;
      for (const auto& c : shapes)
        if (c.link == link && !c.slide_axis.isZero() && !first) first = &c;
      line(indent + "<body name=\"" + std::string(kFingerBodies[f]) + "\" " + pose(first->frame_from_slide) + ">");
      line(indent + "  <joint name=\"" + std::string(kFingerJoints[f]) + "\" type=\"slide\" axis=\"" + vec(first->slide_axis) +
           "\" limited=\"true\" range=\"0 " + num(robot->finger_max) + "\" damping=\"" + num(s.finger_damping_n_s_per_m) + "\"/>");
      int n = 0;
      for (const auto& c : shapes)
        if (c.link == link && !c.slide_axis.isZero()) ++n;
      int seen = 0;
      for (size_t k = 0; k < shapes.size(); ++k) {
        const auto& c = shapes[k];
        if (c.link != link || c.slide_axis.isZero()) continue;
        const std::string name = seen == 0 ? std::string(kPadGeoms[f]) : std::string(kPadGeoms[f]) + "_" + std::to_string(seen);
        ++seen;
        line(indent + "  " + shape_geom(c, c.slide_from_shape, name, k) + " mass=\"" + num(s.finger_mass_kg / n) +
             "\" friction=\"" + friction(s.pad_friction) + "\" condim=\"" + std::to_string(s.pad_condim) +
             "\" priority=\"1\" solref=\"" + nums({s.pad_solref_timeconst_s, s.pad_solref_dampratio}) + "\" solimp=\"" +
             nums({s.pad_solimp_dmin, s.pad_solimp_dmax, s.pad_solimp_width_m}) + "\" rgba=\"0.3 0.3 0.3 1\"/>");
      }
      line(indent + "</body>");
    }
    for (int i = robot::kJoints; i > 0; --i) {
      indent.resize(indent.size() - 2);
      line(indent + "</body>");
    }
  }

  /// The finger links in the order their shapes come (the first is the left pad).
  std::vector<std::string> finger_links() const { return sim::finger_links(*robot); }

  void arm_footer() {
    line("  </worldbody>");
    line("  <contact>");
    line("    <exclude body1=\"" + std::string(kFingerBodies[0]) + "\" body2=\"" + std::string(kFingerBodies[1]) + "\"/>");
    line("  </contact>");
    line("  <actuator>");
    for (const auto& j : robot->joints)
      line("    <position name=\"" + j.name + "\" joint=\"" + j.name + "\" kp=\"" + num(s.arm_kp_n_m_per_rad) +
           (j.max_effort > 0 ? "\" forcelimited=\"true\" forcerange=\"" + nums({-j.max_effort, j.max_effort}) : std::string()) +
           "\"/>");
    finger_actuators();
    line("  </actuator>");
    line("</mujoco>");
  }
  void footer() {
    line("  </worldbody>");
    line("  <contact>");
    line("    <exclude body1=\"" + std::string(kFingerBodies[0]) + "\" body2=\"" + std::string(kFingerBodies[1]) + "\"/>");
    line("  </contact>");
    line("  <actuator>");
    for (int j = 0; j < 3; ++j)
      line("    <position name=\"" + std::string(kHandJoints[j]) + "\" joint=\"" + kHandJoints[j] + "\" kp=\"" +
           num(s.hand_kp_n_per_m) + "\"/>");
    line("    <position name=\"" + std::string(kHandJoints[3]) + "\" joint=\"" + kHandJoints[3] + "\" kp=\"" +
         num(s.hand_yaw_kp_n_m_per_rad) + "\"/>");
    finger_actuators();
    line("  </actuator>");
    line("</mujoco>");
  }

  void finger_actuators() {
    for (int side = 0; side < 2; ++side)
      line("    <position name=\"" + std::string(kFingerJoints[side]) + "\" joint=\"" + kFingerJoints[side] + "\" kp=\"" +
           num(s.finger_kp_n_per_m) + "\" ctrllimited=\"true\" ctrlrange=\"0 " + num(s.finger_max_opening_m / 2) +
           "\" forcelimited=\"true\" forcerange=\"" + nums({-s.finger_force_limit_n, s.finger_force_limit_n}) + "\"/>");
  }
};

}  // namespace

TableBox table_box(const scene::Board& board) {
  double lo_x = board.workspace_min.x(), hi_x = board.workspace_max.x(), lo_y = board.workspace_min.y(), hi_y = board.workspace_max.y();
  const auto cover = [&](double x, double y, double reach) {
    lo_x = std::min(lo_x, x - reach);
    hi_x = std::max(hi_x, x + reach);
    lo_y = std::min(lo_y, y - reach);
    hi_y = std::max(hi_y, y + reach);
  };
  // A ring or peg outside the robot's workspace still lies on the table (out of reach, not in the air).
  for (const auto& r : board.rings) cover(r.centre.x(), r.centre.y(), r.major_radius + r.minor_radius);
  for (const auto& p : board.pegs) cover(p.base.x(), p.base.y(), p.radius);
  const double x0 = lo_x - Geometry::kTableMargin, x1 = hi_x + Geometry::kTableMargin;
  const double y0 = lo_y - Geometry::kTableMargin, y1 = hi_y + Geometry::kTableMargin;
  const double h = Geometry::kTableThickness / 2;
  TableBox t;
  t.centre = Eigen::Vector3d((x0 + x1) / 2, (y0 + y1) / 2, board.table_height - h);
  t.half = Eigen::Vector3d((x1 - x0) / 2, (y1 - y0) / 2, h);
  return t;
}

TorusInertia torus_inertia(double density, double R, double r) noexcept {
  const double m = density * 2 * std::numbers::pi * std::numbers::pi * R * r * r;
  return {m, m * (R * R + 0.75 * r * r), m * (0.5 * R * R + 0.625 * r * r)};
}

std::string validate_board(const scene::Board& b) {
  if (!std::isfinite(b.table_height)) return "table_height: must be finite";
  if (!finite(b.workspace_min) || !finite(b.workspace_max) || !(b.workspace_min.x() < b.workspace_max.x()) ||
      !(b.workspace_min.y() < b.workspace_max.y()))
    return "workspace: must be finite with min < max in x and y";
  if (b.pegs.empty()) return "pegs: the board has no pegs (a ring has nothing to go on)";
  for (size_t i = 0; i < b.pegs.size(); ++i) {
    const auto& p = b.pegs[i];
    const std::string at = "pegs[" + std::to_string(i) + "]";
    if (!finite(p.base)) return at + ".base: must be finite";
    if (!(p.radius > 0) || !std::isfinite(p.radius)) return at + ".radius: must be > 0, got " + num(p.radius);
    if (!(p.height > 0) || !std::isfinite(p.height)) return at + ".height: must be > 0, got " + num(p.height);
  }
  for (size_t i = 0; i < b.rings.size(); ++i) {
    const auto& r = b.rings[i];
    const std::string at = "rings[" + std::to_string(i) + "]";
    if (!finite(r.centre)) return at + ".centre: must be finite";
    if (!finite(r.axis) || !(r.axis.norm() > 1e-9)) return at + ".axis: must be a finite non-zero vector";
    if (!(r.major_radius > 0) || !std::isfinite(r.major_radius))
      return at + ".major_radius: must be > 0, got " + num(r.major_radius);
    if (!(r.minor_radius > 0) || !std::isfinite(r.minor_radius))
      return at + ".minor_radius: must be > 0, got " + num(r.minor_radius);
    if (!(r.minor_radius < r.major_radius))
      return at + ".minor_radius: must be < major_radius (" + num(r.major_radius) + "), got " + num(r.minor_radius);
    if (r.centre.z() < b.table_height) return at + ".centre: below the table top";
  }
  return {};
}

std::string world_mjcf(const scene::Board& board, const PhysicsSettings& settings, const HandStart& hand) {
  if (auto e = validate_board(board); !e.empty()) throw SimError("sim: board: " + e);
  if (auto e = validate_physics_settings(settings); !e.empty()) throw SimError("sim: physics setting " + e);
  if (!finite(hand.position) || !std::isfinite(hand.yaw)) throw SimError("sim: hand start: pose must be finite");
  if (!(hand.opening >= 0 && hand.opening <= settings.finger_max_opening_m))
    throw SimError("sim: hand start: opening must be in [0, " + num(settings.finger_max_opening_m) + "], got " + num(hand.opening));
  MjcfWriter w{board, settings, hand, {}};
  w.header();
  w.table();
  w.pegs();
  w.rings();
  w.gripper();
  w.footer();
  return std::move(w.out);
}


std::string validate_robot_model(const robot::RobotModel& robot, const PhysicsSettings& settings) {
  for (size_t i = 0; i < robot.joints.size(); ++i) {
    const auto& j = robot.joints[i];
    const std::string at = "joints[" + std::to_string(i) + "] (" + j.name + ")";
    if (j.name.empty()) return "joints[" + std::to_string(i) + "]: has no name";
    if (!j.origin.matrix().allFinite() || !j.axis.allFinite() || std::abs(j.axis.norm() - 1) > 1e-9)
      return at + ": origin and axis must be finite, the axis unit";
    if (!(j.hard_lower < j.hard_upper) || !std::isfinite(j.hard_lower) || !std::isfinite(j.hard_upper))
      return at + ": hard limits must be finite with lower < upper";
    if (!(j.max_velocity > 0) || !std::isfinite(j.max_velocity)) return at + ": max_velocity must be > 0";
    if (!(j.max_effort >= 0) || !std::isfinite(j.max_effort)) return at + ": max_effort must be >= 0 and finite";
  }
  if (!robot.flange_from_tcp.matrix().allFinite()) return "flange_from_tcp: must be finite";
  const auto fingers = finger_links(robot);
  if (fingers.size() != 2)
    return "fingers: the hand needs exactly two finger links on prismatic joints, got " + std::to_string(fingers.size());
  if (!(2 * robot.finger_max >= settings.finger_max_opening_m - 1e-12))
    return "finger_max: the fingers open " + num(2 * robot.finger_max) + " m, less than finger.max_opening_m " +
           num(settings.finger_max_opening_m);
  for (size_t k = 0; k < robot.shapes.size(); ++k) {
    const auto& c = robot.shapes[k];
    const std::string at = "shapes[" + std::to_string(k) + "] (" + c.link + "/" + c.name + ")";
    if (c.moving_frame < 0 || c.moving_frame > robot::kJoints) return at + ": moving_frame must be in [0, 7]";
    if (!c.frame_from_slide.matrix().allFinite() || !c.slide_from_shape.matrix().allFinite() || !c.slide_axis.allFinite())
      return at + ": pose must be finite";
    if (!c.slide_axis.isZero() && c.moving_frame != robot::kJoints) return at + ": a finger must ride on the last link";
    auto positive = [](double v) { return v > 0 && std::isfinite(v); };
    switch (c.type) {
      case robot::ShapeType::kCapsule:
      case robot::ShapeType::kCylinder:
        if (!positive(c.radius) || !positive(c.length)) return at + ": radius and length must be > 0";
        break;
      case robot::ShapeType::kSphere:
        if (!positive(c.radius)) return at + ": radius must be > 0";
        break;
      case robot::ShapeType::kBox:
        if (!positive(c.box_size.x()) || !positive(c.box_size.y()) || !positive(c.box_size.z()))
          return at + ": box sizes must be > 0";
        break;
      case robot::ShapeType::kMesh:
        if (!c.mesh || c.mesh->vertices.size() < 4) return at + ": a mesh needs at least 4 vertices (its convex hull)";
        for (const auto& v : c.mesh->vertices)
          if (!v.allFinite()) return at + ": mesh vertices must be finite";
        break;
      default: return at + ": unknown shape type";
    }
  }
  return {};
}

std::string world_mjcf(const scene::Board& board, const PhysicsSettings& settings, const robot::RobotModel& robot,
                       const ArmStart& start) {
  if (auto e = validate_board(board); !e.empty()) throw SimError("sim: board: " + e);
  if (auto e = validate_physics_settings(settings); !e.empty()) throw SimError("sim: physics setting " + e);
  if (auto e = validate_robot_model(robot, settings); !e.empty()) throw SimError("sim: robot model: " + e);
  for (int i = 0; i < robot::kJoints; ++i) {
    const auto& j = robot.joints[static_cast<size_t>(i)];
    if (!std::isfinite(start.q[i]) || start.q[i] < j.hard_lower || start.q[i] > j.hard_upper)
      throw SimError("sim: arm start: q[" + std::to_string(i) + "] (" + j.name + ") must be within [" + num(j.hard_lower) +
                     ", " + num(j.hard_upper) + "], got " + num(start.q[i]));
  }
  if (!(start.opening >= 0 && start.opening <= settings.finger_max_opening_m))
    throw SimError("sim: arm start: opening must be in [0, " + num(settings.finger_max_opening_m) + "], got " + num(start.opening));
  static const HandStart unused_hand{};
  MjcfWriter w{board, settings, unused_hand, {}, &robot, &start};
  w.header();
  w.table();
  w.pegs();
  w.rings();
  w.arm_links();
  w.arm_footer();
  return std::move(w.out);
}
}  // namespace surgauto::sim
