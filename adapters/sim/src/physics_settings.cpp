#include "surgauto/sim/physics_settings.hpp"

#include <charconv>
#include <cmath>
#include <type_traits>

#include "names.hpp"

namespace surgauto::sim {
namespace {

const char* enum_name(Integrator) { return "euler"; }
const char* enum_name(Cone c) { return c == Cone::kElliptic ? "elliptic" : "pyramidal"; }

}  // namespace

std::string format_physics_settings(const PhysicsSettings& s) {
  std::string out;
  visit_physics_settings(s, [&](const char* name, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    out += name;
    out += ' ';
    if constexpr (std::is_same_v<T, double>) {
      out += shortest(field);
    } else if constexpr (std::is_same_v<T, bool>) {
      out += field ? "true" : "false";
    } else if constexpr (std::is_enum_v<T>) {
      out += enum_name(field);
    } else {
      out += std::to_string(field);
    }
    out += '\n';
  });
  return out;
}

std::string validate_physics_settings(const PhysicsSettings& s) {
  std::string error;
  auto fail = [&](const char* name, const std::string& what) {
    if (error.empty()) error = std::string(name) + ": " + what;
  };
  // Every double finite; what must be positive, in its place below.
  visit_physics_settings(s, [&](const char* name, const auto& field) {
    using T = std::decay_t<decltype(field)>;
    if constexpr (std::is_same_v<T, double>) {
      if (!std::isfinite(field)) fail(name, "must be finite, got " + shortest(field));
    }
  });
  if (!error.empty()) return error;
  auto positive = [&](const char* name, double v) {
    if (!(v > 0)) fail(name, "must be > 0, got " + shortest(v));
  };
  auto non_negative = [&](const char* name, double v) {
    if (!(v >= 0)) fail(name, "must be >= 0, got " + shortest(v));
  };
  positive("timestep_s", s.timestep_s);
  if (s.timestep_s > 0.01) fail("timestep_s", "must be <= 0.01 s (contacts of a 6 mm tube), got " + shortest(s.timestep_s));
  if (s.integrator != Integrator::kEuler) fail("integrator", "only euler splits into step1/step2");
  if (s.cone != Cone::kElliptic && s.cone != Cone::kPyramidal) fail("cone", "unknown cone");
  if (!(s.impratio >= 1)) fail("impratio", "must be >= 1, got " + shortest(s.impratio));
  if (s.noslip_iterations < 0 || s.noslip_iterations > 1000) fail("noslip_iterations", "must be in [0, 1000]");
  for (const auto& [name, f] : {std::pair{"friction.table", s.table_friction}, std::pair{"friction.peg", s.peg_friction},
                                std::pair{"friction.ring", s.ring_friction}, std::pair{"friction.pad", s.pad_friction},
                                std::pair{"friction.arm", s.arm_friction}}) {
    if (!(f.sliding >= 0 && f.torsional >= 0 && f.rolling >= 0)) fail(name, "coefficients must be >= 0");
  }
  positive("pad.solref_timeconst_s", s.pad_solref_timeconst_s);
  positive("pad.solref_dampratio", s.pad_solref_dampratio);
  if (!(s.pad_solimp_dmin > 0 && s.pad_solimp_dmin <= s.pad_solimp_dmax && s.pad_solimp_dmax < 1))
    fail("pad.solimp_dmin", "need 0 < dmin <= dmax < 1");
  positive("pad.solimp_width_m", s.pad_solimp_width_m);
  if (s.pad_condim != 1 && s.pad_condim != 3 && s.pad_condim != 4 && s.pad_condim != 6)
    fail("pad.condim", "must be 1, 3, 4 or 6");
  positive("finger.kp_n_per_m", s.finger_kp_n_per_m);
  non_negative("finger.force_limit_n", s.finger_force_limit_n);
  non_negative("finger.damping_n_s_per_m", s.finger_damping_n_s_per_m);
  positive("finger.max_opening_m", s.finger_max_opening_m);
  positive("finger.speed_m_s", s.finger_speed_m_s);
  positive("finger.mass_kg", s.finger_mass_kg);
  positive("hand.mass_kg", s.hand_mass_kg);
  positive("hand.kp_n_per_m", s.hand_kp_n_per_m);
  non_negative("hand.damping_n_s_per_m", s.hand_damping_n_s_per_m);
  positive("hand.yaw_kp_n_m_per_rad", s.hand_yaw_kp_n_m_per_rad);
  non_negative("hand.yaw_damping_n_m_s_per_rad", s.hand_yaw_damping_n_m_s_per_rad);
  non_negative("hand.yaw_armature_kg_m2", s.hand_yaw_armature_kg_m2);
  positive("hand.max_speed_m_s", s.hand_max_speed_m_s);
  positive("hand.max_yaw_rate_rad_s", s.hand_max_yaw_rate_rad_s);
  positive("arm.kp_n_m_per_rad", s.arm_kp_n_m_per_rad);
  non_negative("arm.damping_n_m_s_per_rad", s.arm_damping_n_m_s_per_rad);
  non_negative("arm.armature_kg_m2", s.arm_armature_kg_m2);
  positive("arm.density_kg_m3", s.arm_density_kg_m3);
  positive("arm.solref_timeconst_s", s.arm_solref_timeconst_s);
  positive("arm.solref_dampratio", s.arm_solref_dampratio);
  if (!(s.arm_solimp_dmin > 0 && s.arm_solimp_dmin <= s.arm_solimp_dmax && s.arm_solimp_dmax < 1))
    fail("arm.solimp_dmin", "need 0 < dmin <= dmax < 1");
  positive("arm.solimp_width_m", s.arm_solimp_width_m);
  if (s.ring_capsules < 6 || s.ring_capsules > 64) fail("ring.capsules", "must be in [6, 64]");
  if (s.ring_robot_capsules < 6 || s.ring_robot_capsules > 64) fail("ring.robot_capsules", "must be in [6, 64]");
  positive("ring.density_kg_m3", s.ring_density_kg_m3);
  if (s.njmax < 10 || s.njmax > 100000) fail("size.njmax", "must be in [10, 100000]");
  if (s.nconmax < 10 || s.nconmax > 100000) fail("size.nconmax", "must be in [10, 100000]");
  if (s.nstack < 1000 || s.nstack > 100000000) fail("size.nstack", "must be in [1000, 100000000]");
  return error;
}

}  // namespace surgauto::sim
