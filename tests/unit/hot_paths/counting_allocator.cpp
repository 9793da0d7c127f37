// Replaces malloc, calloc, realloc, the aligned allocations and operator new (all forms) with glibc's own functions
// plus a counter. OpenCV allocates Mat buffers with posix_memalign, the standard library with operator new: counting
// at malloc alone would also count operator new (libstdc++'s calls malloc), but ours goes to glibc directly so that
// each allocation counts once.
#include "counting_allocator.hpp"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<std::size_t> g_allocations{0};

void* counted(void* p) {
  if (p) g_allocations.fetch_add(1, std::memory_order_relaxed);
  return p;
}

void* new_or_throw(std::size_t n, std::size_t align = 0) {
  void* p = counted(align ? __libc_memalign(align, n ? n : 1) : __libc_malloc(n ? n : 1));
  if (!p) throw std::bad_alloc();
  return p;
}
}  // namespace

std::size_t focusdepth::testing::allocations_so_far() { return g_allocations.load(std::memory_order_relaxed); }

extern "C" {
void* malloc(std::size_t n) { return counted(__libc_malloc(n)); }
void* calloc(std::size_t k, std::size_t n) { return counted(__libc_calloc(k, n)); }
void* realloc(void* p, std::size_t n) { return counted(__libc_realloc(p, n)); }
void free(void* p) { __libc_free(p); }
void* memalign(std::size_t align, std::size_t n) { return counted(__libc_memalign(align, n)); }
void* aligned_alloc(std::size_t align, std::size_t n) { return counted(__libc_memalign(align, n)); }
int posix_memalign(void** out, std::size_t align, std::size_t n) {
  void* p = counted(__libc_memalign(align, n));
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
}

void* operator new(std::size_t n) { return new_or_throw(n); }
void* operator new[](std::size_t n) { return new_or_throw(n); }
void* operator new(std::size_t n, std::align_val_t a) { return new_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return new_or_throw(n, static_cast<std::size_t>(a)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return counted(__libc_malloc(n ? n : 1)); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return counted(__libc_malloc(n ? n : 1)); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
