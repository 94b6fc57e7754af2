#include "alloc_guard.hpp"

#include <cstddef>

#ifndef SURGAUTO_SANITIZED
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void __libc_free(void* p);
void* __libc_memalign(size_t alignment, size_t size);
}

namespace {
thread_local int64_t t_allocations = 0;
thread_local int t_depth = 0;
inline void count() noexcept {
  if (t_depth > 0) ++t_allocations;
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
}

namespace surgauto::testing {
AllocGuard::AllocGuard() noexcept : start_(t_allocations) { ++t_depth; }
AllocGuard::~AllocGuard() { --t_depth; }
int64_t AllocGuard::allocations() const noexcept { return t_allocations - start_; }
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
