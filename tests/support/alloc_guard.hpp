#pragma once
// A scoped heap-allocation counter for tests (after Drake's LimitMalloc). The test binary's
// malloc, calloc, realloc, reallocarray, memalign, aligned_alloc, posix_memalign, valloc, pvalloc
// and free (and so operator new/delete) are replaced by thin wrappers that count every call made
// on any thread while at least one guard is alive:
//
//   surgauto::testing::AllocGuard guard;
//   for (...) rollout.step();
//   EXPECT_EQ(guard.allocations(), 0);
//
// Under sanitizers the replacement is compiled out (the sanitizer owns malloc) and
// AllocGuard::active() is false: tests should GTEST_SKIP() then.
#include <cstdint>

namespace surgauto::testing {

class AllocGuard {
 public:
  AllocGuard() noexcept;
  ~AllocGuard();
  AllocGuard(const AllocGuard&) = delete;
  AllocGuard& operator=(const AllocGuard&) = delete;

  /// Heap allocations by any thread of the process since construction.
  int64_t allocations() const noexcept;
  /// Whether counting works in this build (false under sanitizers).
  static bool active() noexcept;

 private:
  int64_t start_;
};

}  // namespace surgauto::testing
