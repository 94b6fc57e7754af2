#pragma once
// One RGB-D frame as a camera gives it: an organised point cloud in the camera frame and a colour
// image aligned with it pixel for pixel, the camera model (intrinsics and the pose of the camera
// in the robot base frame), and the frame time. Simulated and recorded frames look the same.
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "surgauto/scene/board.hpp"

namespace surgauto::camera {

struct Frame {
  scene::CameraModel camera;  ///< width, height, fx, fy, cx, cy, base_from_camera
  int64_t time_ns = 0;        ///< frame time, nanoseconds (the controller's clock)
  /// Organised cloud, row-major, 3 floats per pixel (x right, y down, z forward, metres, camera
  /// frame). A pixel without depth holds NaN in all three.
  std::vector<float> xyz;
  /// Colour image, row-major, 3 bytes per pixel in R, G, B order.
  std::vector<uint8_t> rgb;

  int width() const noexcept { return camera.width; }
  int height() const noexcept { return camera.height; }
  std::size_t pixels() const noexcept {
    return static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  }
  bool has_depth(std::size_t i) const noexcept { return std::isfinite(xyz[3 * i + 2]); }
  /// Allocates width*height pixels, all without depth and black.
  void resize(int w, int h) {
    camera.width = w;
    camera.height = h;
    xyz.assign(3 * pixels(), std::numeric_limits<float>::quiet_NaN());
    rgb.assign(3 * pixels(), 0);
  }
  /// Sets the pixels of [u0, u1) x [v0, v1) (clamped to the image) whose u and v are multiples of
  /// stride to no depth and black, as resize() leaves them.
  void clear(int u0, int v0, int u1, int v1, int stride = 1) noexcept {
    stride = stride < 1 ? 1 : stride;
    const auto first = [stride](int b) { return (b + stride - 1) / stride * stride; };
    u0 = first(u0 < 0 ? 0 : u0);
    v0 = first(v0 < 0 ? 0 : v0);
    u1 = u1 > camera.width ? camera.width : u1;
    v1 = v1 > camera.height ? camera.height : v1;
    constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
    for (int v = v0; v < v1; v += stride)
      for (int u = u0; u < u1; u += stride) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(camera.width) + static_cast<std::size_t>(u);
        xyz[3 * i] = xyz[3 * i + 1] = xyz[3 * i + 2] = kNaN;
        rgb[3 * i] = rgb[3 * i + 1] = rgb[3 * i + 2] = 0;
      }
  }
};

/// Projects a point given in the base frame into the image (pixel centres at integer
/// coordinates, OpenCV convention). Returns false when the point is behind the camera.
bool project(const scene::CameraModel& camera, const Eigen::Vector3d& p_base, double& u, double& v);

}  // namespace surgauto::camera
