#pragma once
// Counter-based generator for the renderer: the stream of pixel i of a frame is a pure function of
// (seed, i), so frames are bit-reproducible whatever the order pixels are visited in.
// splitmix64 (Steele, Lea, Flood 2014) for mixing; Box-Muller / Marsaglia polar for normals.
#include <cmath>
#include <cstdint>

namespace surgauto::camera {

class PixelRng {
 public:
  PixelRng(uint64_t seed, uint64_t counter) noexcept
      : state_(mix(seed ^ mix(counter + 0x9E3779B97F4A7C15ull))) {}
  uint64_t next() noexcept {
    state_ += 0x9E3779B97F4A7C15ull;
    return mix(state_);
  }
  /// Uniform in [0, 1).
  double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Two independent standard normals (Marsaglia's polar method: no trigonometry).
  void normal_pair(double& a, double& b) noexcept {
    double x, y, s;
    do {
      x = 2.0 * uniform() - 1.0;
      y = 2.0 * uniform() - 1.0;
      s = x * x + y * y;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * std::log(s) / s);
    a = x * f;
    b = y * f;
  }
  /// Standard normal.
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  static uint64_t mix(uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  uint64_t state_;
};

}  // namespace surgauto::camera
