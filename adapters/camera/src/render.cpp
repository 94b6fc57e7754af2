#include "surgauto/camera/render.hpp"

#include <algorithm>
#include <bit>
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

// Ray-sphere interval for a bounding sphere, with the ray origin (the eye, the same for every
// pixel) folded in once per frame; d is a unit vector.
struct BoundingSphere {
  Vec3 oc = Vec3::Zero();  // origin - centre
  double cc = 0;           // |oc|^2 - radius^2
  BoundingSphere() = default;
  BoundingSphere(const Vec3& o, const Vec3& c, double radius) : oc(o - c), cc(oc.squaredNorm() - radius * radius) {}
  bool interval(const Vec3& d, double& t0, double& t1) const {
    const double b = d.dot(oc);
    const double disc = b * b - cc;
    if (disc < 0) return false;
    const double s = std::sqrt(disc);
    t0 = -b - s;
    t1 = -b + s;
    return t1 > 0;
  }
};

struct Cylinder {  // vertical, capped at the top, standing on its base
  Vec3 base;
  double radius, height;
  std::array<unsigned char, 3> rgb;
  Vec3 bs_centre;
  double bs_radius;
  BoundingSphere bs{};

  void intersect(const Vec3& o, const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!bs.interval(d, t0, t1) || t0 >= hit.t) return;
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
  BoundingSphere bs{};
  Vec3 lo = Vec3::Zero();  // the eye in the torus frame

  double sdf(const Vec3& p) const {
    const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
    const double qx = rho - major;
    return std::sqrt(qx * qx + p.z() * p.z()) - minor;
  }

  void intersect(const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!bs.interval(d, t0, t1) || t0 >= hit.t) return;
    const Vec3 ld = local_from_base * d;
    // The tube lies in the slab |z| <= minor of the torus frame: clip the ray to it, so the sphere
    // tracing starts on the slab (on or outside the tube) instead of on the bounding sphere.
    if (std::abs(ld.z()) > 1e-12) {
      double s0 = (-minor - lo.z()) / ld.z(), s1 = (minor - lo.z()) / ld.z();
      if (s0 > s1) std::swap(s0, s1);
      t0 = std::max(t0, s0);
      t1 = std::min(t1, s1);
    } else if (std::abs(lo.z()) > minor) {
      return;
    }
    t0 = std::max(t0, 0.0);
    t1 = std::min(t1, hit.t);
    if (t0 > t1) return;
    // The tube also lies in the shell (major - minor) <= rho <= (major + minor) around the axis;
    // rho^2 is quadratic in t, so the part of [t0, t1] in the shell is at most two segments.
    // Sphere trace only there (the hole and the outside hold no surface).
    const double qa = ld.x() * ld.x() + ld.y() * ld.y();
    const double qb = 2 * (lo.x() * ld.x() + lo.y() * ld.y());
    const double qc = lo.x() * lo.x() + lo.y() * lo.y();
    const double outer = major + minor, inner = major - minor;
    std::array<double, 4> seg{t0, t1, kInf, -kInf};  // [seg[0], seg[1]] then [seg[2], seg[3]]
    if (qa < 1e-14) {  // along the axis: rho is constant
      if (qc > outer * outer || (inner > 0 && qc < inner * inner)) return;
    } else {
      const double disc_o = qb * qb - 4 * qa * (qc - outer * outer);
      if (disc_o < 0) return;
      const double so = std::sqrt(disc_o);
      seg[0] = std::max(seg[0], (-qb - so) / (2 * qa));
      seg[1] = std::min(seg[1], (-qb + so) / (2 * qa));
      if (seg[0] > seg[1]) return;
      const double disc_i = inner > 0 ? qb * qb - 4 * qa * (qc - inner * inner) : -1.0;
      if (disc_i > 0) {
        const double si = std::sqrt(disc_i);
        const double h0 = (-qb - si) / (2 * qa), h1 = (-qb + si) / (2 * qa);  // inside the hole
        seg[2] = std::max(seg[0], h1);
        seg[3] = seg[1];
        seg[1] = std::min(seg[1], h0);
      }
    }
    // Sphere tracing in the torus frame: the signed distance never overshoots the surface.
    int steps = 0;
    for (int s = 0; s < 4; s += 2) {
      double t = seg[s];
      const double t_end = seg[s + 1];
      for (; steps < 400 && t <= t_end; ++steps) {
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
  }
};

struct OrientedBox {
  Box box;
  double bs_radius;
  BoundingSphere bs{};
  Vec3 lo = Vec3::Zero();  // the eye in the box frame

  void intersect(const Vec3& d, Hit& hit) const {
    double t0, t1;
    if (!bs.interval(d, t0, t1) || t0 >= hit.t) return;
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

// Pixel rectangle that holds the image of an oriented box (centre, unit axes as columns, half
// extents): the projected corners, as screen_rect; the whole image when a corner is near or
// behind the camera. Tighter than the bounding sphere's rectangle for flat or long objects.
Rect box_screen_rect(const scene::CameraModel& cam, const Vec3& c, const Eigen::Matrix3d& axes, const Vec3& half) {
  Rect r{cam.width, -1, cam.height, -1};
  const Eigen::Isometry3d cam_from_base = cam.base_from_camera.inverse();
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner = c + axes * Vec3(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(),
                                        k & 4 ? half.z() : -half.z());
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

Rect intersection(const Rect& a, const Rect& b) {
  return Rect{std::max(a.u0, b.u0), std::min(a.u1, b.u1), std::max(a.v0, b.v0), std::min(a.v1, b.v1)};
}

unsigned char to_byte(double v) {
  return static_cast<unsigned char>(std::clamp(v, 0.0, 255.0) + 0.5);  // round half up
}

// std::round for the depth in millimetres without the library call. For 1 <= x < 2^52, x + 0.5 is
// exact, or (at a binade change, x >= 2^k - 0.5 with 2^k an integer) rounds where x is past the
// half already; truncating it then gives round half away from zero, as std::round does. (Below 1
// it is not so: 0.5 - 2^-54 + 0.5 rounds to 1.)
double round_positive(double x) {
  if (x >= 1.0 && x < 0x1.0p52) return static_cast<double>(static_cast<int64_t>(x + 0.5));
  return std::round(x);
}

// Standard normals by the ziggurat method (Marsaglia, Tsang 2000, 256 layers; exact distribution,
// no rejection bias): one 64-bit draw gives the layer (8 bits), the sign (1 bit) and a 53-bit
// uniform; about 99 % of draws are accepted by one multiply and compare, the rest go to the wedge
// or tail test with further draws from a generator seeded by the first draw.
class Ziggurat {
 public:
  static constexpr int kLayers = 256;
  static constexpr double kR = 3.6541528853610088;      // start of the tail
  static constexpr double kV = 4.92867323399e-3;        // area of each layer (unnormalised density)

  static const Ziggurat& get() {
    static const Ziggurat z;
    return z;
  }

  [[gnu::always_inline]] double normal(uint64_t r) const noexcept {
    const int layer = static_cast<int>(r & 0xff);
    const double x = static_cast<double>(r >> 11) * 0x1.0p-53 * x_[layer];
    // The sign from bit 8 without a branch (it would be mispredicted half of the time).
    if (x < x_[layer + 1]) return std::bit_cast<double>(std::bit_cast<uint64_t>(x) | (r & 0x100) << 55);
    return slow(r);
  }

  const std::array<double, kLayers + 1>& x() const noexcept { return x_; }
  const std::array<double, kLayers + 1>& f() const noexcept { return f_; }

 private:
  Ziggurat() {
    x_[0] = kV / std::exp(-0.5 * kR * kR);
    x_[1] = kR;
    for (int i = 1; i < kLayers - 1; ++i)
      x_[i + 1] = std::sqrt(-2.0 * std::log(kV / x_[i] + std::exp(-0.5 * x_[i] * x_[i])));
    x_[kLayers] = 0.0;
    for (int i = 0; i <= kLayers; ++i) f_[i] = std::exp(-0.5 * x_[i] * x_[i]);
  }

  [[gnu::noinline]] double slow(uint64_t r) const noexcept {
    PixelRng more(r, 0x5EEDull);
    for (;;) {
      const int layer = static_cast<int>(r & 0xff);
      const bool negative = (r & 0x100) != 0;
      const double x = static_cast<double>(r >> 11) * 0x1.0p-53 * x_[layer];
      if (x < x_[layer + 1]) return negative ? -x : x;
      if (layer == 0) {  // the tail beyond kR (Marsaglia 1964)
        double a, b;
        do {
          a = -std::log(1.0 - more.uniform()) / kR;
          b = -std::log(1.0 - more.uniform());
        } while (b + b < a * a);
        return negative ? -(kR + a) : kR + a;
      }
      // The wedge between the layer's rectangle and the curve.
      const double y = f_[layer] + more.uniform() * (f_[layer + 1] - f_[layer]);
      if (y < std::exp(-0.5 * x * x)) return negative ? -x : x;
      r = more.next();
    }
  }

  std::array<double, kLayers + 1> x_{}, f_{};
};

// A ring as the renderer traces it: its frame (rows u, w, axis) and its screen rectangle.
Torus torus_of(const scene::Ring& r) {
  const Vec3 a = r.axis.normalized();
  Vec3 u = a.unitOrthogonal();
  const Vec3 w = a.cross(u);
  Eigen::Matrix3d m;
  m.row(0) = u.transpose();
  m.row(1) = w.transpose();
  m.row(2) = a.transpose();
  return {r.centre, m, r.major_radius, r.minor_radius, scene::colour_rgb(r.colour)};
}
Rect torus_rect(const scene::CameraModel& cam, const Torus& r) {
  return intersection(screen_rect(cam, r.centre, r.major + r.minor),
                      box_screen_rect(cam, r.centre, r.local_from_base.transpose(),
                                      Vec3(r.major + r.minor + 1e-6, r.major + r.minor + 1e-6, r.minor + 1e-6)));
}

bool same_camera(const scene::CameraModel& a, const scene::CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx && a.cy == b.cy &&
         a.base_from_camera.matrix() == b.base_from_camera.matrix();
}
bool same_peg(const scene::Peg& a, const scene::Peg& b) {
  return a.colour == b.colour && a.base == b.base && a.radius == b.radius && a.height == b.height;
}
bool same_ring(const scene::Ring& a, const scene::Ring& b) {
  return a.colour == b.colour && a.centre == b.centre && a.axis == b.axis && a.major_radius == b.major_radius &&
         a.minor_radius == b.minor_radius;
}

}  // namespace

Frame render(const SimScene& scene, const RenderOptions& opt) {
  Frame frame;
  render_into(scene, opt, frame, nullptr);
  return frame;
}

void render_into(const SimScene& scene, const RenderOptions& opt, Frame& frame) { render_into(scene, opt, frame, nullptr); }

void render_into(const SimScene& scene, const RenderOptions& opt, Frame& frame, RenderCache* cache) {
  const auto& cam = scene.board.camera;
  validate_camera(cam);
  const std::size_t n_pixels = static_cast<std::size_t>(cam.width) * static_cast<std::size_t>(cam.height);
  if (frame.xyz.size() != 3 * n_pixels || frame.rgb.size() != 3 * n_pixels || frame.width() != cam.width) {
    frame.resize(cam.width, cam.height);
  }
  frame.camera = cam;
  frame.time_ns = opt.time_ns;
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

  std::vector<Cylinder> pegs;
  for (const auto& p : scene.board.pegs) {
    const Vec3 mid = p.base + Vec3(0, 0, p.height / 2);
    pegs.push_back({p.base, p.radius, p.height, scene::colour_rgb(p.colour), mid,
                    std::sqrt(p.radius * p.radius + p.height * p.height / 4) + 1e-6});
  }
  std::vector<Torus> rings;
  for (const auto& r : scene.board.rings) rings.push_back(torus_of(r));
  std::vector<OrientedBox> boxes;
  if (scene.gripper)
    for (const auto& b : gripper_boxes(*scene.gripper)) boxes.push_back({b, b.half.norm() + 1e-6});
  for (const auto& b : scene.extras) boxes.push_back({b, b.half.norm() + 1e-6});

  const Vec3 eye = cam.base_from_camera.translation();
  for (auto& p : pegs) p.bs = BoundingSphere(eye, p.bs_centre, p.bs_radius);
  for (auto& r : rings) {
    r.bs = BoundingSphere(eye, r.centre, r.major + r.minor);
    r.lo = r.local_from_base * (eye - r.centre);
  }
  for (auto& b : boxes) {
    b.bs = BoundingSphere(eye, b.box.centre, b.bs_radius);
    b.lo = b.box.axes.transpose() * (eye - b.box.centre);
  }
  std::vector<Rect> peg_rects, ring_rects, box_rects;
  // Each object's rectangle: its bounding sphere's and its bounding box's, whichever is tighter
  // on each side (both hold the whole image of the object).
  for (const auto& p : pegs)
    peg_rects.push_back(intersection(
        screen_rect(cam, p.bs_centre, p.bs_radius),
        box_screen_rect(cam, p.bs_centre, Eigen::Matrix3d::Identity(),
                        Vec3(p.radius + 1e-6, p.radius + 1e-6, p.height / 2 + 1e-6))));
  for (const auto& r : rings) ring_rects.push_back(torus_rect(cam, r));
  for (const auto& b : boxes)
    box_rects.push_back(intersection(screen_rect(cam, b.box.centre, b.bs_radius),
                                     box_screen_rect(cam, b.box.centre, b.box.axes, b.box.half + Vec3::Constant(1e-6))));
  const int su = std::max(1, opt.stride);
  // The cache: start over when what it was made for changed; forget the pixels of the rings that
  // moved, appeared or went (their old and new rectangles).
  if (cache) {
    RenderCache& k = *cache;
    const bool same = k.primed_ && k.stride_ == su && same_camera(k.camera_, cam) &&
                      k.table_height_ == scene.board.table_height && k.pegs_.size() == scene.board.pegs.size() &&
                      std::equal(k.pegs_.begin(), k.pegs_.end(), scene.board.pegs.begin(), same_peg);
    const int grid_w = (cam.width + su - 1) / su, grid_h = (cam.height + su - 1) / su;
    if (!same) {
      k.primed_ = true;
      k.stride_ = su;
      k.grid_w_ = grid_w;
      k.camera_ = cam;
      k.table_height_ = scene.board.table_height;
      k.pegs_ = scene.board.pegs;
      k.state_.assign(static_cast<std::size_t>(grid_w) * grid_h, 0);
      k.z_.resize(k.state_.size());
      k.shade_.resize(k.state_.size());
      k.rgb_.resize(k.state_.size());
    } else {
      auto forget = [&](const Rect& r) {
        const int g_u0 = std::max(0, (r.u0 + su - 1) / su), g_u1 = std::min(grid_w - 1, r.u1 / su);
        const int g_v0 = std::max(0, (r.v0 + su - 1) / su), g_v1 = std::min(grid_h - 1, r.v1 / su);
        for (int gv = g_v0; gv <= g_v1; ++gv)
          for (int gu = g_u0; gu <= g_u1; ++gu) k.state_[static_cast<std::size_t>(gv) * grid_w + gu] = 0;
      };
      const std::size_t n = std::max(k.rings_.size(), scene.board.rings.size());
      for (std::size_t j = 0; j < n; ++j) {
        const bool had = j < k.rings_.size(), has = j < scene.board.rings.size();
        if (had && has && same_ring(k.rings_[j], scene.board.rings[j])) continue;
        if (had) forget(torus_rect(cam, torus_of(k.rings_[j])));
        if (has) forget(ring_rects[j]);
      }
    }
    k.rings_ = scene.board.rings;
  }
  uint8_t* const cache_state = cache ? cache->state_.data() : nullptr;
  double* const cache_z = cache ? cache->z_.data() : nullptr;
  double* const cache_shade = cache ? cache->shade_.data() : nullptr;
  std::array<uint8_t, 3>* const cache_rgb = cache ? cache->rgb_.data() : nullptr;
  const std::size_t cache_w = cache ? static_cast<std::size_t>(cache->grid_w_) : 0;

  const Eigen::Matrix3d rot = cam.base_from_camera.linear();
  const double table = scene.board.table_height;
  const double focal = 0.5 * (cam.fx + cam.fy);
  const double depth_sigma_per_z2 = opt.subpixel / (focal * opt.baseline);
  const Ziggurat& zig = Ziggurat::get();
  // Options and outputs in locals: the byte stores into the image may alias anything, which would
  // make the compiler reload every option per pixel.
  const double colour_noise = opt.colour_noise, missing_fraction = opt.missing_fraction;
  const double min_range = opt.min_range;
  const bool no_depth = opt.no_depth, depth_noise = opt.depth_noise, quantise = opt.quantise;
  uint8_t* const rgb_out = frame.rgb.data();
  float* const xyz_out = frame.xyz.data();

  const bool roi = opt.roi_u1 > opt.roi_u0 && opt.roi_v1 > opt.roi_v0;
  const auto first_on_grid = [su](int b) { return (b + su - 1) / su * su; };  // b >= 0
  const int u_begin = first_on_grid(roi ? std::clamp(opt.roi_u0, 0, cam.width) : 0);
  const int u_end = roi ? std::clamp(opt.roi_u1, 0, cam.width) : cam.width;
  const int v_begin = first_on_grid(roi ? std::clamp(opt.roi_v0, 0, cam.height) : 0);
  const int v_end = roi ? std::clamp(opt.roi_v1, 0, cam.height) : cam.height;

  // Ray directions: d_cam = (a_u, b_v, 1) and rot * d_cam = a_u rot.col(0) + (b_v rot.col(1) +
  // rot.col(2)); the column and row parts are made once per frame.
  const std::size_t n_cols = u_end > u_begin ? static_cast<std::size_t>(u_end - u_begin) : 0;
  std::vector<double> col_a(n_cols);
  std::vector<Vec3> col_dir(n_cols);
  for (int u = u_begin; u < u_end; u += su) {
    const std::size_t c = static_cast<std::size_t>(u - u_begin);
    col_a[c] = (u - cam.cx) / cam.fx;
    col_dir[c] = col_a[c] * rot.col(0);
  }
  // The pixel streams: draw s of pixel i is splitmix64's output number 8 i + s from a start given
  // by the seed, so every pixel has its own independent draws whatever the visiting order.
  constexpr uint64_t kGolden = 0x9E3779B97F4A7C15ull;
  const uint64_t stream_start = PixelRng::mix(opt.seed ^ 0xC0FFEE5EEDull);
  enum Draw : uint64_t { kMissingDraw = 0, kDepthDraw = 1, kColourDraw = 2 };  // colour: 2, 3, 4

  std::vector<const Cylinder*> row_pegs;
  std::vector<const Torus*> row_rings;
  std::vector<const OrientedBox*> row_boxes;
  std::vector<const Rect*> row_peg_rects, row_ring_rects, row_box_rects;
  for (int v = v_begin; v < v_end; v += su) {
    const double b = (v - cam.cy) / cam.fy;
    const double b2_1 = b * b + 1.0;
    const Vec3 row_dir = b * rot.col(1) + rot.col(2);
    // The primitives whose screen rectangle meets this row.
    row_pegs.clear();
    row_rings.clear();
    row_boxes.clear();
    row_peg_rects.clear();
    row_ring_rects.clear();
    row_box_rects.clear();
    for (std::size_t k = 0; k < pegs.size(); ++k)
      if (v >= peg_rects[k].v0 && v <= peg_rects[k].v1) row_pegs.push_back(&pegs[k]), row_peg_rects.push_back(&peg_rects[k]);
    for (std::size_t k = 0; k < rings.size(); ++k)
      if (v >= ring_rects[k].v0 && v <= ring_rects[k].v1) row_rings.push_back(&rings[k]), row_ring_rects.push_back(&ring_rects[k]);
    for (std::size_t k = 0; k < boxes.size(); ++k)
      if (v >= box_rects[k].v0 && v <= box_rects[k].v1) row_boxes.push_back(&boxes[k]), row_box_rects.push_back(&box_rects[k]);

    const std::size_t cache_row = cache ? static_cast<std::size_t>(v / su) * cache_w : 0;
    for (int u = u_begin; u < u_end; u += su) {
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      const std::size_t c = static_cast<std::size_t>(u - u_begin);
      const double a = col_a[c];
      // The noise-free geometry: whether the ray hits, depth along the optical axis, shade, paint.
      bool moving = false;  // the gripper or an extra object may be here: not from the cache
      for (std::size_t k = 0; k < row_boxes.size(); ++k) moving = moving || (u >= row_box_rects[k]->u0 && u <= row_box_rects[k]->u1);
      const std::size_t gi = cache_row + static_cast<std::size_t>(u / su);
      bool hits;
      double z_hit, shade;
      std::array<unsigned char, 3> paint;
      if (cache && !moving && cache_state[gi] != 0) {
        hits = cache_state[gi] == 2;
        z_hit = cache_z[gi];
        shade = cache_shade[gi];
        paint = cache_rgb[gi];
      } else {
        const double d_norm = std::sqrt(a * a + b2_1);
        const Vec3 d = (col_dir[c] + row_dir) * (1.0 / d_norm);
        Hit hit;
        if (d.z() < 0) {
          const double t = (table - eye.z()) / d.z();
          if (t > 0) {
            hit.t = t;
            hit.normal = Vec3::UnitZ();
            hit.rgb = kTableRgb;
          }
        }
        for (std::size_t k = 0; k < row_pegs.size(); ++k)
          if (u >= row_peg_rects[k]->u0 && u <= row_peg_rects[k]->u1) row_pegs[k]->intersect(eye, d, hit);
        for (std::size_t k = 0; k < row_rings.size(); ++k)
          if (u >= row_ring_rects[k]->u0 && u <= row_ring_rects[k]->u1) row_rings[k]->intersect(d, hit);
        if (moving)
          for (std::size_t k = 0; k < row_boxes.size(); ++k)
            if (u >= row_box_rects[k]->u0 && u <= row_box_rects[k]->u1) row_boxes[k]->intersect(d, hit);
        hits = hit.t < kInf;
        z_hit = hits ? hit.t / d_norm : 0.0;
        shade = hits ? 0.35 + 0.65 * std::max(0.0, -hit.normal.dot(d)) : 0.0;
        paint = hit.rgb;
        if (cache && !moving) {
          cache_state[gi] = hits ? 2 : 1;
          cache_z[gi] = z_hit;
          cache_shade[gi] = shade;
          cache_rgb[gi] = paint;
        }
      }
      float* q = xyz_out + 3 * i;
      uint8_t* c_out = rgb_out + 3 * i;
      q[0] = q[1] = q[2] = kNaN;  // until depth is known (the frame may hold an older render)
      if (!hits) {  // nothing hit: no depth, black, no draws needed
        c_out[0] = c_out[1] = c_out[2] = 0;
        continue;
      }

      const uint64_t pixel_stream = stream_start + 8 * static_cast<uint64_t>(i) * kGolden;
      const auto draw = [pixel_stream](uint64_t s) { return PixelRng::mix(pixel_stream + s * kGolden); };
      for (int k = 0; k < 3; ++k) {
        const double noise = colour_noise != 0.0 ? colour_noise * zig.normal(draw(kColourDraw + k)) : 0.0;
        c_out[k] = to_byte(paint[k] * shade + noise);
      }
      if (no_depth) continue;
      if (missing_fraction > 0.0 && static_cast<double>(draw(kMissingDraw) >> 11) * 0x1.0p-53 < missing_fraction)
        continue;
      double z = z_hit;  // depth along the optical axis
      if (depth_noise) z += z * z * depth_sigma_per_z2 * zig.normal(draw(kDepthDraw));
      if (quantise) z = round_positive(z * 1000.0) / 1000.0;
      if (z < min_range) continue;
      q[0] = static_cast<float>(a * z);
      q[1] = static_cast<float>(b * z);
      q[2] = static_cast<float>(z);
    }
  }
}

}  // namespace surgauto::camera
