#pragma once
// Latency samples for the examples: storage reserved before the loop starts (record() never
// allocates: samples beyond the reserve are counted, not stored), summarised after it ends.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <vector>

namespace surgauto::examples {

inline int64_t monotonic_ns() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

class LatencySamples {
 public:
  explicit LatencySamples(std::size_t capacity) { ns_.reserve(capacity); }
  void record(int64_t ns) noexcept {
    if (ns_.size() < ns_.capacity()) ns_.push_back(static_cast<int32_t>(std::min<int64_t>(ns, INT32_MAX)));
    else ++dropped_;
  }
  std::size_t size() const noexcept { return ns_.size(); }

  struct Summary {
    std::size_t n = 0;
    double min = 0, median = 0, p99 = 0, p999 = 0, max = 0, mean = 0;  ///< microseconds
  };
  /// After the loop (sorts a copy: allocates).
  Summary summary() const {
    Summary s;
    if (ns_.empty()) return s;
    std::vector<int32_t> v = ns_;
    std::sort(v.begin(), v.end());
    auto at = [&](double q) {
      const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5));
      return v[i] / 1000.0;
    };
    double sum = 0;
    for (int32_t x : v) sum += x;
    s.n = v.size();
    s.min = v.front() / 1000.0;
    s.median = at(0.5);
    s.p99 = at(0.99);
    s.p999 = at(0.999);
    s.max = v.back() / 1000.0;
    s.mean = sum / static_cast<double>(v.size()) / 1000.0;
    return s;
  }
  void print(const char* name) const {
    const Summary s = summary();
    std::printf("  %-28s n %7zu  min %8.2f  median %8.2f  p99 %8.2f  p99.9 %8.2f  max %9.2f  us\n", name, s.n, s.min,
                s.median, s.p99, s.p999, s.max);
  }

 private:
  std::vector<int32_t> ns_;
  int64_t dropped_ = 0;
};

}  // namespace surgauto::examples
