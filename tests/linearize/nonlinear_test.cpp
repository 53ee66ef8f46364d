// The nonlinear bicycle agrees with its linearization: from a small lean, the simulated lean
// decays at 5 m/s (self-stable) and grows at 3 m/s (it falls), at the rate of the eigenvalue
// that dominates, to 1 %.
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace kanedyn {
namespace {

// The bicycle with a run: rtol 1e-10 and atol 1e-14 keep the lean (>= 1e-6 rad in the fitted
// windows) to 1e-8 relative, far below the 1 % compared.
std::string bicycle_with_run(double duration, double output) {
  std::ifstream in(std::string(KANEDYN_SOURCE_DIR) + "/examples/bicycle.yaml");
  std::stringstream s;
  s << in.rdbuf() << "\nsimulate:\n  duration: " << duration << "\n  output: " << output
    << "\n  integrator: {method: bdf, rtol: 1e-10, atol: 1e-14}\n";
  return s.str();
}

// The eigenvalue of largest real part at speed v.
std::complex<double> dominant(double v) {
  const CompiledModel m = loads(bicycle_with_run(1, 0.1), "bicycle.yaml", {{"v", v}}, {.linearization = true});
  return linearize_at(m, file_state(m), file_selection(m)).eigenvalues[0];
}

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) sx += x[i], sy += y[i], sxx += x[i] * x[i], sxy += x[i] * y[i];
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::vector<double> lean(const dynamics::Result& r, std::vector<double>& t) {
  std::vector<double> phi;
  for (const auto& s : r.samples) t.push_back(s.t), phi.push_back(s.q[3]);  // q = x, y, psi, phi, ...
  return phi;
}

TEST(BicycleNonlinear, SelfStableAtFiveMetresPerSecond) {
  const std::complex<double> capsize = dominant(5);
  ASSERT_LT(capsize.real(), 0);
  ASSERT_EQ(capsize.imag(), 0);  // at 5 m/s the slowest mode is the (stable) capsize mode
  // Lean 1e-3 rad: the nonlinear terms are O(phi^2) = 1e-6 relative, far below the 1 % asked.
  const CompiledModel m = loads(bicycle_with_run(20, 0.01), "bicycle.yaml", {{"v", 5}, {"phi", 1e-3}});
  const dynamics::Result r = simulate(m);
  std::vector<double> t;
  const std::vector<double> phi = lean(r, t);
  // After 10 s the weave (Re -0.775) is down by exp(-0.45 * 10) ~ 1e-2 against the capsize mode
  // and keeps falling: fit log|phi| on [10, 20] s.
  std::vector<double> x, y;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 10) {
      ASSERT_NE(phi[i], 0);
      x.push_back(t[i]), y.push_back(std::log(std::abs(phi[i])));
    }
  EXPECT_LT(std::abs(phi.back()), 1e-3 * 0.1);  // the lean decays
  EXPECT_NEAR(slope(x, y), capsize.real(), 0.01 * std::abs(capsize.real()));
}

TEST(BicycleNonlinear, FallsAtThreeMetresPerSecond) {
  const std::complex<double> weave = dominant(3);
  ASSERT_GT(weave.real(), 0);
  ASSERT_GT(weave.imag(), 0);  // an unstable oscillation: the weave
  // Lean 1e-6 rad grows by exp(1.7 * 5) ~ 5e3 to ~2e-3 rad: nonlinear terms stay O(phi^2) <= 1e-5.
  const CompiledModel m = loads(bicycle_with_run(5, 0.002), "bicycle.yaml", {{"v", 3}, {"phi", 1e-6}});
  const dynamics::Result r = simulate(m);
  std::vector<double> t;
  const std::vector<double> phi = lean(r, t);
  // Extremes of |phi| of a growing oscillation are half a period apart and grow by exp(Re pi / w)
  // each: the slope of their logarithm is Re exactly. Located by a parabola through 3 samples;
  // from 1.5 s on (the other modes, Re <= -2.6, are down by exp(-4.3 * 1.5) ~ 2e-3: 5e-4 on a
  // slope of 1.7 fitted over 3 s).
  std::vector<double> x, y;
  for (std::size_t i = 1; i + 1 < t.size(); ++i) {
    const double a = std::abs(phi[i - 1]), b = std::abs(phi[i]), c = std::abs(phi[i + 1]);
    if (t[i] < 1.5 || !(b > a && b >= c)) continue;
    const double d = 0.5 * (a - c) / (a - 2 * b + c);  // vertex offset in samples
    x.push_back(t[i] + d * (t[i + 1] - t[i]));
    y.push_back(std::log(b - 0.25 * (a - c) * d));
  }
  ASSERT_GE(x.size(), 3u);
  EXPECT_GT(std::abs(phi.back()), 1e-6 * 100);  // the lean grows: it falls
  EXPECT_NEAR(slope(x, y), weave.real(), 0.01 * weave.real());
}

}  // namespace
}  // namespace kanedyn
