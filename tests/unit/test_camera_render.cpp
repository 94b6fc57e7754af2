// The simulated camera: reproducible bytes, points on the analytic surfaces, the noise model.
#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "surgauto/camera/colour_class.hpp"
#include "surgauto/camera/render.hpp"
#include "test_camera_layouts.hpp"

using namespace surgauto;
using namespace surgauto::camera;

namespace {

SimScene busy_scene() {
  SimScene sim;
  sim.board = scene::paper_board();
  GripperPose g;
  g.tcp = {0.55, 0.18, 0.06};
  g.yaw = 0.4;
  sim.gripper = g;
  Box b;
  b.centre = {0.35, -0.2, 0.02};
  b.half = {0.02, 0.03, 0.02};
  b.axes = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  sim.extras.push_back(b);
  return sim;
}

// Distance from p to the nearest surface of the scene (each primitive's own closed form).
double surface_distance(const SimScene& sim, const Eigen::Vector3d& p) {
  double d = std::abs(p.z() - sim.board.table_height);
  for (const auto& peg : sim.board.pegs) {
    const double rho = (p - peg.base).head<2>().norm();
    const double top = peg.base.z() + peg.height;
    if (p.z() <= top + 1e-5) d = std::min(d, std::abs(rho - peg.radius));
    if (rho <= peg.radius + 1e-5) d = std::min(d, std::abs(p.z() - top));
  }
  for (const auto& r : sim.board.rings) {
    const Eigen::Vector3d q = p - r.centre;
    const double h = q.dot(r.axis);
    const double rho = (q - h * r.axis).norm();
    d = std::min(d, std::abs(std::hypot(rho - r.major_radius, h) - r.minor_radius));
  }
  std::vector<Box> boxes = sim.extras;
  if (sim.gripper)
    for (const auto& b : gripper_boxes(*sim.gripper)) boxes.push_back(b);
  for (const auto& b : boxes) {
    const Eigen::Vector3d l = b.axes.transpose() * (p - b.centre);
    const Eigen::Vector3d out = (l.cwiseAbs() - b.half);
    if (out.maxCoeff() <= 1e-5) d = std::min(d, std::abs(out.maxCoeff()));  // on (or in) the box: nearest face
  }
  return d;
}

}  // namespace

TEST(CameraRender, SameSeedSameBytesOtherSeedOtherNoise) {
  const SimScene sim = busy_scene();
  RenderOptions opt;
  opt.seed = 9;
  const Frame a = render(sim, opt), b = render(sim, opt);
  ASSERT_EQ(a.xyz.size(), b.xyz.size());
  EXPECT_EQ(std::memcmp(a.xyz.data(), b.xyz.data(), a.xyz.size() * sizeof(float)), 0);
  EXPECT_EQ(a.rgb, b.rgb);
  opt.seed = 10;
  const Frame c = render(sim, opt);
  EXPECT_NE(std::memcmp(a.xyz.data(), c.xyz.data(), a.xyz.size() * sizeof(float)), 0);
  EXPECT_NE(a.rgb, c.rgb);
}

TEST(CameraRender, IdealPointsLieOnTheSurfacesAndReprojectToTheirPixel) {
  const SimScene sim = busy_scene();
  const Frame f = render(sim, RenderOptions::ideal());
  const auto& cam = f.camera;
  std::size_t n = 0;
  double worst = 0, worst_px = 0;
  for (int v = 0; v < cam.height; v += 3)
    for (int u = 0; u < cam.width; u += 3) {
      const std::size_t i = static_cast<std::size_t>(v) * cam.width + u;
      ASSERT_TRUE(f.has_depth(i)) << u << "," << v;  // the ideal camera sees the table everywhere
      const Eigen::Vector3d pc(f.xyz[3 * i], f.xyz[3 * i + 1], f.xyz[3 * i + 2]);
      const Eigen::Vector3d pb = cam.base_from_camera * pc;
      worst = std::max(worst, surface_distance(sim, pb));
      double pu, pv;
      ASSERT_TRUE(project(cam, pb, pu, pv));
      worst_px = std::max(worst_px, std::hypot(pu - u, pv - v));
      ++n;
    }
  EXPECT_GT(n, 30000u);
  EXPECT_LT(worst, 2e-6) << "a point off every surface (float storage: about 1e-7 m)";
  EXPECT_LT(worst_px, 1e-3);
}

TEST(CameraRender, ColoursWhereTheObjectsAre) {
  SimScene sim;
  sim.board = scene::paper_board();
  const Frame f = render(sim, RenderOptions{});
  ColourThresholds t;
  for (const auto& r : sim.board.rings) {
    double u, v;
    // The top of the tube on the side nearest the camera is the ring's colour...
    ASSERT_TRUE(project(f.camera, r.centre + Eigen::Vector3d(r.major_radius, 0, r.minor_radius), u, v));
    std::size_t i = static_cast<std::size_t>(std::lround(v)) * f.width() + std::lround(u);
    EXPECT_EQ(classify_colour(f.rgb[3 * i], f.rgb[3 * i + 1], f.rgb[3 * i + 2], t), static_cast<int>(r.colour));
    // ...and through the hole one sees the table.
    ASSERT_TRUE(project(f.camera, r.centre - Eigen::Vector3d(0, 0, r.minor_radius), u, v));
    i = static_cast<std::size_t>(std::lround(v)) * f.width() + std::lround(u);
    EXPECT_EQ(classify_colour(f.rgb[3 * i], f.rgb[3 * i + 1], f.rgb[3 * i + 2], t), -1);
  }
}

TEST(CameraRender, DepthNoiseQuantisationAndMissingPixels) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.rings.clear();
  sim.board.pegs.clear();
  const Frame ideal = render(sim, RenderOptions::ideal());
  RenderOptions opt;
  opt.seed = 5;
  const Frame noisy = render(sim, opt);
  const double focal = 0.5 * (noisy.camera.fx + noisy.camera.fy);  // the focal length f of the model
  double sum2 = 0;
  std::size_t n = 0, missing = 0, off_grid = 0;
  double near_07_sum2 = 0;  // squared errors of the pixels near 0.7 m, scaled to 0.7 m (sigma ~ z^2)
  std::size_t near_07 = 0;
  for (std::size_t i = 0; i < noisy.pixels(); ++i) {
    if (!noisy.has_depth(i)) {
      ++missing;
      continue;
    }
    const double z0 = ideal.xyz[3 * i + 2], z = noisy.xyz[3 * i + 2];
    // Whole millimetres, exactly the float of n / 1000.0 (as a division per pixel gives it).
    if (std::abs(z * 1000 - std::round(z * 1000)) > 1e-3 ||
        noisy.xyz[3 * i + 2] != static_cast<float>(std::round(z * 1000) / 1000.0))
      ++off_grid;
    // Expected variance: stereo noise plus uniform quantisation (1 mm^2 / 12).
    const double sigma = z0 * z0 * opt.subpixel / (focal * opt.baseline);
    sum2 += (z - z0) * (z - z0) / (sigma * sigma + 1e-6 / 12);
    ++n;
    if (std::abs(z0 - 0.7) < 0.05) {
      near_07_sum2 += (z - z0) * (z - z0) * std::pow(0.7 / z0, 4);
      ++near_07;
    }
  }
  const double frac = static_cast<double>(missing) / noisy.pixels();
  EXPECT_NEAR(frac, 0.01, 0.0015);
  EXPECT_EQ(off_grid, 0u) << "depth not in whole millimetres";
  EXPECT_NEAR(std::sqrt(sum2 / n), 1.0, 0.05) << "normalised depth error";
  // The noise measured in the frame, about 1.16 mm at 0.7 m as the D415 figures say (0.7^2 m^2 *
  // 0.08 px / (615 px * 0.055 m)): the quantisation's 1 mm^2 / 12 taken out of the pixels' variance.
  ASSERT_GT(near_07, 1000u) << "too few pixels near 0.7 m to measure the noise there";
  const double sigma_07 = std::sqrt(near_07_sum2 / static_cast<double>(near_07) - 1e-6 / 12);
  EXPECT_NEAR(sigma_07, 0.00116, 0.00006) << near_07 << " pixels";
}

TEST(CameraRender, MinimumRangeAndResolution) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.camera.width = 1280;
  sim.board.camera.height = 720;
  sim.board.camera.fx = sim.board.camera.fy = 922;
  sim.board.camera.cx = 640;
  sim.board.camera.cy = 360;
  Box near;  // a box 10 cm in front of the camera
  near.centre = sim.board.camera.base_from_camera * Eigen::Vector3d(0, 0, 0.1);
  near.half = {0.01, 0.01, 0.01};
  sim.extras.push_back(near);
  const Frame f = render(sim, RenderOptions::ideal());
  EXPECT_EQ(f.pixels(), 1280u * 720u);
  EXPECT_FALSE(f.has_depth(360 * 1280 + 640)) << "closer than the minimum range";
  EXPECT_TRUE(f.has_depth(10 * 1280 + 10));
}

TEST(CameraRender, BadCameraThrows) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.camera.fx = std::nan("");
  EXPECT_THROW(render(sim, RenderOptions{}), std::invalid_argument);
  sim.board.camera = scene::paper_board().camera;
  sim.board.camera.width = 0;
  EXPECT_THROW(render(sim, RenderOptions{}), std::invalid_argument);
}

// The colour noise is N(0, colour_noise^2) per channel, independent across channels: moments and
// two-sided tail fractions against the closed-form normal ones (erfc), out to the ziggurat's tail
// beyond 3.654 sigma. A table-only frame: about 0.7 million draws away from the byte limits.
TEST(CameraRender, ColourNoiseIsNormal) {
  SimScene sim;
  sim.board = scene::paper_board();
  sim.board.rings.clear();
  sim.board.pegs.clear();
  const Frame ideal = render(sim, RenderOptions::ideal());
  RenderOptions opt = RenderOptions::ideal();
  const double sigma = 20.0;
  opt.colour_noise = sigma;
  opt.seed = 77;
  const Frame noisy = render(sim, opt);
  // Both the noisy and the ideal byte are rounded, so the byte difference k is round(f + sigma n)
  // with f the ideal value's rounding offset (spread evenly over pixels): |k| > K exactly when
  // |f + sigma n| >= K + 0.5, a normal tail at (K + 0.5) / sigma to within 1e-5 relative.
  const int limits[] = {10, 20, 40, 60, 74};  // 0.525 .. 3.725 sigma
  double beyond[5] = {0, 0, 0, 0, 0};
  double n = 0, s1 = 0, s2 = 0, s4 = 0, s_rg = 0;
  for (std::size_t i = 0; i < noisy.pixels(); ++i) {
    double x[3];
    bool usable = true;
    for (int k = 0; k < 3; ++k) {
      const double mean = ideal.rgb[3 * i + k];
      usable = usable && mean - 5 * sigma > 0 && mean + 5 * sigma < 255;  // no clamping
      x[k] = (noisy.rgb[3 * i + k] - mean) / sigma;
    }
    if (!usable) continue;
    for (int k = 0; k < 3; ++k) {
      n += 1;
      s1 += x[k];
      s2 += x[k] * x[k];
      s4 += x[k] * x[k] * x[k] * x[k];
      for (int j = 0; j < 5; ++j) beyond[j] += std::abs(noisy.rgb[3 * i + k] - ideal.rgb[3 * i + k]) > limits[j];
    }
    s_rg += x[0] * x[1];
  }
  ASSERT_GT(n, 600000);
  EXPECT_NEAR(s1 / n, 0.0, 0.005);
  // Both bytes are rounded: variance 1 + 2 / (12 sigma^2).
  EXPECT_NEAR(s2 / n, 1.0 + 2.0 / (12 * sigma * sigma), 0.01);
  EXPECT_NEAR(s4 / n, 3.0, 0.06);
  EXPECT_NEAR(s_rg / (n / 3), 0.0, 0.01) << "red and green noise correlated";
  for (int j = 0; j < 5; ++j) {
    const double expected = std::erfc((limits[j] + 0.5) / sigma / std::sqrt(2.0));
    const double sd = std::sqrt(expected * (1 - expected) / n);
    EXPECT_NEAR(beyond[j] / n, expected, 5 * sd + 0.01 * expected) << "beyond " << limits[j] << " bytes";
  }
}

// A window or stride renders the same bits as the full frame at the pixels it covers and leaves
// the others without depth and black.
TEST(CameraRender, WindowAndStrideMatchTheFullFrame) {
  const SimScene sim = busy_scene();
  RenderOptions opt;
  opt.seed = 31;
  const Frame full = render(sim, opt);
  RenderOptions w = opt;
  w.roi_u0 = 201;
  w.roi_u1 = 330;
  w.roi_v0 = 99;
  w.roi_v1 = 260;
  w.stride = 3;
  const Frame part = render(sim, w);
  std::size_t inside = 0;
  for (int v = 0; v < full.height(); ++v)
    for (int u = 0; u < full.width(); ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * full.width() + u;
      const bool covered = u >= 201 && u < 330 && v >= 99 && v < 260 && u % 3 == 0 && v % 3 == 0;
      if (covered) {
        ++inside;
        ASSERT_EQ(std::memcmp(&full.xyz[3 * i], &part.xyz[3 * i], 3 * sizeof(float)), 0) << u << "," << v;
        ASSERT_EQ(std::memcmp(&full.rgb[3 * i], &part.rgb[3 * i], 3), 0) << u << "," << v;
      } else {
        ASSERT_FALSE(part.has_depth(i)) << u << "," << v;
        ASSERT_EQ(part.rgb[3 * i] + part.rgb[3 * i + 1] + part.rgb[3 * i + 2], 0) << u << "," << v;
      }
    }
  EXPECT_EQ(inside, 43u * 54u);
}

// render_into() a frame that holds an older render (another scene, seed and window): the pixels of
// the window and stride get the bits render() gives them, every other pixel is left as it was.
TEST(CameraRender, RenderIntoAReusedFrameWritesItsPixelsAndLeavesTheOthers) {
  const SimScene sim = busy_scene();
  SimScene other = busy_scene();
  other.gripper->tcp.x() -= 0.1;
  other.board.rings[1].centre.y() += 0.05;
  RenderOptions o;
  o.seed = 7;
  Frame reused = render(other, o);
  const Frame before = reused;
  RenderOptions w;
  w.seed = 31;
  w.time_ns = 123;
  w.roi_u0 = 201;
  w.roi_u1 = 330;
  w.roi_v0 = 99;
  w.roi_v1 = 260;
  w.stride = 2;
  render_into(sim, w, reused);
  const Frame fresh = render(sim, w);
  EXPECT_EQ(reused.time_ns, 123);
  for (std::size_t i = 0; i < fresh.pixels(); ++i) {
    const int u = static_cast<int>(i % fresh.width()), v = static_cast<int>(i / fresh.width());
    const bool covered = u >= 201 && u < 330 && v >= 99 && v < 260 && u % 2 == 0 && v % 2 == 0;
    const Frame& want = covered ? fresh : before;
    ASSERT_EQ(std::memcmp(&want.xyz[3 * i], &reused.xyz[3 * i], 3 * sizeof(float)), 0) << u << "," << v;
    ASSERT_EQ(std::memcmp(&want.rgb[3 * i], &reused.rgb[3 * i], 3), 0) << u << "," << v;
  }
  // Frame::clear puts a window's grid back to no depth and black.
  reused.clear(201, 99, 330, 260, 2);
  for (std::size_t i = 0; i < fresh.pixels(); ++i) {
    const int u = static_cast<int>(i % fresh.width()), v = static_cast<int>(i / fresh.width());
    if (!(u >= 201 && u < 330 && v >= 99 && v < 260 && u % 2 == 0 && v % 2 == 0)) continue;
    ASSERT_FALSE(reused.has_depth(i)) << u << "," << v;
    ASSERT_EQ(reused.rgb[3 * i] + reused.rgb[3 * i + 1] + reused.rgb[3 * i + 2], 0) << u << "," << v;
  }
}

// RenderCache: a sequence of frames rendered with the cache has the bits of the same frames
// rendered without it: the gripper and the ring it holds moving every frame, another ring moved
// once, a ring gone and back, stride-grid frames and windows at that stride taking turns on one
// cache, with and without noise, then another camera.
TEST(CameraRender, CacheGivesTheBitsOfRenderingAnew) {
  SimScene sim = busy_scene();
  RenderCache cache;
  Frame reused_grid, reused_window;
  int compared = 0;
  for (int k = 0; k < 14; ++k) {
    sim.gripper->tcp = Eigen::Vector3d(0.40 + 0.015 * k, 0.15 - 0.01 * k, 0.12);
    sim.board.rings[0].centre = held_ring_centre(*sim.gripper, sim.board.rings[0].major_radius, -1);
    if (k == 4) sim.board.rings[1].centre += Eigen::Vector3d(0.03, -0.02, 0);
    if (k == 6) sim.board.rings.pop_back();
    if (k == 8) sim.board.rings.push_back(busy_scene().board.rings.back());
    if (k == 11) sim.board.camera.look(Eigen::Vector3d(0.9, 0.2, 0.6), Eigen::Vector3d(0.5, 0.0, 0.0));
    RenderOptions o = k % 3 == 2 ? RenderOptions::ideal() : RenderOptions{};
    o.seed = 100 + k;
    o.stride = 2;
    const bool window = k % 2 == 1;
    if (window) {
      double pu = 0, pv = 0;
      ASSERT_TRUE(project(sim.board.camera, sim.gripper->tcp, pu, pv));
      o.roi_u0 = static_cast<int>(pu) - 90;
      o.roi_u1 = static_cast<int>(pu) + 91;
      o.roi_v0 = static_cast<int>(pv) - 60;
      o.roi_v1 = static_cast<int>(pv) + 121;
    }
    Frame& got = window ? reused_window : reused_grid;
    if (window) got = Frame{};  // (a window frame starts clean here: only the cache is under test)
    render_into(sim, o, got, &cache);
    const Frame want = render(sim, o);
    ASSERT_EQ(got.xyz.size(), want.xyz.size());
    ASSERT_EQ(std::memcmp(got.xyz.data(), want.xyz.data(), want.xyz.size() * sizeof(float)), 0) << "frame " << k;
    ASSERT_EQ(std::memcmp(got.rgb.data(), want.rgb.data(), want.rgb.size()), 0) << "frame " << k;
    ++compared;
  }
  EXPECT_EQ(compared, 14);
}
