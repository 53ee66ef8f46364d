// An impulse solve on a prepared System allocates no heap memory after warm-up (the issue: "no
// symbolic work and no heap allocation per evaluation"). Global operator new/delete are replaced
// to count allocations; Eigen allocates with malloc, not new, so malloc and its relatives are
// interposed too (forwarding to glibc's __libc_* entry points). This file is alone in its test
// program so the replacement affects no other test.
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"

#include "../support/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace kanedyn {
namespace {

using testing_support::count;
using testing_support::Counts;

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

class NoAllocSolve : public ::testing::TestWithParam<std::pair<const char*, impulse::Method>> {};

TEST_P(NoAllocSolve, AfterWarmUp) {
  const auto [file, method] = GetParam();
  const CompiledModel m = load(std::string(KANEDYN_SOURCE_DIR) + "/examples/" + file);
  const kane::System& system = m.system();
  kane::State state = file_state(m);
  const impulse::Problem problem = m.impulse().with_method(method);
  impulse::ImpulseWorkspace ws(system, problem);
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

INSTANTIATE_TEST_SUITE_P(Examples, NoAllocSolve,
                         ::testing::Values(std::pair{"double_pendulum_wall.yaml", impulse::Method::nonminimal},
                                           std::pair{"double_pendulum_wall.yaml", impulse::Method::minimal},
                                           std::pair{"slider_crank.yaml", impulse::Method::nonminimal},
                                           std::pair{"slider_crank.yaml", impulse::Method::minimal},
                                           std::pair{"rigid_body_ground.yaml", impulse::Method::nonminimal},
                                           std::pair{"rigid_body_ground.yaml", impulse::Method::minimal},
                                           std::pair{"joint_lock.yaml", impulse::Method::nonminimal},
                                           std::pair{"sled_knife_edge.yaml", impulse::Method::nonminimal},
                                           std::pair{"sled_knife_edge.yaml", impulse::Method::minimal}));

}  // namespace
}  // namespace kanedyn
