#include "surgauto/core/superquadric.hpp"

#include <cmath>

namespace surgauto::core {
namespace {

// x^k for a small non-negative integer k, by multiplication (exact and fast).
inline double ipow(double x, int k) noexcept {
  double r = 1.0;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

// A^e for the outer exponent e = m/n (>= 1); integer fast path when n divides m.
inline double outer_pow(double a, int m, int n) noexcept {
  if (m % n == 0) return ipow(a, m / n);
  return std::pow(a, static_cast<double>(m) / n);
}

}  // namespace

bool Superquadric::valid() const noexcept {
  if (!all_finite(centre) || !all_finite(rotation) || !all_finite(semi_axes)) return false;
  if (!(semi_axes.array() > 0).all()) return false;
  if (n < 1 || m < n || m > 10) return false;
  return (rotation.transpose() * rotation - Mat3::Identity()).cwiseAbs().maxCoeff() < 1e-9;
}

bool PotentialParams::valid() const noexcept {
  return is_finite(gain) && gain >= 0 && is_finite(eta) && eta >= 0 && is_finite(lambda) &&
         lambda >= 0 && is_finite(beta) && beta >= 1 && is_finite(c_min) && c_min > 0 &&
         is_finite(max_force) && max_force > 0;
}

double superquadric_isopotential(const Superquadric& q, const Vec3& x, Vec3* gradient,
                                 Mat3* hessian) noexcept {
  const Vec3 y = q.rotation.transpose() * (x - q.centre);
  const double a1 = q.semi_axes.x(), a2 = q.semi_axes.y(), a3 = q.semi_axes.z();
  const double p = y.x() / a1, r = y.y() / a2, z = y.z() / a3;
  const int n = q.n, m = q.m;
  const double p2 = p * p, r2 = r * r, z2 = z * z;
  const double pn = ipow(p2, n), rn = ipow(r2, n);  // p^(2n), r^(2n)
  const double A = pn + rn;
  const double Aq = outer_pow(A, m, n);  // A^(m/n)
  const double zm = ipow(z2, m);         // z^(2m)
  const double C = Aq + zm - 1.0;
  if (gradient == nullptr && hessian == nullptr) return C;

  // A^(m/n - 1) and A^(m/n - 2) times the products they multiply, guarded at the axis (A -> 0),
  // where every such product tends to 0 (m > 1) or has a zero coefficient (m = n = 1).
  const bool on_axis = A < 1e-150;
  const double Aq1 = on_axis ? (m == n ? 1.0 : 0.0) : Aq / A;    // A^(m/n - 1)
  const double Aq2 = on_axis ? 0.0 : Aq1 / A;                     // A^(m/n - 2)
  const double p_odd = ipow(p2, n - 1) * p;  // p^(2n-1)
  const double r_odd = ipow(r2, n - 1) * r;
  const double z_odd = ipow(z2, m - 1) * z;  // z^(2m-1)

  Vec3 gy(2.0 * m * Aq1 * p_odd / a1, 2.0 * m * Aq1 * r_odd / a2, 2.0 * m * z_odd / a3);
  if (gradient) *gradient = q.rotation * gy;
  if (hessian) {
    const double mn = static_cast<double>(m) / n;
    const double p_even = ipow(p2, n - 1);  // p^(2n-2)
    const double r_even = ipow(r2, n - 1);
    Mat3 hy = Mat3::Zero();
    const double cross = on_axis ? 0.0 : 2.0 * m * (mn - 1.0) * Aq2 * 2.0 * n;
    hy(0, 0) = (cross * p_odd * p_odd + 2.0 * m * Aq1 * (2 * n - 1) * p_even) / (a1 * a1);
    hy(1, 1) = (cross * r_odd * r_odd + 2.0 * m * Aq1 * (2 * n - 1) * r_even) / (a2 * a2);
    hy(0, 1) = hy(1, 0) = cross * p_odd * r_odd / (a1 * a2);
    hy(2, 2) = 2.0 * m * (2 * m - 1) * ipow(z2, m - 1) / (a3 * a3);
    *hessian = q.rotation * hy * q.rotation.transpose();
  }
  return C;
}

double potential_value(const Superquadric& q, const PotentialParams& p, const Vec3& x,
                       const Vec3& velocity) noexcept {
  Vec3 g;
  const double C = std::fmax(superquadric_isopotential(q, x, &g), p.c_min);
  if (p.kind == PotentialKind::kStatic) return p.gain * std::exp(-p.eta * C) / C;
  const double vn = velocity.norm(), gn = g.norm();
  if (vn == 0.0 || gn == 0.0) return 0.0;
  const double c = velocity.dot(g) / (vn * gn);
  if (c >= 0.0) return 0.0;
  return p.lambda * std::pow(-c, p.beta) * vn / C;
}

namespace {
inline Vec3 saturate(const Vec3& f, double max_norm) noexcept {
  const double n = f.norm();
  return n > max_norm ? Vec3(f * (max_norm / n)) : f;
}
}  // namespace

Vec3 potential_force(const Superquadric& q, const PotentialParams& p, const Vec3& x,
                     const Vec3& velocity, bool* clamped) noexcept {
  Vec3 g;
  Mat3 h;
  const bool dynamic = p.kind == PotentialKind::kDynamic;
  const double raw = superquadric_isopotential(q, x, &g, dynamic ? &h : nullptr);
  const bool is_clamped = !(raw > p.c_min);
  if (clamped) *clamped = is_clamped;
  const double C = is_clamped ? p.c_min : raw;
  if (!dynamic) {
    // U = A e^{-eta C} / C  =>  -dU/dC = A e^{-eta C} (eta C + 1) / C^2
    return saturate((p.gain * std::exp(-p.eta * C) * (p.eta * C + 1.0) / (C * C)) * g, p.max_force);
  }
  const double vn = velocity.norm(), gn = g.norm();
  if (vn == 0.0 || gn == 0.0) return Vec3::Zero();
  const double c = velocity.dot(g) / (vn * gn);
  if (c >= 0.0) return Vec3::Zero();
  // grad_x cos(theta) = H v / (|v||g|) - cos(theta) H g / |g|^2
  const Vec3 grad_c = (h * velocity) / (vn * gn) - (c / (gn * gn)) * (h * g);
  const double mc = -c;
  // -grad U = lambda |v| [ beta (-c)^(beta-1) grad_c / C + (-c)^beta grad C / C^2 ]
  // (clamped: the same expression at C = c_min, finite and pushing outward.)
  const Vec3 first = (p.beta * std::pow(mc, p.beta - 1.0) / C) * grad_c;
  const Vec3 second = (std::pow(mc, p.beta) / (C * C)) * g;
  return saturate(p.lambda * vn * (first + second), p.max_force);
}

}  // namespace surgauto::core
