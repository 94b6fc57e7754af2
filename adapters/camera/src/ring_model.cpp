#include "surgauto/camera/ring_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <Eigen/Dense>

namespace surgauto::camera {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec5 = Eigen::Matrix<double, 5, 1>;

Vec3 axis_of(const Vec5& x) { return Vec3(x[3], x[4], 1.0).normalized(); }

// Residual of one point and its gradient with respect to (centre, axis parameters a, b), analytic:
// e = sqrt((rho - R)^2 + h^2) - r with h = q.axis, rho = |q - h axis|, q = p - centre.
double torus_residual_grad(const Vec5& x, const Vec3& p, double R, double r, Vec5* grad) {
  const Vec3 n(x[3], x[4], 1.0);
  const double nn = n.norm();
  const Vec3 a = n / nn;
  const Vec3 q = p - x.head<3>();
  const double h = q.dot(a);
  const double rho = std::max(std::sqrt(std::max(q.squaredNorm() - h * h, 0.0)), 1e-12);
  const double s = std::max(std::sqrt((rho - R) * (rho - R) + h * h), 1e-12);
  if (grad) {
    const Vec3 dc = ((rho - R) * (-q + h * a) / rho - h * a) / s;
    (*grad)[0] = dc[0];
    (*grad)[1] = dc[1];
    (*grad)[2] = dc[2];
    const double k = h * (R / rho) / s;  // de/dh through both rho and h
    // dh/dalpha = q . (e_x - a a_x) / |n|, likewise for beta.
    (*grad)[3] = k * (q.x() - h * a.x()) / nn;
    (*grad)[4] = k * (q.y() - h * a.y()) / nn;
  }
  return s - r;
}

double torus_residual(const Vec5& x, const Vec3& p, double R, double r) {
  const Vec3 a = axis_of(x);
  const Vec3 q = p - x.head<3>();
  const double h = q.dot(a);
  const double rho = (q - h * a).norm();
  return std::sqrt((rho - R) * (rho - R) + h * h) - r;
}

// Algebraic (Kasa) circle fit in the xy plane: x^2 + y^2 + D x + E y + F = 0.
bool kasa_circle(const std::vector<Vec3>& pts, double& cx, double& cy, double& radius) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Vec3 b = Vec3::Zero();
  for (const auto& p : pts) {
    const Vec3 row(p.x(), p.y(), 1.0);
    A += row * row.transpose();
    b -= row * (p.x() * p.x() + p.y() * p.y());
  }
  const Vec3 s = A.ldlt().solve(b);
  if (!s.allFinite()) return false;
  cx = -s[0] / 2;
  cy = -s[1] / 2;
  const double r2 = cx * cx + cy * cy - s[2];
  if (!(r2 > 0)) return false;
  radius = std::sqrt(r2);
  return true;
}

}  // namespace

TorusFit fit_torus(const std::vector<Vec3>& all, double R, double r, bool fit_axis) {
  TorusFit out;
  if (all.size() < 8) return out;
  // At most 300 points, taken evenly (deterministic).
  std::vector<Vec3> pts;
  const std::size_t step = (all.size() + 299) / 300;
  for (std::size_t i = 0; i < all.size(); i += step) pts.push_back(all[i]);

  Vec3 mean = Vec3::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  double cx = mean.x(), cy = mean.y(), radius = 0;
  if (!kasa_circle(pts, cx, cy, radius) || radius < 0.3 * R || radius > 2.0 * R) {
    cx = mean.x();
    cy = mean.y();
  }
  std::vector<double> zs;
  for (const auto& p : pts) zs.push_back(p.z());
  std::nth_element(zs.begin(), zs.begin() + zs.size() / 2, zs.end());
  Vec5 x;
  x << cx, cy, zs[zs.size() / 2] - 0.5 * r, 0.0, 0.0;
  const int np = fit_axis ? 5 : 3;

  auto cost = [&](const Vec5& v) {
    double c = 0;
    for (const auto& p : pts) {
      const double e = torus_residual(v, p, R, r);
      c += e * e;
    }
    return c;
  };
  double lambda = 1e-3;
  double c0 = cost(x);
  Eigen::MatrixXd J(pts.size(), np);
  Eigen::VectorXd e(pts.size());
  for (int it = 0; it < 30; ++it) {
    for (std::size_t i = 0; i < pts.size(); ++i) {
      Vec5 grad;
      e[i] = torus_residual_grad(x, pts[i], R, r, &grad);
      for (int k = 0; k < np; ++k) J(i, k) = grad[k];
    }
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * e;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      Eigen::MatrixXd Am = JtJ;
      Am.diagonal() *= (1.0 + lambda);
      const Eigen::VectorXd dx = Am.ldlt().solve(-g);
      Vec5 xn = x;
      xn.head(np) += dx;
      const double cn = cost(xn);
      if (std::isfinite(cn) && cn < c0) {
        const double gain = c0 - cn;
        x = xn;
        c0 = cn;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        if (gain < 1e-14 * pts.size()) it = 1000;  // converged
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  out.centre = x.head<3>();
  out.axis = axis_of(x);
  out.rms = std::sqrt(c0 / static_cast<double>(pts.size()));
  out.ok = out.centre.allFinite() && out.axis.allFinite() && std::isfinite(out.rms);
  return out;
}

double angular_coverage(const std::vector<Vec3>& pts, const Vec3& centre, const Vec3& axis) {
  const Vec3 a = axis.normalized();
  const Vec3 u = a.unitOrthogonal();
  const Vec3 w = a.cross(u);
  std::array<bool, 16> hit{};
  for (const auto& p : pts) {
    const Vec3 q = p - centre;
    const double ang = std::atan2(q.dot(w), q.dot(u));  // -pi..pi
    int bin = static_cast<int>(std::floor((ang + M_PI) / (2 * M_PI) * 16));
    hit[std::clamp(bin, 0, 15)] = true;
  }
  int n = 0;
  for (bool h : hit) n += h ? 1 : 0;
  return n / 16.0;
}

Vec3 grasp_point(const Vec3& centre, const Vec3& axis, double R) {
  const Vec3 a = axis.normalized();
  // u: the in-plane direction closest to base x (stable parametrisation for flat rings).
  Vec3 u = Vec3::UnitX() - a * a.x();
  if (u.norm() < 1e-9) u = a.unitOrthogonal();
  u.normalize();
  const Vec3 w = a.cross(u);
  auto at = [&](double th) -> Vec3 { return centre + R * (std::cos(th) * u + std::sin(th) * w); };
  constexpr int kN = 720;
  const double step = 2 * M_PI / kN;
  bool crossing = false;
  Vec3 best = at(0);
  for (int i = 0; i < kN; ++i) {
    double t0 = i * step, t1 = (i + 1) * step;
    double y0 = at(t0).y(), y1 = at(t1).y();
    if (y0 == 0.0 || (y0 < 0) != (y1 < 0)) {
      for (int k = 0; k < 60 && y0 != 0.0; ++k) {  // bisection on the bracket
        const double tm = 0.5 * (t0 + t1);
        const double ym = at(tm).y();
        if ((ym < 0) == (y0 < 0)) {
          t0 = tm;
          y0 = ym;
        } else {
          t1 = tm;
        }
      }
      const Vec3 p = at(t0);
      if (!crossing || p.x() < best.x()) best = p;
      crossing = true;
    }
  }
  if (crossing) return best;
  // No crossing: the single minimum of |y|, refined by golden section around the best sample.
  int bi = 0;
  double by = std::abs(at(0).y());
  for (int i = 1; i < kN; ++i) {
    const double y = std::abs(at(i * step).y());
    if (y < by) {
      by = y;
      bi = i;
    }
  }
  double lo = (bi - 1) * step, hi = (bi + 1) * step;
  const double g = 0.5 * (std::sqrt(5.0) - 1);
  for (int k = 0; k < 80; ++k) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (std::abs(at(m1).y()) < std::abs(at(m2).y()))
      hi = m2;
    else
      lo = m1;
  }
  return at(0.5 * (lo + hi));
}

PegFit fit_peg(const std::vector<Vec3>& pts, double pr, const Vec3& eye) {
  PegFit out;
  if (pts.size() < 5) return out;
  double zmax = -1e9;
  for (const auto& p : pts) zmax = std::max(zmax, p.z());
  std::vector<double> band;
  Eigen::Vector2d band_mean = Eigen::Vector2d::Zero();
  for (const auto& p : pts)
    if (p.z() > zmax - 0.004) {
      band.push_back(p.z());
      band_mean += p.head<2>();
    }
  band_mean /= static_cast<double>(band.size());
  std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
  const double ztop = band[band.size() / 2];
  std::vector<Eigen::Vector2d> side;
  for (const auto& p : pts)
    if (p.z() < ztop - 0.004) side.push_back(p.head<2>());
  Eigen::Vector2d c = band_mean;
  if (side.size() >= 8) {
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const auto& s : side) m += s;
    m /= static_cast<double>(side.size());
    Eigen::Vector2d away = m - eye.head<2>();
    if (away.norm() > 1e-9) away.normalize();
    c = m + 0.6 * pr * away;
    for (int it = 0; it < 20; ++it) {  // Gauss-Newton on sum (|s - c| - pr)^2
      Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
      Eigen::Vector2d b = Eigen::Vector2d::Zero();
      for (const auto& s : side) {
        const Eigen::Vector2d d = c - s;
        const double n = std::max(d.norm(), 1e-12);
        const Eigen::Vector2d j = d / n;
        const double e = n - pr;
        A += j * j.transpose();
        b -= j * e;
      }
      const Eigen::Vector2d dc = A.ldlt().solve(b);
      if (!dc.allFinite()) break;
      c += dc;
      if (dc.norm() < 1e-9) break;
    }
  }
  out.top = Vec3(c.x(), c.y(), ztop);
  out.ok = out.top.allFinite();
  return out;
}

}  // namespace surgauto::camera
