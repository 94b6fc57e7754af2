#pragma once
// Every setting of the physics world, named with its unit. Defaults are the settings a prototype
// measured to hold a ring by friction in MuJoCo 2.2.2 (docs/sim.md gives each one's reason and the
// measurement; /work/shared/reference/mujoco-2.2.2-measured.md the raw figures). A session records
// them all through visit_physics_settings().
#include <cstdint>
#include <string>

namespace surgauto::sim {

/// MuJoCo's integrator (mjtIntegrator). Only Euler splits into mj_step1/mj_step2, which the world
/// needs to apply gravity compensation at the current state, so it is the only one accepted.
enum class Integrator : int32_t { kEuler = 0 };
/// Friction cone (mjtCone). Elliptic: a pyramidal cone without noslip dropped the ring.
enum class Cone : int32_t { kPyramidal = 0, kElliptic = 1 };

/// Sliding, torsional and rolling friction of one kind of body (MJCF geom `friction`).
struct Friction {
  double sliding = 1.0;
  double torsional = 0.005;
  double rolling = 0.0001;
};

struct PhysicsSettings {
  // Solver and time.
  double timestep_s = 0.002;        ///< 1 and 2 ms held the ring (slip < 0.05 mm); cost is per step
  Integrator integrator = Integrator::kEuler;
  Cone cone = Cone::kElliptic;      ///< pyramidal without noslip dropped the ring
  double impratio = 10.0;           ///< impratio 1: 41 mm and 85 deg of slip in the fingers
  int32_t noslip_iterations = 5;    ///< 0: the held ring crept 1.3 mm in 5.5 s; 5 holds as 20 does
  /// The constraint Jacobian sparse (mjJAC_SPARSE) rather than MuJoCo's automatic choice (dense
  /// below 60 degrees of freedom): the same model, cheaper with many contacts. The FLS transfer (6
  /// rings, about 150 ring-table contacts) ran 69 s dense and 52 s sparse on this machine.
  bool sparse_jacobian = true;
  /// Noslip only while the fingers are commanded closed (the grasp closes or holds): the rest
  /// state then costs the no-noslip price. Off: noslip on every step.
  bool noslip_only_while_gripping = true;
  double gravity_z_m_s2 = -9.81;

  // Friction per kind of body. A contact takes the larger of its two geoms' coefficients, or the
  // pad's alone (pads have priority 1).
  Friction table_friction{0.6, 0.005, 0.0001};   ///< board surface (chosen, not measured)
  Friction peg_friction{0.3, 0.005, 0.0001};     ///< smooth plastic peg (chosen, not measured)
  Friction ring_friction{0.3, 0.005, 0.0001};    ///< the ring's own; max() with table or peg
  Friction pad_friction{1.2, 0.02, 0.0001};      ///< measured to hold with condim 6

  // The pads' contact: stiff, so that they do not sink into the 6 mm tube (default solref/solimp
  // let them sink 5.4 mm at 12 N; these give about 1 mm).
  double pad_solref_timeconst_s = 0.01;
  double pad_solref_dampratio = 1.0;
  double pad_solimp_dmin = 0.95;
  double pad_solimp_dmax = 0.99;
  double pad_solimp_width_m = 0.001;
  int32_t pad_condim = 6;           ///< torsional and rolling friction too: the ring does not pivot

  // Fingers (Panda hand: 70 N continuous, 8 cm opening).
  double finger_kp_n_per_m = 1000.0;     ///< about 6 N of squeeze per pad on a 6 mm tube, closed to 0
  double finger_force_limit_n = 70.0;    ///< the Panda hand's continuous grip force
  double finger_damping_n_s_per_m = 20.0;
  double finger_max_opening_m = 0.08;    ///< distance between the pads' inner faces, fully open
  double finger_speed_m_s = 0.05;        ///< ramp of the opening command: a step pushed pads 6 mm in
  double finger_mass_kg = 0.015;

  // The free-floating hand (x, y, z slides and a yaw hinge, position servos with gravity
  // compensation and velocity feed-forward) until the arm is a dynamic body.
  double hand_mass_kg = 0.73;            ///< Panda hand
  double hand_kp_n_per_m = 4000.0;       ///< measured for the arm's joints
  double hand_damping_n_s_per_m = 80.0;
  double hand_yaw_kp_n_m_per_rad = 50.0;
  double hand_yaw_damping_n_m_s_per_rad = 2.0;
  double hand_yaw_armature_kg_m2 = 0.01; ///< keeps the yaw servo stable at 4 ms steps
  double hand_max_speed_m_s = 0.25;      ///< ramp of the hand's target
  double hand_max_yaw_rate_rad_s = 1.0;

  // The arm (a world built from a robot::RobotModel): position servos on its joints track the robot
  // side's joint targets; each step qfrc_applied = qfrc_bias + damping * target velocity
  // (gravity and Coriolis compensated, the target velocity fed forward).
  double arm_kp_n_m_per_rad = 4000.0;       ///< the prototype's arm servos
  double arm_damping_n_m_s_per_rad = 80.0;  ///< with the feed-forward; without it the arm lagged
  /// Reflected rotor inertia of the geared joints: keeps the wrist's servo (links of ~1e-3 kg m^2)
  /// well inside Euler's stability limit at 4 ms.
  double arm_armature_kg_m2 = 0.1;
  /// The RobotModel carries no inertia (the project's URDF has none): the links' collision
  /// shapes at this density (the Panda's capsules: links 1-7 and hand 16.7 kg; the Panda's published link masses sum to 16.8).
  double arm_density_kg_m3 = 1000.0;
  Friction arm_friction{0.5, 0.005, 0.0001};  ///< painted links (chosen, not measured)
  // The links' contact (priority 1, like the pads'): rigid metal. The hand driven into a peg by
  // joint 1's 87 N m sank 2.8 mm with MuJoCo's defaults, 1.4 mm with these (docs/sim.md).
  double arm_solref_timeconst_s = 0.01;
  double arm_solref_dampratio = 1.0;
  double arm_solimp_dmin = 0.95;
  double arm_solimp_dmax = 0.99;
  double arm_solimp_width_m = 0.001;

  // Rings.
  /// The ring's contact with the table, the pegs and the other rings: capsules whose axes are the
  /// chords of the tube's centre circle. Polygon error R(1-cos(pi/N)): 1.0 mm at 12, 2.3 mm at 8.
  int32_t ring_capsules = 12;
  /// The ring's contact with the robot (pads, palm, links): a finer polygon of its own, so that a
  /// flat pad meets a smooth tube. At 12 the pad's edge wedged in the polygon's inner corner (150
  /// degrees) and an opened grip carried a ring of R 2.4-2.6 cm up with it; at 16, 20 and 24 it
  /// falls at every grasp angle (test). These capsules touch only the robot, so the rows of the
  /// rings resting on the table do not grow with them.
  int32_t ring_robot_capsules = 24;
  double ring_density_kg_m3 = 470.0;     ///< 10 g for the task's ring (R 3 cm, r 6 mm)

  // Memory: fixed sizes (2.2.2's automatic stack makes mjData 55 MB; fixed sizes a few MB at the
  // same speed). The most used: the FLS transfer 148 contacts, 456 rows; a run's peak is in
  // report.json (physics_use). A full list is a physics error, never dropped contacts.
  int32_t njmax = 800;
  int32_t nconmax = 250;
  int32_t nstack = 150000;               ///< mjtNum entries
};

/// Calls v(name, field) for every setting in a fixed order (field: double, int32_t, bool or an
/// int32_t-based enum). Names carry the unit. Adding a setting means adding one line here.
template <class S, class V>
void visit_physics_settings(S& s, V&& v) {
  v("timestep_s", s.timestep_s);
  v("integrator", s.integrator);
  v("cone", s.cone);
  v("impratio", s.impratio);
  v("noslip_iterations", s.noslip_iterations);
  v("sparse_jacobian", s.sparse_jacobian);
  v("noslip_only_while_gripping", s.noslip_only_while_gripping);
  v("gravity_z_m_s2", s.gravity_z_m_s2);
  v("friction.table.sliding", s.table_friction.sliding);
  v("friction.table.torsional", s.table_friction.torsional);
  v("friction.table.rolling", s.table_friction.rolling);
  v("friction.peg.sliding", s.peg_friction.sliding);
  v("friction.peg.torsional", s.peg_friction.torsional);
  v("friction.peg.rolling", s.peg_friction.rolling);
  v("friction.ring.sliding", s.ring_friction.sliding);
  v("friction.ring.torsional", s.ring_friction.torsional);
  v("friction.ring.rolling", s.ring_friction.rolling);
  v("friction.pad.sliding", s.pad_friction.sliding);
  v("friction.pad.torsional", s.pad_friction.torsional);
  v("friction.pad.rolling", s.pad_friction.rolling);
  v("pad.solref_timeconst_s", s.pad_solref_timeconst_s);
  v("pad.solref_dampratio", s.pad_solref_dampratio);
  v("pad.solimp_dmin", s.pad_solimp_dmin);
  v("pad.solimp_dmax", s.pad_solimp_dmax);
  v("pad.solimp_width_m", s.pad_solimp_width_m);
  v("pad.condim", s.pad_condim);
  v("finger.kp_n_per_m", s.finger_kp_n_per_m);
  v("finger.force_limit_n", s.finger_force_limit_n);
  v("finger.damping_n_s_per_m", s.finger_damping_n_s_per_m);
  v("finger.max_opening_m", s.finger_max_opening_m);
  v("finger.speed_m_s", s.finger_speed_m_s);
  v("finger.mass_kg", s.finger_mass_kg);
  v("hand.mass_kg", s.hand_mass_kg);
  v("hand.kp_n_per_m", s.hand_kp_n_per_m);
  v("hand.damping_n_s_per_m", s.hand_damping_n_s_per_m);
  v("hand.yaw_kp_n_m_per_rad", s.hand_yaw_kp_n_m_per_rad);
  v("hand.yaw_damping_n_m_s_per_rad", s.hand_yaw_damping_n_m_s_per_rad);
  v("hand.yaw_armature_kg_m2", s.hand_yaw_armature_kg_m2);
  v("hand.max_speed_m_s", s.hand_max_speed_m_s);
  v("hand.max_yaw_rate_rad_s", s.hand_max_yaw_rate_rad_s);
  v("arm.kp_n_m_per_rad", s.arm_kp_n_m_per_rad);
  v("arm.damping_n_m_s_per_rad", s.arm_damping_n_m_s_per_rad);
  v("arm.armature_kg_m2", s.arm_armature_kg_m2);
  v("arm.density_kg_m3", s.arm_density_kg_m3);
  v("friction.arm.sliding", s.arm_friction.sliding);
  v("friction.arm.torsional", s.arm_friction.torsional);
  v("friction.arm.rolling", s.arm_friction.rolling);
  v("arm.solref_timeconst_s", s.arm_solref_timeconst_s);
  v("arm.solref_dampratio", s.arm_solref_dampratio);
  v("arm.solimp_dmin", s.arm_solimp_dmin);
  v("arm.solimp_dmax", s.arm_solimp_dmax);
  v("arm.solimp_width_m", s.arm_solimp_width_m);
  v("ring.capsules", s.ring_capsules);
  v("ring.robot_capsules", s.ring_robot_capsules);
  v("ring.density_kg_m3", s.ring_density_kg_m3);
  v("size.njmax", s.njmax);
  v("size.nconmax", s.nconmax);
  v("size.nstack", s.nstack);
}

/// The settings as `name value` lines in visit order, numbers in shortest round-trip form, enums
/// by name (`cone elliptic`), for a session's record.
std::string format_physics_settings(const PhysicsSettings& s);

/// The first setting that makes no physical sense (non-finite, not positive where it must be, out
/// of MuJoCo's range) as "name: what is wrong", or an empty string when all are valid.
std::string validate_physics_settings(const PhysicsSettings& s);

}  // namespace surgauto::sim
