#pragma once
// Fixed-size Eigen types used across core. No dynamic sizes in anything called per tick.
#include <Eigen/Core>

namespace surgauto::core {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

/// True when every coefficient is finite (no NaN, no Inf).
template <typename Derived>
constexpr bool all_finite(const Eigen::MatrixBase<Derived>& m) noexcept {
  for (Eigen::Index i = 0; i < m.size(); ++i) {
    const double v = m.derived().coeff(i);
    if (!(v - v == 0.0)) return false;  // NaN and Inf both fail
  }
  return true;
}

inline bool is_finite(double v) noexcept { return v - v == 0.0; }

}  // namespace surgauto::core
