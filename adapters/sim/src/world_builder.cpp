#include "surgauto/sim/world_builder.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#include "names.hpp"

namespace surgauto::sim {
namespace {

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
std::string nums(std::initializer_list<double> vs) {
  std::string s;
  for (double v : vs) s += (s.empty() ? "" : " ") + num(v);
  return s;
}
std::string vec(const Eigen::Vector3d& v) { return nums({v.x(), v.y(), v.z()}); }
std::string friction(const Friction& f) { return nums({f.sliding, f.torsional, f.rolling}); }
std::string rgba(scene::Colour c) {
  const auto rgb = scene::colour_rgb(c);
  return nums({rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0, 1.0});
}
bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

/// Writes the MJCF in parts; each part is one function so that the arm's links can be added
/// between the world and the gripper later.
struct MjcfWriter {
  const scene::Board& board;
  const PhysicsSettings& s;
  const HandStart& hand;
  std::string out;

  void line(const std::string& l) { out += l + '\n'; }

  void header() {
    line("<mujoco model=\"surgauto_world\">");
    line("  <compiler angle=\"radian\" inertiafromgeom=\"auto\"/>");
    line("  <option timestep=\"" + num(s.timestep_s) + "\" integrator=\"Euler\" cone=\"" +
         (s.cone == Cone::kElliptic ? "elliptic" : "pyramidal") + "\" impratio=\"" + num(s.impratio) +
         "\" noslip_iterations=\"" + std::to_string(s.noslip_iterations) + "\" gravity=\"0 0 " +
         num(s.gravity_z_m_s2) + "\"/>");
    line("  <size njmax=\"" + std::to_string(s.njmax) + "\" nconmax=\"" + std::to_string(s.nconmax) +
         "\" nstack=\"" + std::to_string(s.nstack) + "\"/>");
    line("  <worldbody>");
  }

  void table() {
    const double z = board.table_height;
    line("    <geom name=\"" + std::string(kFloorGeom) + "\" type=\"plane\" pos=\"0 0 " + num(z - Geometry::kFloorDepth) +
         "\" size=\"3 3 0.1\" friction=\"" + friction(s.table_friction) + "\"/>");
    const double x0 = board.workspace_min.x() - Geometry::kTableMargin, x1 = board.workspace_max.x() + Geometry::kTableMargin;
    const double y0 = board.workspace_min.y() - Geometry::kTableMargin, y1 = board.workspace_max.y() + Geometry::kTableMargin;
    const double h = Geometry::kTableThickness / 2;
    line("    <geom name=\"" + std::string(kTableGeom) + "\" type=\"box\" pos=\"" + nums({(x0 + x1) / 2, (y0 + y1) / 2, z - h}) +
         "\" size=\"" + nums({(x1 - x0) / 2, (y1 - y0) / 2, h}) + "\" friction=\"" + friction(s.table_friction) +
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
      const int n = s.ring_capsules;
      for (int k = 0; k < n; ++k) {
        const double a0 = 2 * std::numbers::pi * k / n, a1 = 2 * std::numbers::pi * (k + 1) / n;
        line("      <geom name=\"" + name + "_" + std::to_string(k) + "\" type=\"capsule\" fromto=\"" +
             nums({r.major_radius * std::cos(a0), r.major_radius * std::sin(a0), 0, r.major_radius * std::cos(a1),
                   r.major_radius * std::sin(a1), 0}) +
             "\" size=\"" + num(r.minor_radius) + "\" friction=\"" + friction(s.ring_friction) + "\" rgba=\"" +
             rgba(r.colour) + "\"/>");
      }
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
         nums({Geometry::kPalmHalfX, Geometry::kPalmHalfY, Geometry::kPalmHalfZ}) + "\" rgba=\"0.9 0.9 0.9 1\"/>");
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      line("      <body name=\"" + std::string(kFingerBodies[side]) + "\">");
      line("        <joint name=\"" + std::string(kFingerJoints[side]) + "\" type=\"slide\" axis=\"0 " + num(sign) +
           " 0\" limited=\"true\" range=\"0 " + num(s.finger_max_opening_m / 2) + "\" damping=\"" +
           num(s.finger_damping_n_s_per_m) + "\"/>");
      line("        <geom name=\"" + std::string(kPadGeoms[side]) + "\" type=\"box\" pos=\"0 " + num(sign * Geometry::kPadHalfY) +
           " 0\" size=\"" + nums({Geometry::kPadHalfX, Geometry::kPadHalfY, Geometry::kPadHalfZ}) + "\" mass=\"" +
           num(s.finger_mass_kg) + "\" friction=\"" + friction(s.pad_friction) + "\" condim=\"" + std::to_string(s.pad_condim) +
           "\" priority=\"1\" solref=\"" + nums({s.pad_solref_timeconst_s, s.pad_solref_dampratio}) + "\" solimp=\"" +
           nums({s.pad_solimp_dmin, s.pad_solimp_dmax, s.pad_solimp_width_m}) + "\" rgba=\"0.3 0.3 0.3 1\"/>");
      line("      </body>");
    }
    line("    </body>");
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
    for (int side = 0; side < 2; ++side)
      line("    <position name=\"" + std::string(kFingerJoints[side]) + "\" joint=\"" + kFingerJoints[side] + "\" kp=\"" +
           num(s.finger_kp_n_per_m) + "\" ctrllimited=\"true\" ctrlrange=\"0 " + num(s.finger_max_opening_m / 2) +
           "\" forcelimited=\"true\" forcerange=\"" + nums({-s.finger_force_limit_n, s.finger_force_limit_n}) + "\"/>");
    line("  </actuator>");
    line("</mujoco>");
  }
};

}  // namespace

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

}  // namespace surgauto::sim
