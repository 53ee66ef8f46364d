// The sensitivity hot paths allocate no heap memory after warm-up: a sweep point (move_state:
// Newton from the previous point and the dependent speeds, then the impulse solve) and a full
// Jacobian evaluation. The allocation counting is the interposition of
// tests/noalloc (global new/delete and malloc replaced); alone in its test program for that reason.
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/sensitivity/move.hpp"
#include "kanedyn/sensitivity/study.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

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

class NoAllocSensitivity : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(NoAllocSensitivity, SweepPointAndJacobiansAfterWarmUp) {
  const auto [file, name] = GetParam();
  const sensitivity::Study s(io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/" + file));
  const auto* v = &sensitivity::state_variable(s.system, s.tangents, s.variables, name, "test");
  sensitivity::Workspace ws(s.system, s.problem, s.tangents, s.variables.size());
  kane::State st = s.state;
  sensitivity::Jacobians J;
  double x = st.q[static_cast<Eigen::Index>(v->index)];
  sensitivity::move_state(s.system, ws, st, s.tangents, {v, 1}, {&x, 1});
  sensitivity::jacobians(s.system, ws, st, s.problem, s.tangents, s.variables, J);  // warm-up: sizes J
  const Eigen::VectorXd first = J.result.u_after;
  const Counts c = count([&] {
    for (int i = 0; i < 20; ++i) {
      x += 1e-3;
      sensitivity::move_state(s.system, ws, st, s.tangents, {v, 1}, {&x, 1});
      impulse::solve(s.system, ws.impulse, st, s.problem, J.result);
      sensitivity::jacobians(s.system, ws, st, s.problem, s.tangents, s.variables, J);
    }
  });
  EXPECT_EQ(c.news, 0) << file;
  EXPECT_EQ(c.mallocs, 0) << file;
  EXPECT_NE(J.result.u_after, first);  // the points did move
}

INSTANTIATE_TEST_SUITE_P(Models, NoAllocSensitivity,
                         ::testing::Values(std::pair{"examples/fourbar.yaml", "q1"},
                                           std::pair{"tests/data/sensitivity_rods.yaml", "th1"},
                                           std::pair{"tests/data/sensitivity_sled.yaml", "theta"}));

}  // namespace
}  // namespace kanedyn
