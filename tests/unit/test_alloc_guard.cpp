// The allocation guard itself (tests/support/alloc_guard.hpp): each hooked allocator counts once
// per call, on any thread, and only while a guard is alive. Every allocator is called through a
// volatile pointer so the compiler cannot elide the call (clang removes malloc/free pairs).
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <thread>

#include "alloc_guard.hpp"

namespace {

using surgauto::testing::AllocGuard;

template <typename F>
F* opaque(F* f) {
  F* volatile p = f;
  return p;
}

#define SKIP_UNLESS_COUNTING() \
  if (!AllocGuard::active()) GTEST_SKIP() << "allocation counting is off under sanitizers"

TEST(AllocGuard, CountsNothingWhenNothingAllocates) {
  SKIP_UNLESS_COUNTING();
  void* p = opaque(&std::malloc)(64);  // before the guard: not counted
  AllocGuard guard;
  EXPECT_EQ(guard.allocations(), 0);
  std::free(p);  // free is not an allocation
  EXPECT_EQ(guard.allocations(), 0);
}

TEST(AllocGuard, EachHookedAllocatorCountsOne) {
  SKIP_UNLESS_COUNTING();
  struct Case {
    const char* name;
    void* (*call)();
  };
  const Case cases[] = {
      {"malloc", [] { return opaque(&std::malloc)(32); }},
      {"calloc", [] { return opaque(&std::calloc)(4, 8); }},
      {"realloc", [] { return opaque(&std::realloc)(nullptr, 32); }},
      {"reallocarray", [] { return opaque(&reallocarray)(nullptr, 4, 8); }},
      {"memalign", [] { return opaque(&memalign)(64, 32); }},
      {"aligned_alloc", [] { return opaque(&std::aligned_alloc)(64, 64); }},
      {"posix_memalign",
       [] {
         void* p = nullptr;
         return opaque(&posix_memalign)(&p, 64, 32) == 0 ? p : nullptr;
       }},
      {"valloc", [] { return opaque(&valloc)(32); }},
      {"pvalloc", [] { return opaque(&pvalloc)(32); }},
      {"operator new", [] { return static_cast<void*>(new int(1)); }},
  };
  for (const Case& c : cases) {
    void* p = nullptr;
    int64_t n = 0;
    {
      AllocGuard guard;
      p = c.call();
      n = guard.allocations();
    }
    EXPECT_NE(p, nullptr) << c.name;
    EXPECT_EQ(n, 1) << c.name;
    std::free(p);
  }
}

TEST(AllocGuard, ReallocarrayThatWouldOverflowCountsAndFails) {
  SKIP_UNLESS_COUNTING();
  AllocGuard guard;
  void* p = opaque(&reallocarray)(nullptr, SIZE_MAX / 2, 4);
  EXPECT_EQ(p, nullptr);
  EXPECT_EQ(guard.allocations(), 1);
}

TEST(AllocGuard, AllocationsOnAnotherThreadCount) {
  SKIP_UNLESS_COUNTING();
  constexpr int kAllocations = 5;
  std::atomic<int> stage{0};  // 0: wait, 1: allocate, 2: done
  void* blocks[kAllocations] = {};
  std::thread worker([&] {  // started before the guard: its own set-up is not counted
    while (stage.load() != 1) std::this_thread::yield();
    for (void*& b : blocks) b = opaque(&std::malloc)(128);
    stage.store(2);
  });
  int64_t n = 0;
  {
    AllocGuard guard;
    stage.store(1);
    while (stage.load() != 2) std::this_thread::yield();
    n = guard.allocations();
  }
  worker.join();
  for (void* b : blocks) std::free(b);
  EXPECT_EQ(n, kAllocations);
}

TEST(AllocGuard, NestedGuardsEachCountFromTheirOwnStart) {
  SKIP_UNLESS_COUNTING();
  AllocGuard outer;
  std::free(opaque(&std::malloc)(8));
  AllocGuard inner;
  std::free(opaque(&std::malloc)(8));
  EXPECT_EQ(inner.allocations(), 1);
  EXPECT_EQ(outer.allocations(), 2);
}

}  // namespace
