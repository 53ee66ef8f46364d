// The library's own checks of results and of values that bypass the reader (api/checks.hpp): a
// program or a Python caller of solve_impulse, jacobians or sweep gets a kanedyn::Error naming the
// value, never inf in a result or a negative mass solved (the command line only adds its --set list).
#include "../support/error_of.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace kanedyn;

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

using testing_support::error_of;

// The kinetic energy before the impact is quadratic in the speeds, T = c u4^2 with the four-bar's
// c of order 1 (measured at u4 = 5): finite at u4 = 1e150 (c 1e300), beyond the double range at
// u4 = 1e160 (c 1e320) while every speed and impulse, linear in u4, is still finite.
TEST(FiniteResults, ImpulseOverflowIsAnErrorInTheLibrary) {
  const CompiledModel ok = load(kFourbar, {{"u4", 5.0}});
  const impulse::Result r = solve_impulse(ok, file_state(ok));
  ASSERT_TRUE(r.u_after.allFinite());
  const double c = r.kinetic_energy_before / 25.0;
  ASSERT_GT(c, 1e-8);
  ASSERT_LT(c, 1e8);

  const CompiledModel finite = load(kFourbar, {{"u4", 1e150}});
  EXPECT_EQ(error_of([&] { return solve_impulse(finite, file_state(finite)); }), "");

  const CompiledModel big = load(kFourbar, {{"u4", 1e160}});
  const std::string err = error_of([&] { return solve_impulse(big, file_state(big)); });
  EXPECT_NE(err.find("the result is not finite: kinetic energy before = inf"), std::string::npos) << err;
  EXPECT_NE(err.find("use smaller ones, or other units"), std::string::npos) << err;

  // At 1e308 the solve's sums overflow too: the first value named is then a speed.
  const CompiledModel huge = load(kFourbar, {{"u4", 1e308}});
  EXPECT_NE(error_of([&] { return solve_impulse(huge, file_state(huge)); }).find("the result is not finite: speed"),
            std::string::npos);
}

TEST(FiniteResults, JacobiansOverflowIsAnError) {
  const CompiledModel big = load(kFourbar, {{"u4", 1e308}}, {.tangents = true});
  const std::string err = error_of([&] { return jacobians(big, file_state(big)); });
  EXPECT_NE(err.find("the result is not finite"), std::string::npos) << err;
}

TEST(FiniteResults, SweepNamesTheGridPointThatOverflows) {
  const CompiledModel m = load(kFourbar, {}, {.tangents = true});
  EXPECT_TRUE(sweep(m, "u4=0:5:3", "--vary", 1, false).u_after.allFinite());
  const std::string err = error_of([&] { return sweep(m, "u4=0:1e308:3", "--vary", 1, false); });
  // Point 0 (u4 = 0) is finite; at point 1 (5e307) the energy, quadratic in u4, overflows.
  EXPECT_NE(err.find("sweep at point 1 (u4 = 5e+307): the result is not finite: kinetic energy before = inf"),
            std::string::npos)
      << err;
}

TEST(FiniteResults, SweepOfAMassThroughZeroIsAnError) {
  const CompiledModel m = load(kFourbar, {}, {.tangents = true});
  const std::string err = error_of([&] { return sweep(m, "m1=-1:1:3", "--vary", 1, false); });
  EXPECT_NE(err.find("--vary m1 = -1: mass of particle 'P1' must be positive, got -1"), std::string::npos) << err;
  EXPECT_EQ(error_of([&] { return sweep(m, "m1=0.5:2:3", "--vary", 1, false); }), "");
}

}  // namespace
