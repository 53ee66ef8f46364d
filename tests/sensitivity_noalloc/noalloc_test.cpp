// The sensitivity hot paths allocate no heap memory after warm-up: a sweep point (move_state:
// Newton from the previous point and the dependent speeds, then the impulse solve) and a full
// Jacobian evaluation. The allocation counting is the interposition of
// tests/noalloc (global new/delete and malloc replaced); alone in its test program for that reason.
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/move.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include "../support/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

namespace kanedyn {
namespace {

using testing_support::count;
using testing_support::Counts;

class NoAllocSensitivity : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(NoAllocSensitivity, SweepPointAndJacobiansAfterWarmUp) {
  const auto [file, name] = GetParam();
  const DesignStudy s = design_study(std::string(KANEDYN_SOURCE_DIR) + "/" + file);
  const auto* v = &sensitivity::state_variable(s.system, s.tangents, s.variables, name, "test");
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, s.variables.size());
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
