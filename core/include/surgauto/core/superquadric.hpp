#pragma once
// Superquadric isopotentials and the repulsive potentials of Ginesi et al., "Dynamic Movement
// Primitives: Volumetric Obstacle Avoidance" (the paper's ref. [18]).
//
// In the obstacle's own frame, y = R^T (x - centre), with semi-axes a and integer exponents n, m:
//   C(x) = ( (y1/a1)^(2n) + (y2/a2)^(2n) )^(m/n) + (y3/a3)^(2m) - 1
// C = 0 on the surface, C < 0 inside, C > 0 outside. A peg is n = 1 (circular cross-section)
// with m >= 2 (flat ends; larger m, sharper edges).
//
// Static potential   U_S(x)    = A exp(-eta C) / C,                      phi_S = -grad U_S
// Dynamic potential  U_D(x, v) = lambda (-cos theta)^beta |v| / C  if cos theta < 0, else 0,
//   cos theta = <v, grad C> / (|v| |grad C|),                             phi_D = -grad_x U_D
// phi is exact (analytic gradient and Hessian of C). At or inside the surface (C <= c_min) C is
// clamped to c_min: the force stays finite and points outward, and the caller is told.
// Everything here is real-time safe: no allocation, no throw.
#include <cstdint>

#include "surgauto/core/types.hpp"

namespace surgauto::core {

struct Superquadric {
  Vec3 centre = Vec3::Zero();
  Mat3 rotation = Mat3::Identity();  ///< world_from_obstacle; columns are the obstacle's axes
  Vec3 semi_axes = Vec3::Constant(0.1);
  int n = 1;  ///< cross-section exponent (1 = ellipse)
  int m = 2;  ///< axial exponent, m >= n

  /// Valid when semi-axes are positive and finite, 1 <= n <= m <= 10, rotation orthonormal.
  bool valid() const noexcept;
};

/// C(x); optionally its gradient and Hessian with respect to x (world frame).
double superquadric_isopotential(const Superquadric& q, const Vec3& x, Vec3* gradient = nullptr,
                                 Mat3* hessian = nullptr) noexcept;

enum class PotentialKind : int32_t { kStatic = 0, kDynamic = 1 };

struct PotentialParams {
  PotentialKind kind = PotentialKind::kStatic;
  double gain = 10.0;     ///< A of the static potential
  double eta = 1.0;       ///< eta >= 0 of the static potential
  double lambda = 10.0;   ///< lambda of the dynamic potential
  double beta = 2.0;      ///< beta >= 1 of the dynamic potential
  double c_min = 1e-3;    ///< C is clamped to at least this (finite force at/inside the surface)
  double max_force = 500; ///< |phi| of one obstacle is saturated here (same units as K (g - x))

  bool valid() const noexcept;
};

/// The value of the potential (for finite-difference checks and plots); C clamped as for phi.
double potential_value(const Superquadric& q, const PotentialParams& p, const Vec3& x,
                       const Vec3& velocity) noexcept;

/// phi = -grad_x U at (x, velocity). Sets *clamped when C <= c_min (at or inside the surface).
Vec3 potential_force(const Superquadric& q, const PotentialParams& p, const Vec3& x,
                     const Vec3& velocity, bool* clamped = nullptr) noexcept;

}  // namespace surgauto::core
