#include "alloc_guard.hpp"

#include <atomic>
#include <cstddef>

#ifndef SURGAUTO_SANITIZED
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);
void* __libc_memalign(size_t alignment, size_t size);
void* __libc_valloc(size_t size);
void* __libc_pvalloc(size_t size);
}

namespace {
// Process-wide: an allocation on any thread counts while any guard is alive. Plain atomics
// (lock-free, no allocation of their own), so they are safe to touch from inside malloc.
std::atomic<int64_t> g_allocations{0};
std::atomic<int> g_guards{0};
static_assert(std::atomic<int64_t>::is_always_lock_free && std::atomic<int>::is_always_lock_free);
inline void count() noexcept {
  if (g_guards.load(std::memory_order_relaxed) > 0) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(size_t n, size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t size) {
  count();
  return __libc_realloc(p, size);
}
void* reallocarray(void* p, size_t n, size_t size) {
  count();
  size_t bytes = 0;
  if (__builtin_mul_overflow(n, size, &bytes)) return nullptr;  // glibc sets ENOMEM; callers see null
  return __libc_realloc(p, bytes);
}
void free(void* p) { __libc_free(p); }
void* memalign(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  count();
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr) return 12;  // ENOMEM
  *out = p;
  return 0;
}
void* valloc(size_t size) {
  count();
  return __libc_valloc(size);
}
void* pvalloc(size_t size) {
  count();
  return __libc_pvalloc(size);
}
}

namespace surgauto::testing {
AllocGuard::AllocGuard() noexcept {
  g_guards.fetch_add(1, std::memory_order_seq_cst);
  start_ = g_allocations.load(std::memory_order_seq_cst);
}
AllocGuard::~AllocGuard() { g_guards.fetch_sub(1, std::memory_order_seq_cst); }
int64_t AllocGuard::allocations() const noexcept { return g_allocations.load(std::memory_order_seq_cst) - start_; }
bool AllocGuard::active() noexcept { return true; }
}  // namespace surgauto::testing

#else  // sanitized build: the sanitizer owns malloc; the guard counts nothing.
namespace surgauto::testing {
AllocGuard::AllocGuard() noexcept : start_(0) {}
AllocGuard::~AllocGuard() = default;
int64_t AllocGuard::allocations() const noexcept { return 0; }
bool AllocGuard::active() noexcept { return false; }
}  // namespace surgauto::testing
#endif
