// The library's own checks of results and of values that bypass the reader (api/checks.hpp): a
// program or a Python caller of solve_impulse, jacobians or sweep gets a kanedyn::Error naming the
// value, never inf in a result or a negative mass solved (the command line only adds its --set list).
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace kanedyn;

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

// The message of the kanedyn::Error f throws, or "" when it returns.
template <typename F>
std::string error_of(F&& f) {
  try {
    (void)f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// u4 = 1e308 before the impact: the exit speeds are linear in it with gains above 1 (the four-bar's
// u1 after is about 1.2 u4 at u4 = 5, checked here), so they overflow the double range.
TEST(FiniteResults, ImpulseOverflowIsAnErrorInTheLibrary) {
  const CompiledModel ok = load(kFourbar, {{"u4", 5.0}});
  const impulse::Result r = solve_impulse(ok, file_state(ok));
  ASSERT_TRUE(r.u_after.allFinite());
  ASSERT_GT(std::abs(r.u_after[0]) / 5.0, 1.0);  // the gain that makes 1e308 overflow

  const CompiledModel big = load(kFourbar, {{"u4", 1e308}});
  const std::string err = error_of([&] { return solve_impulse(big, file_state(big)); });
  EXPECT_NE(err.find("the result is not finite: speed u1 after = inf"), std::string::npos) << err;
  EXPECT_NE(err.find("use smaller ones, or other units"), std::string::npos) << err;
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
  // Point 0 (u4 = 0) is finite; point 1 (5e307) overflows first.
  EXPECT_NE(err.find("the result is not finite: speed u1 after = inf at --vary u4 = 5e+307"), std::string::npos) << err;
}

TEST(FiniteResults, SweepOfAMassThroughZeroIsAnError) {
  const CompiledModel m = load(kFourbar, {}, {.tangents = true});
  const std::string err = error_of([&] { return sweep(m, "m1=-1:1:3", "--vary", 1, false); });
  EXPECT_NE(err.find("--vary m1 = -1: mass of particle 'P1' must be positive, got -1"), std::string::npos) << err;
  EXPECT_EQ(error_of([&] { return sweep(m, "m1=0.5:2:3", "--vary", 1, false); }), "");
}

}  // namespace
