#include "surgauto/camera/render.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "pixel_rng.hpp"

namespace surgauto::camera {

bool project(const scene::CameraModel& camera, const Eigen::Vector3d& p_base, double& u, double& v) {
  const Eigen::Vector3d p = camera.base_from_camera.inverse() * p_base;
  if (!(p.z() > 1e-9)) return false;
  u = camera.fx * p.x() / p.z() + camera.cx;
  v = camera.fy * p.y() / p.z() + camera.cy;
  return std::isfinite(u) && std::isfinite(v);
}

namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Hit {
  double t = kInf;
  Vec3 normal = Vec3::UnitZ();
  std::array<unsigned char, 3> rgb{0, 0, 0};
};

// Ray-sphere interval for the bounding sphere; d is a unit vector.
bool sphere_interval(const Vec3& o, const Vec3& d, const Vec3& c, double radius, double& t0, double& t1) {
  const Vec3 oc = o - c;
  const double b = d.dot(oc);
  const double cc = oc.squaredNorm() - radius * radius;
  const double disc = b * b - cc;
  if (disc < 0) return false;
  const double s = std::sqrt(disc);
  t0 = -b - s;
  t1 = -b + s;
  return t1 > 0;
}

struct Cylinder {  // vertical, capped at the top, standing on its base
  Vec3 base;
  double radius, height;
  std::array<unsigned char, 3> rgb;
  Vec3 bs_centre;
  double bs_radius;

  void intersect(const Vec3& o, const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!sphere_interval(o, d, bs_centre, bs_radius, t0, t1) || t0 >= hit.t) return;
    const double ox = o.x() - base.x(), oy = o.y() - base.y();
    const double a = d.x() * d.x() + d.y() * d.y();
    const double top = base.z() + height;
    if (a > 1e-14) {
      const double b = 2 * (ox * d.x() + oy * d.y());
      const double c = ox * ox + oy * oy - radius * radius;
      const double disc = b * b - 4 * a * c;
      if (disc >= 0) {
        const double t = (-b - std::sqrt(disc)) / (2 * a);
        const double z = o.z() + t * d.z();
        if (t > 0 && t < hit.t && z >= base.z() && z <= top) {
          hit.t = t;
          hit.normal = Vec3(ox + t * d.x(), oy + t * d.y(), 0).normalized();
          hit.rgb = rgb;
        }
      }
    }
    if (d.z() < 0) {
      const double t = (top - o.z()) / d.z();
      const double x = ox + t * d.x(), y = oy + t * d.y();
      if (t > 0 && t < hit.t && x * x + y * y <= radius * radius) {
        hit.t = t;
        hit.normal = Vec3::UnitZ();
        hit.rgb = rgb;
      }
    }
  }
};

struct Torus {
  Vec3 centre;
  Eigen::Matrix3d local_from_base;  // rows: u, w, axis
  double major, minor;
  std::array<unsigned char, 3> rgb;

  double sdf(const Vec3& p) const {
    const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
    const double qx = rho - major;
    return std::sqrt(qx * qx + p.z() * p.z()) - minor;
  }

  void intersect(const Vec3& o, const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!sphere_interval(o, d, centre, major + minor, t0, t1) || t0 >= hit.t) return;
    // Sphere tracing in the torus frame: the signed distance never overshoots the surface.
    const Vec3 lo = local_from_base * (o - centre);
    const Vec3 ld = local_from_base * d;
    double t = std::max(t0, 0.0);
    const double t_end = std::min(t1, hit.t);
    for (int i = 0; i < 400 && t <= t_end; ++i) {
      const Vec3 p = lo + t * ld;
      const double dist = sdf(p);
      if (dist < 1e-7) {
        const double rho = std::max(std::sqrt(p.x() * p.x() + p.y() * p.y()), 1e-12);
        const Vec3 on_circle(major * p.x() / rho, major * p.y() / rho, 0.0);
        hit.t = t;
        hit.normal = local_from_base.transpose() * (p - on_circle).normalized();
        hit.rgb = rgb;
        return;
      }
      t += dist;
    }
  }
};

struct OrientedBox {
  Box box;
  double bs_radius;

  void intersect(const Vec3& o, const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!sphere_interval(o, d, box.centre, bs_radius, t0, t1) || t0 >= hit.t) return;
    const Vec3 lo = box.axes.transpose() * (o - box.centre);
    const Vec3 ld = box.axes.transpose() * d;
    double tmin = -kInf, tmax = kInf;
    int axis = -1;
    double sign = 1;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(ld[k]) < 1e-15) {
        if (std::abs(lo[k]) > box.half[k]) return;
        continue;
      }
      double ta = (-box.half[k] - lo[k]) / ld[k];
      double tb = (box.half[k] - lo[k]) / ld[k];
      double s = -1;
      if (ta > tb) {
        std::swap(ta, tb);
        s = 1;
      }
      if (ta > tmin) {
        tmin = ta;
        axis = k;
        sign = s;
      }
      tmax = std::min(tmax, tb);
      if (tmin > tmax) return;
    }
    if (axis < 0 || tmin <= 0 || tmin >= hit.t) return;
    hit.t = tmin;
    hit.normal = sign * box.axes.col(axis);
    hit.rgb = box.rgb;
  }
};

void validate_camera(const scene::CameraModel& c) {
  const auto& m = c.base_from_camera.matrix();
  if (c.width <= 0 || c.height <= 0 || c.width > 8192 || c.height > 8192)
    throw std::invalid_argument("camera: width and height must be 1..8192");
  if (!(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.fx) || !std::isfinite(c.fy) || !std::isfinite(c.cx) ||
      !std::isfinite(c.cy) || !m.allFinite())
    throw std::invalid_argument("camera: intrinsics and pose must be finite, fx and fy > 0");
}

// Pixel rectangle that holds the image of a sphere (conservative: the projected corners of its
// bounding cube); the whole image when any corner is near or behind the camera.
struct Rect {
  int u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  bool contains(int u, int v) const { return u >= u0 && u <= u1 && v >= v0 && v <= v1; }
};
Rect screen_rect(const scene::CameraModel& cam, const Vec3& c, double radius) {
  Rect r{cam.width, -1, cam.height, -1};
  const Eigen::Isometry3d cam_from_base = cam.base_from_camera.inverse();
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner = c + radius * Vec3(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1);
    const Vec3 p = cam_from_base * corner;
    if (p.z() < 1e-3) return Rect{0, cam.width - 1, 0, cam.height - 1};
    const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
    r.u0 = std::min(r.u0, static_cast<int>(std::floor(std::max(u, -1.0))) - 1);
    r.u1 = std::max(r.u1, static_cast<int>(std::ceil(std::min(u, cam.width + 1.0))) + 1);
    r.v0 = std::min(r.v0, static_cast<int>(std::floor(std::max(v, -1.0))) - 1);
    r.v1 = std::max(r.v1, static_cast<int>(std::ceil(std::min(v, cam.height + 1.0))) + 1);
  }
  return r;
}

unsigned char to_byte(double v) {
  return static_cast<unsigned char>(std::clamp(v, 0.0, 255.0) + 0.5);  // round half up
}

}  // namespace

Frame render(const SimScene& scene, const RenderOptions& opt) {
  const auto& cam = scene.board.camera;
  validate_camera(cam);
  Frame frame;
  frame.camera = cam;
  frame.time_ms = opt.time_ms;
  frame.resize(cam.width, cam.height);

  std::vector<Cylinder> pegs;
  for (const auto& p : scene.board.pegs) {
    const Vec3 mid = p.base + Vec3(0, 0, p.height / 2);
    pegs.push_back({p.base, p.radius, p.height, scene::colour_rgb(p.colour), mid,
                    std::sqrt(p.radius * p.radius + p.height * p.height / 4) + 1e-6});
  }
  std::vector<Torus> rings;
  for (const auto& r : scene.board.rings) {
    const Vec3 a = r.axis.normalized();
    Vec3 u = a.unitOrthogonal();
    const Vec3 w = a.cross(u);
    Eigen::Matrix3d m;
    m.row(0) = u.transpose();
    m.row(1) = w.transpose();
    m.row(2) = a.transpose();
    rings.push_back({r.centre, m, r.major_radius, r.minor_radius, scene::colour_rgb(r.colour)});
  }
  std::vector<OrientedBox> boxes;
  if (scene.gripper)
    for (const auto& b : gripper_boxes(*scene.gripper)) boxes.push_back({b, b.half.norm() + 1e-6});
  for (const auto& b : scene.extras) boxes.push_back({b, b.half.norm() + 1e-6});

  std::vector<Rect> peg_rects, ring_rects, box_rects;
  for (const auto& p : pegs) peg_rects.push_back(screen_rect(cam, p.bs_centre, p.bs_radius));
  for (const auto& r : rings) ring_rects.push_back(screen_rect(cam, r.centre, r.major + r.minor));
  for (const auto& b : boxes) box_rects.push_back(screen_rect(cam, b.box.centre, b.bs_radius));
  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const Vec3 eye = cam.base_from_camera.translation();
  const double table = scene.board.table_height;
  const double focal = 0.5 * (cam.fx + cam.fy);
  const float nan = std::numeric_limits<float>::quiet_NaN();

  const bool roi = opt.roi_u1 > opt.roi_u0 && opt.roi_v1 > opt.roi_v0;
  const int su = std::max(1, opt.stride);
  const int u_begin = roi ? std::clamp(opt.roi_u0, 0, cam.width) : 0, u_end = roi ? std::clamp(opt.roi_u1, 0, cam.width) : cam.width;
  const int v_begin = roi ? std::clamp(opt.roi_v0, 0, cam.height) : 0, v_end = roi ? std::clamp(opt.roi_v1, 0, cam.height) : cam.height;
  for (int v = v_begin; v < v_end; ++v) {
    if (v % su != 0) continue;
    for (int u = u_begin; u < u_end; ++u) {
      if (u % su != 0) continue;
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      const Vec3 d_cam((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
      const double d_norm = d_cam.norm();
      const Vec3 d = rot * (d_cam / d_norm);
      Hit hit;
      if (d.z() < 0) {
        const double t = (table - eye.z()) / d.z();
        if (t > 0) {
          hit.t = t;
          hit.normal = Vec3::UnitZ();
          hit.rgb = kTableRgb;
        }
      }
      for (std::size_t k = 0; k < pegs.size(); ++k)
        if (peg_rects[k].contains(u, v)) pegs[k].intersect(eye, d, hit);
      for (std::size_t k = 0; k < rings.size(); ++k)
        if (ring_rects[k].contains(u, v)) rings[k].intersect(eye, d, hit);
      for (std::size_t k = 0; k < boxes.size(); ++k)
        if (box_rects[k].contains(u, v)) boxes[k].intersect(eye, d, hit);

      PixelRng rng(opt.seed, i);
      const double u_missing = rng.uniform();
      double n_depth, n_r, n_g, n_b;
      rng.normal_pair(n_depth, n_r);
      rng.normal_pair(n_g, n_b);
      const double n_rgb[3] = {n_r, n_g, n_b};
      if (hit.t < kInf) {
        const double shade = 0.35 + 0.65 * std::max(0.0, -hit.normal.dot(d));
        for (int k = 0; k < 3; ++k) {
          const double noise = opt.colour_noise * n_rgb[k];
          frame.rgb[3 * i + k] = to_byte(hit.rgb[k] * shade + noise);
        }
        double z = hit.t / d_norm;  // depth along the optical axis
        if (opt.depth_noise) z += z * z * opt.subpixel / (focal * opt.baseline) * n_depth;
        if (opt.quantise) z = std::round(z * 1000.0) / 1000.0;
        const bool missing = opt.no_depth || u_missing < opt.missing_fraction || z < opt.min_range;
        for (int k = 0; k < 3; ++k) frame.xyz[3 * i + k] = missing ? nan : static_cast<float>(d_cam[k] * z);
      }
    }
  }
  return frame;
}

}  // namespace surgauto::camera
