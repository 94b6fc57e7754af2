#pragma once
// A small, portable, seeded random generator (SplitMix64) whose whole state is one integer, so
// it can be an explicit input of anything deterministic (same seed, same bits on every
// platform, unlike std:: distributions whose algorithms are implementation-defined).
// Real-time safe: no allocation, no throw.
#include <cmath>
#include <cstdint>

namespace surgauto::core {

class SplitMix64 {
 public:
  explicit constexpr SplitMix64(uint64_t seed = 0) noexcept : state_(seed) {}
  constexpr uint64_t state() const noexcept { return state_; }

  constexpr uint64_t next() noexcept {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1) with 53 random bits.
  constexpr double uniform() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  constexpr double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  /// Standard normal by Box-Muller (one value per call; the pair's second half is dropped so the
  /// state stays a single integer).
  double normal() noexcept {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sigma) noexcept { return mean + sigma * normal(); }

 private:
  uint64_t state_;
};

}  // namespace surgauto::core
