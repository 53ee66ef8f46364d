// Allocation counting for the no-allocation tests: replaces the global allocation functions
// (operator new/delete and malloc, since Eigen allocates with malloc) with counting versions.
// Include it from exactly one source file of a test program, and keep that program apart from
// the others. KANEDYN_NOALLOC_TRAP=1 stops at the first counted allocation (for a debugger).
#pragma once

#include <atomic>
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
std::atomic<bool> g_counting{false};
std::atomic<long> g_news{0}, g_mallocs{0};
bool g_trap = false;  // KANEDYN_NOALLOC_TRAP set: stop in the debugger at the first counted allocation
void note_malloc() {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  g_mallocs.fetch_add(1, std::memory_order_relaxed);
  if (g_trap) __builtin_trap();
}
void* counted_malloc(std::size_t n) {
  note_malloc();
  return __libc_malloc(n);
}
void* counted_new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed))
    g_news.fetch_add(1, std::memory_order_relaxed), g_trap ? __builtin_trap() : void();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* counted_new_aligned(std::size_t n, std::size_t a) {
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = __libc_memalign(a, n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

extern "C" {
void* malloc(std::size_t n) { return counted_malloc(n); }
void* calloc(std::size_t k, std::size_t n) {
  note_malloc();
  return __libc_calloc(k, n);
}
void* realloc(void* p, std::size_t n) {
  note_malloc();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note_malloc();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  note_malloc();
  return __libc_memalign(a, n);
}
int posix_memalign(void** out, std::size_t a, std::size_t n) {
  note_malloc();
  *out = __libc_memalign(a, n);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) { __libc_free(p); }
}

void* operator new(std::size_t n) { return counted_new(n); }
void* operator new[](std::size_t n) { return counted_new(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_new(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return counted_new_aligned(n, static_cast<std::size_t>(a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_new_aligned(n, static_cast<std::size_t>(a)); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace kanedyn::testing_support {

struct Counts {
  long news = 0, mallocs = 0;
};

// Counts the allocations of `f` (run on this thread; gtest does not allocate meanwhile).
template <class F>
Counts count(F&& f) {
  g_news = 0;
  g_mallocs = 0;
  g_trap = std::getenv("KANEDYN_NOALLOC_TRAP") != nullptr;
  g_counting = true;
  f();
  g_counting = false;
  return {g_news.load(), g_mallocs.load()};
}

}  // namespace kanedyn::testing_support
