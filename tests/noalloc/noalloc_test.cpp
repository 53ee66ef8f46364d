// An impulse solve on a prepared System allocates no heap memory after warm-up (the issue: "no
// symbolic work and no heap allocation per evaluation"). Global operator new/delete are replaced
// to count allocations; Eigen allocates with malloc, not new, so malloc and its relatives are
// interposed too (forwarding to glibc's __libc_* entry points). This file is alone in its test
// program so the replacement affects no other test.
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"

#include <gtest/gtest.h>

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
  if (g_counting.load(std::memory_order_relaxed)) g_news.fetch_add(1, std::memory_order_relaxed), g_trap ? __builtin_trap() : void();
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
  try { return counted_new(n); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try { return counted_new(n); } catch (...) { return nullptr; }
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

namespace kanedyn {
namespace {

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

TEST(NoAlloc, CountersSeeAllocations) {
  // The counters work: a std::vector (operator new) and an Eigen vector (malloc) are seen.
  const Counts c = count([] {
    std::vector<double> v(100);
    Eigen::VectorXd e(100);
    v[1] = e.size();
    asm volatile("" : : "g"(v.data()), "g"(e.data()) : "memory");
  });
  EXPECT_GE(c.news, 1);
  EXPECT_GE(c.mallocs, 1);
}

class NoAllocSolve : public ::testing::TestWithParam<std::pair<const char*, model::ImpulseMethod>> {};

TEST_P(NoAllocSolve, AfterWarmUp) {
  const auto [file, method] = GetParam();
  model::Description d = io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/examples/" + file);
  d.impulse->method = method;
  const kane::System system(d);
  kane::Workspace kws(system);
  kane::State state = kane::prepare_state(system, kws);
  const impulse::Problem problem(system, *d.impulse);
  impulse::Workspace ws(system, problem);
  impulse::Result result;
  impulse::solve(system, ws, state, problem, result);  // warm-up: sizes the result's buffers
  const Eigen::VectorXd first = result.u_after;
  const Counts c = count([&] {
    for (int i = 0; i < 20; ++i) {
      state.u[0] += 1e-3;  // a different entry state each time (the independent speed u1)
      impulse::solve(system, ws, state, problem, result);
    }
  });
  EXPECT_EQ(c.news, 0) << file;
  EXPECT_EQ(c.mallocs, 0) << file;
  EXPECT_NE(result.u_after, first);  // the solves did run
}

INSTANTIATE_TEST_SUITE_P(
    Examples, NoAllocSolve,
    ::testing::Values(std::pair{"double_pendulum_wall.yaml", model::ImpulseMethod::nonminimal},
                      std::pair{"double_pendulum_wall.yaml", model::ImpulseMethod::minimal},
                      std::pair{"slider_crank.yaml", model::ImpulseMethod::nonminimal},
                      std::pair{"slider_crank.yaml", model::ImpulseMethod::minimal},
                      std::pair{"rigid_body_ground.yaml", model::ImpulseMethod::nonminimal},
                      std::pair{"rigid_body_ground.yaml", model::ImpulseMethod::minimal},
                      std::pair{"joint_lock.yaml", model::ImpulseMethod::nonminimal},
                      std::pair{"sled_knife_edge.yaml", model::ImpulseMethod::nonminimal},
                      std::pair{"sled_knife_edge.yaml", model::ImpulseMethod::minimal}));

}  // namespace
}  // namespace kanedyn
