#include "surgauto/camera/ring_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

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

// The same without the gradient, for a centre c and unit axis a already made.
double torus_residual(const Vec3& c, const Vec3& a, const Vec3& p, double R, double r) {
  const Vec3 q = p - c;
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

TorusFit fit_torus(const std::vector<Vec3>& all, double R, double r, bool fit_axis, const std::vector<double>& sigma_all,
                   const Vec3* eye) {
  TorusFit out;
  if (all.size() < 8) return out;
  // At most 300 points, taken evenly (deterministic).
  std::vector<Vec3> pts;
  std::vector<double> scale;
  const std::size_t step = (all.size() + 299) / 300;
  for (std::size_t i = 0; i < all.size(); i += step) {
    pts.push_back(all[i]);
    scale.push_back(std::max(sigma_all.size() == all.size() ? sigma_all[i] : 0.001, 0.0005));
  }

  // Least squares (loss 0) or a Cauchy loss of scale kCauchy * sigma (loss 1: about e^2 for small
  // e, growing only logarithmically for points far off the surface).
  constexpr double kCauchy = 2.5;
  constexpr double kTiltEvidence = 16.0;
  auto loss = [&](double e, std::size_t i, int robust) {
    if (robust == 0) return e * e;
    const double c = kCauchy * scale[i];
    return c * c * std::log1p((e / c) * (e / c));
  };
  auto weight = [&](double e, std::size_t i, int robust) {
    if (robust == 0) return 1.0;
    const double c = kCauchy * scale[i];
    return 1.0 / (1.0 + (e / c) * (e / c));
  };
  auto cost = [&](const Vec5& v, int robust) {
    double c = 0;
    const Vec3 a = axis_of(v);
    for (std::size_t i = 0; i < pts.size(); ++i) c += loss(torus_residual(v.head<3>(), a, pts[i], R, r), i, robust);
    return c;
  };
  Eigen::MatrixXd J(pts.size(), 5);
  Eigen::VectorXd e(pts.size()), wv(pts.size());
  // Levenberg-Marquardt on the first np parameters (centre; then the axis tilt).
  auto minimise = [&](Vec5& x, int np, int robust, int max_iterations) {
    double lambda = 1e-3;
    double c0 = cost(x, robust);
    for (int it = 0; it < max_iterations; ++it) {
      for (std::size_t i = 0; i < pts.size(); ++i) {
        Vec5 grad;
        e[i] = torus_residual_grad(x, pts[i], R, r, &grad);
        wv[i] = weight(e[i], i, robust);
        for (int k = 0; k < np; ++k) J(i, k) = grad[k];
      }
      const auto Jn = J.leftCols(np);
      const Eigen::MatrixXd JtJ = Jn.transpose() * wv.asDiagonal() * Jn;
      const Eigen::VectorXd g = Jn.transpose() * wv.cwiseProduct(e);
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        Eigen::MatrixXd Am = JtJ;
        Am.diagonal() *= (1.0 + lambda);
        const Eigen::VectorXd dx = Am.ldlt().solve(-g);
        Vec5 xn = x;
        xn.head(np) += dx;
        const double cn = cost(xn, robust);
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
  };

  // Starts: the algebraic circle fit's centre (or the points' mean), the tube's centre height below
  // the median point, axis vertical; seen from the side (a short arc of a ring at a grazing angle,
  // e.g. held in the gripper) also that centre moved toward and away from the camera by a tube
  // diameter and by a ring radius, where the outer wall of the near side is taken for the inner
  // wall of the far side. Each start is fitted with the axis held vertical; the best by the robust
  // cost goes on with the axis free, then with the Cauchy loss.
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
  Vec5 base;
  base << cx, cy, zs[zs.size() / 2] - 0.5 * r, 0.0, 0.0;
  std::vector<Vec5> starts{base};
  if (eye) {
    Eigen::Vector2d w = mean.head<2>() - eye->head<2>();
    if (w.norm() > 1e-9) {
      w.normalize();
      for (const double s : {2 * r, -2 * r, R, -R}) {
        Vec5 x = base;
        x[0] += s * w.x();
        x[1] += s * w.y();
        starts.push_back(x);
      }
    }
  }
  auto inlier_share = [&](const Vec5& v) {
    const Vec3 a = axis_of(v);
    int n = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) n += std::abs(torus_residual(v.head<3>(), a, pts[i], R, r)) <= 3 * scale[i];
    return static_cast<double>(n) / static_cast<double>(pts.size());
  };
  Vec5 x = base;
  double best = std::numeric_limits<double>::infinity();
  for (Vec5 s : starts) {  // a few iterations each (the first alone when it fits), then the best on
    minimise(s, 3, 0, 6);
    if (best == std::numeric_limits<double>::infinity() && inlier_share(s) >= 0.95) {
      x = s;
      break;
    }
    const double c = cost(s, 1);
    if (c < best) {
      best = c;
      x = s;
    }
  }
  minimise(x, 3, 0, 30);
  // Along the rays (with the eye known): the noise of a depth camera is along each pixel's ray, and
  // a surface as curved as the tube (radius 5-7 mm) under range noise of 2-5 mm (1-1.4 m away)
  // is pulled toward the camera by a fit of the points' distances to it (a point pushed into the
  // tube is at most r from its surface, one pushed out is as far as it was pushed). So the last
  // stages minimise, robustly, how far each point lies along its own ray behind (or before) the
  // torus surface: the ray against the tube near the point, taken as the cylinder of radius r
  // around the tangent of the tube's centre circle there (closed form; the circle's radius R is 5x
  // the tube's). A ray that misses that cylinder costs its range at the nearest approach and
  // how far it misses, on the scale kLateral (the ray itself is exact).
  std::vector<Vec3> dirs;
  if (eye)
    for (const auto& p : pts) dirs.push_back((p - *eye).normalized());
  constexpr double kLateral = 0.001;
  auto ray_residual = [&](const Vec3& centre, const Vec3& a, std::size_t i) {
    const Vec3 q = pts[i] - centre;
    const Vec3 radial = q - q.dot(a) * a;
    const double rho = radial.norm();
    if (rho < 1e-9) return torus_residual(centre, a, pts[i], R, r) / scale[i];
    const Vec3 u = radial / rho;
    const Vec3 tau = a.cross(u);
    const Vec3 pc = q - R * u;  // from the tube's centre circle to the point
    const Vec3 A = dirs[i] - dirs[i].dot(tau) * tau;
    const Vec3 B = pc - pc.dot(tau) * tau;
    const double aa = A.squaredNorm(), ab = A.dot(B), bb = B.squaredNorm();
    if (aa < 1e-12) return (std::sqrt(bb) - r) / scale[i];
    const double disc = ab * ab - aa * (bb - r * r);
    if (disc >= 0) return (ab + std::sqrt(disc)) / aa / scale[i];  // the root nearer the eye: the front
    const double dc = ab / aa;
    const double miss = (B - dc * A).norm() - r;
    return std::copysign(std::hypot(dc / scale[i], miss / kLateral), dc);
  };
  auto ray_cost = [&](const Vec5& v) {
    double c = 0;
    const Vec3 a = axis_of(v);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const double z = ray_residual(v.head<3>(), a, i) / kCauchy;
      c += kCauchy * kCauchy * std::log1p(z * z);
    }
    return c;
  };
  Eigen::VectorXd rv(pts.size());
  auto minimise_rays = [&](Vec5& sol, int np) {
    double lambda = 1e-3;
    double c0 = ray_cost(sol);
    for (int it = 0; it < 10; ++it) {  // from the converged distance fit: a few steps
      const Vec3 ax = axis_of(sol);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        rv[i] = ray_residual(sol.head<3>(), ax, i);
        const double z = rv[i] / kCauchy;
        wv[i] = 1.0 / (1.0 + z * z);
      }
      for (int k = 0; k < np; ++k) {  // forward differences
        Vec5 xk = sol;
        const double hk = 1e-7;
        xk[k] += hk;
        const Vec3 ak = axis_of(xk);
        for (std::size_t i = 0; i < pts.size(); ++i) J(i, k) = (ray_residual(xk.head<3>(), ak, i) - rv[i]) / hk;
      }
      const auto Jn = J.leftCols(np);
      const Eigen::MatrixXd JtJ = Jn.transpose() * wv.asDiagonal() * Jn;
      const Eigen::VectorXd g = Jn.transpose() * wv.cwiseProduct(rv);
      bool improved = false;
      for (int tries = 0; tries < 8 && !improved; ++tries) {
        Eigen::MatrixXd Am = JtJ;
        Am.diagonal() *= (1.0 + lambda);
        const Eigen::VectorXd dx = Am.ldlt().solve(-g);
        Vec5 xn = sol;
        xn.head(np) += dx;
        const double cn = ray_cost(xn);
        if (std::isfinite(cn) && cn < c0) {
          const double gain = c0 - cn;
          sol = xn;
          c0 = cn;
          lambda = std::max(lambda / 3, 1e-9);
          improved = true;
          if (gain < 1e-9 * c0 + 1e-12) it = 1000;  // converged
        } else {
          lambda *= 10;
        }
      }
      if (!improved) break;
    }
  };

  // Flat, or tilted: the tilt only when the points say so clearly (the robust cost in sigma units
  // falls by more than kTiltEvidence for the two more parameters). Seen far and low, a flat ring's
  // noisy near side is fitted a little better by a tilted torus whose centre is off by millimetres.
  auto evidence = [&](const Vec5& v) {
    if (eye) return ray_cost(v);
    double c = 0;
    const Vec3 a = axis_of(v);
    for (std::size_t i = 0; i < pts.size(); ++i)
      c += loss(torus_residual(v.head<3>(), a, pts[i], R, r), i, 1) / (scale[i] * scale[i]);
    return c;
  };
  Vec5 flat = x;
  minimise(flat, 3, 1, 30);
  if (eye) minimise_rays(flat, 3);
  x = flat;
  // (Only when the flat fit leaves points off the torus or residuals beyond their noise.)
  if (fit_axis && (inlier_share(flat) < 0.97 || evidence(flat) > 2.0 * static_cast<double>(pts.size()))) {
    Vec5 tilted = flat;
    minimise(tilted, 5, 0, 30);
    minimise(tilted, 5, 1, 30);
    if (eye) minimise_rays(tilted, 5);
    if (evidence(flat) - evidence(tilted) > kTiltEvidence) x = tilted;
  }

  out.centre = x.head<3>();
  out.axis = axis_of(x);
  double ss = 0, ss_all = 0;
  int inliers = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double ei = torus_residual(x.head<3>(), out.axis, pts[i], R, r);
    ss_all += ei * ei;
    if (std::abs(ei) > 3 * scale[i]) continue;
    ss += ei * ei;
    ++inliers;
  }
  out.inlier_fraction = static_cast<double>(inliers) / static_cast<double>(pts.size());
  out.inlier_rms = inliers > 0 ? std::sqrt(ss / inliers) : 0.0;
  out.rms = std::sqrt(ss_all / static_cast<double>(pts.size()));
  out.ok = out.centre.allFinite() && out.axis.allFinite() && std::isfinite(out.rms) && inliers >= 8;
  return out;
}

std::array<bool, 16> angular_sectors(const std::vector<Vec3>& pts, const Vec3& centre, const Vec3& axis) {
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
  return hit;
}

double angular_coverage(const std::vector<Vec3>& pts, const Vec3& centre, const Vec3& axis) {
  const std::array<bool, 16> hit = angular_sectors(pts, centre, axis);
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

namespace {

// Where the ray eye + t d (d unit, descending or level) first meets the vertical capped cylinder
// of axis c, radius pr, between base and top: true and the range t; or false, by how much it
// misses (beside the side, over the top or under the base) and t at its nearest approach.
bool ray_meets_peg(const Vec3& eye, const Vec3& d, const Eigen::Vector2d& c, double pr, double base, double top,
                   double& t, double& miss) {
  const double ox = eye.x() - c.x(), oy = eye.y() - c.y();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a < 1e-14) {  // straight down
    miss = std::hypot(ox, oy) - pr;
    if (!(d.z() < 0)) return false;
    t = (top - eye.z()) / d.z();
    return miss <= 0;
  }
  const double b = ox * d.x() + oy * d.y();  // half of the linear coefficient
  const double cc = ox * ox + oy * oy - pr * pr;
  const double disc = b * b - a * cc;
  if (disc < 0) {  // passes beside the infinite cylinder
    t = -b / a;
    miss = std::hypot(ox + t * d.x(), oy + t * d.y()) - pr;
    return false;
  }
  const double s = std::sqrt(disc);
  const double t1 = (-b - s) / a, t2 = (-b + s) / a;
  const double z1 = eye.z() + t1 * d.z(), z2 = eye.z() + t2 * d.z();
  t = t1;
  if (z1 <= top && z1 >= base) return true;
  if (z1 > top) {
    if (z2 <= top && d.z() < 0) {  // enters through the top face
      t = (top - eye.z()) / d.z();
      return true;
    }
    t = t2;
    miss = z2 - top;  // over the top: the lowest point inside the cylinder
    return false;
  }
  miss = base - z1;  // under the base (below the table)
  return false;
}

double huber(double r, double k) {
  const double a = std::abs(r);
  return a <= k ? 0.5 * r * r : k * (a - 0.5 * k);
}

// Nelder-Mead minimisation of f from x0 with initial steps `step` on each coordinate.
template <class F>
Vec3 nelder_mead(const F& f, const Vec3& x0, double step, int max_evaluations) {
  std::array<Vec3, 4> s;
  std::array<double, 4> fs;
  s[0] = x0;
  for (int k = 0; k < 3; ++k) {
    s[k + 1] = x0;
    s[k + 1][k] += step;
  }
  for (int k = 0; k < 4; ++k) fs[k] = f(s[k]);
  int evaluations = 4;
  while (evaluations < max_evaluations) {
    std::array<int, 4> o{0, 1, 2, 3};
    std::sort(o.begin(), o.end(), [&](int a, int b) { return fs[a] < fs[b]; });
    const int best = o[0], worst = o[3], second = o[2];
    double size = 0;
    for (int k = 1; k < 4; ++k) size = std::max(size, (s[o[k]] - s[best]).cwiseAbs().maxCoeff());
    if (size < 1e-7) break;
    Vec3 centroid = Vec3::Zero();
    for (int k = 0; k < 3; ++k) centroid += s[o[k]] / 3.0;
    const Vec3 xr = centroid + (centroid - s[worst]);
    const double fr = f(xr);
    ++evaluations;
    if (fr < fs[best]) {
      const Vec3 xe = centroid + 2.0 * (centroid - s[worst]);
      const double fe = f(xe);
      ++evaluations;
      s[worst] = fe < fr ? xe : xr;
      fs[worst] = std::min(fe, fr);
    } else if (fr < fs[second]) {
      s[worst] = xr;
      fs[worst] = fr;
    } else {
      const bool outside = fr < fs[worst];
      const Vec3 xc = outside ? centroid + 0.5 * (xr - centroid) : centroid + 0.5 * (s[worst] - centroid);
      const double fc = f(xc);
      ++evaluations;
      if (fc < (outside ? fr : fs[worst])) {
        s[worst] = xc;
        fs[worst] = fc;
      } else {
        for (int k = 1; k < 4; ++k) {
          s[o[k]] = s[best] + 0.5 * (s[o[k]] - s[best]);
          fs[o[k]] = f(s[o[k]]);
        }
        evaluations += 3;
      }
    }
  }
  int best = 0;
  for (int k = 1; k < 4; ++k)
    if (fs[k] < fs[best]) best = k;
  return s[best];
}

}  // namespace

PegFit fit_peg(const std::vector<Vec3>& pts, const std::vector<double>& range_sigma, double pr, double base_z,
               const Vec3& eye, const std::vector<Vec3>& free_pts, const std::vector<double>& free_sigma) {
  PegFit out;
  if (pts.size() < 5) return out;
  // Rays: unit direction from the eye, measured range, range sigma (at most 400, evenly taken).
  struct Ray {
    Vec3 d;
    double t, s;
  };
  std::vector<Ray> rays;
  const std::size_t step = (pts.size() + 399) / 400;
  for (std::size_t i = 0; i < pts.size(); i += step) {
    const Vec3 v = pts[i] - eye;
    const double t = v.norm();
    if (!(t > 1e-9)) continue;
    const double s = range_sigma.size() == pts.size() ? range_sigma[i] : 0.001;
    rays.push_back({v / t, t, std::max(s, 2e-4)});
  }
  if (rays.size() < 5) return out;
  std::vector<Ray> free;  // rays that saw past the peg: the model must not stop them short
  for (std::size_t i = 0; i < free_pts.size(); ++i) {
    const Vec3 v = free_pts[i] - eye;
    const double t = v.norm();
    if (!(t > 1e-9)) continue;
    const double s = free_sigma.size() == free_pts.size() ? free_sigma[i] : 0.001;
    free.push_back({v / t, t, std::max(s, 2e-4)});
  }
  constexpr double kFreeSigmas = 3.0;
  // A ray that misses the model: its miss distance on the scale of a pixel's footprint (the ray
  // itself is exact), and its range against the range of its nearest approach, so that the cost
  // is continuous where a ray starts to miss.
  constexpr double kLateral = 0.001;
  constexpr double kHuber = 2.0;
  constexpr double kLowest = 0.002;
  double zmax = -1e9;
  for (const auto& p : pts) zmax = std::max(zmax, p.z());
  bool use_free = false;
  auto cost = [&](const Vec3& x) {
    double c = 0;
    const Eigen::Vector2d axis(x.x(), x.y());
    for (const auto& r : rays) {
      double t = 0, miss = 0;
      ray_meets_peg(eye, r.d, axis, pr, base_z, x.z(), t, miss);
      const double range = (r.t - t) / r.s;
      const double lateral = miss > 0 ? miss / kLateral : 0.0;
      c += huber(std::hypot(range, lateral), kHuber);
    }
    for (std::size_t k = 0; use_free && k < free.size(); ++k) {
      const Ray& r = free[k];
      double t = 0, miss = 0;
      if (!ray_meets_peg(eye, r.d, axis, pr, base_z, x.z(), t, miss)) continue;
      const double short_by = (r.t - kFreeSigmas * r.s - t) / r.s;
      if (short_by > 0) c += huber(short_by, kHuber);
    }
    // Above the top of the highest rays nothing in them says where the top is (a top face seen
    // edge-on holds one row of samples, explained nearly as well by the side): of the tops that
    // explain the rays, the lowest.
    return c + kLowest * (x.z() - zmax) / kLateral;
  };

  // Start: the top from the highest 4 mm band, the axis from the mean of the points pushed away
  // from the eye by the mean depth of a half cylinder seen from the side (pi/4 of the radius).
  std::vector<double> band;
  Eigen::Vector2d m = Eigen::Vector2d::Zero();
  for (const auto& p : pts) {
    m += p.head<2>();
    if (p.z() > zmax - 0.004) band.push_back(p.z());
  }
  m /= static_cast<double>(pts.size());
  std::nth_element(band.begin(), band.begin() + band.size() / 2, band.end());
  Eigen::Vector2d away = m - eye.head<2>();
  if (away.norm() > 1e-9) away.normalize();
  Vec3 x(m.x() + M_PI / 4 * pr * away.x(), m.y() + M_PI / 4 * pr * away.y(), band[band.size() / 2]);
  // Nelder-Mead on (x, y, top), restarted with smaller simplices: the cost has kinks (a ray going
  // from the side to the top face) on which a single run can stall. The rays that saw past the peg
  // come in only from there (from the rough start they would rather push the top down than the
  // axis aside).
  for (const double s : {0.003, 0.001, 0.0003, 0.0001}) x = nelder_mead(cost, x, s, 400);
  use_free = !free.empty();
  if (use_free)
    for (const double s : {0.0005, 0.0001}) x = nelder_mead(cost, x, s, 400);
  out.top = x;
  out.ok = out.top.allFinite();
  return out;
}

PegFit fit_peg(const std::vector<Vec3>& pts, double pr, const Vec3& eye) {
  double zmin = 1e9;
  for (const auto& p : pts) zmin = std::min(zmin, p.z());
  return fit_peg(pts, {}, pr, zmin - 1e-6, eye, {}, {});
}

}  // namespace surgauto::camera
