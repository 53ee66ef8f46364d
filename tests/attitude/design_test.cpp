// Gain design: the closed form of ki_max against eigenvalue bisection and against the J_max
// formula it inverts.
#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/io/attitude_readers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

using namespace kanedyn::attitude;

TEST(Design, KiMaxClosedFormAgreesWithBisectionAndTheInertiaBound) {
  // The example's kp, kd, a, b at λ = 20.7: B = 74.8, ki_max = (√(74.8² + 80) − 74.8) / 4
  // = (75.332861 − 74.8) / 4 = 0.133215 (by hand, six digits).
  EXPECT_NEAR(ki_max_closed_form(1, 10, 1, 1, 20.7), 0.133215, 1e-6);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> g(0.3, 4);
  for (int k = 0; k < 20; ++k) {
    const double kp = g(rng), kd = 3 * g(rng), a = g(rng), b = g(rng), lambda = 10 * g(rng);
    const double closed = ki_max_closed_form(kp, kd, a, b, lambda);
    // Bisection bracket 1e-12 relative; the spectral abscissa crosses zero transversally there.
    EXPECT_NEAR(ki_max_bisection(kp, kd, a, b, lambda), closed, 1e-9 * closed) << k;
    // Inverting J_max(ki) = λ: the formula gives λ back to roundoff.
    EXPECT_NEAR(*inertia_bound_formula(VelocityFreePi{kp, kd, closed, a, b}), lambda, 1e-9 * lambda) << k;
  }
  EXPECT_NEAR(ki_max_bisection(1, 10, 1, 1, 20.7), ki_max_closed_form(1, 10, 1, 1, 20.7), 1e-10);
}

namespace {
DesignSpec example_spec() {
  DesignSpec s;
  s.principal_moments = {10, 46.8};
  s.disturbance = 0.005;
  s.torque_limit = 1;
  s.settling_time = 1500;
  return s;
}
std::string design_error(const std::string& body) {
  try {
    design_gains(kanedyn::io::load_design_spec_from_string("kanedyn: 1\ndesign:\n" + body, "spec.yaml"));
  } catch (const kanedyn::Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Design, RecipeMeetsItsOwnSpecification) {
  const DesignSpec s = example_spec();
  const Design d = design_gains(s);
  const VelocityFreePiBounded& g = d.law;
  EXPECT_FALSE(gain_problem(g));
  // The margin: the largest moment is 0.9 J_max of the chosen gains (J_max formula; 1e-9 covers
  // the closed form's cancellation), and ki is ki_max at hi / margin.
  EXPECT_NEAR(s.principal_moments[1] / d.inertia_bound, s.margin, 1e-9);
  EXPECT_NEAR(g.ki, ki_max_closed_form(g.kp, g.kd, g.a, g.b, s.principal_moments[1] / s.margin), 1e-12 * g.ki);
  // ki_max at the largest moment itself: closed form and eigenvalue bisection (1e-9: the bracket).
  EXPECT_NEAR(d.ki_max_bisection, d.ki_max, 1e-9 * d.ki_max);
  EXPECT_GT(d.ki_max, g.ki);
  // The slowest root meets the settling time: τ = T_s / ln(π / band) (the spectrum scales with
  // ω_n exactly; 1e-9 covers the eigenvalue solver).
  EXPECT_NEAR(d.slowest_time_constant, s.settling_time / std::log(180 / s.settling.angle_deg), 1e-9 * 1500);
  // The bounded integrator's window: 2 |d|max < ki xi_max < kp - |d|max.
  EXPECT_GT(d.integral_torque, 2 * d.disturbance_norm);
  EXPECT_LT(d.integral_torque, g.kp - d.disturbance_norm);
  EXPECT_NEAR(d.disturbance_norm, std::sqrt(3.0) * 0.005, 1e-15);
  // b = a, a = 5 ω_n, kp = 2 λ ω_n², kd = 8 λ ζ ω_n at λ = 46.8.
  EXPECT_DOUBLE_EQ(g.a, g.b);
  EXPECT_NEAR(g.a, 5 * d.omega_n, 1e-15);
  EXPECT_NEAR(g.kp, 2 * 46.8 * d.omega_n * d.omega_n, 1e-12);
  EXPECT_NEAR(g.kd, 8 * 46.8 * 0.7 * d.omega_n, 1e-12);
  // A longer settling time scales every gain down: the torque bound falls below the limit at
  // the torque-limited settling time exactly.
  DesignSpec slow = s;
  slow.settling_time = d.torque_limited_settling;
  EXPECT_NEAR(design_gains(slow).peak_torque_bound, s.torque_limit, 1e-6);
}

TEST(Design, MonteCarloCheckPassesAtTheDesignsOwnMargin) {
  // 24 cases (the CLI's 500-case run is in docs/attitude.md): principal moments up to the design's
  // 0.9 J_max, attitudes uniform on SO(3), saturation at 1 N m. At least 99 % settle with zero
  // steady error: here all 24.
  const DesignSpec s = example_spec();
  const DesignCheck c = check_design(design_gains(s), s, 24, 1, nullptr);
  EXPECT_TRUE(c.passed);
  EXPECT_EQ(c.stats.converged, 24);
  EXPECT_EQ(c.stats.violations, 0);
  EXPECT_LE(c.stats.peak_torque_max, s.torque_limit);
}

TEST(Design, SpecificationErrorsAreLocated) {
  const std::string good =
      "  principal_moments: [10, 46.8]\n  disturbance: 0.005\n  torque_limit: 1\n"
      "  settling_time: 1500\n";
  EXPECT_EQ(design_error(good), "");
  auto expect = [&](const std::string& body, const std::string& where, const std::string& part) {
    const std::string msg = design_error(body);
    EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;
    EXPECT_NE(msg.find(part), std::string::npos) << msg;
  };
  expect("  principal_moments: [10, 46.8]\n  disturbance: 0.005\n  torque_limit: 1\n",
         "spec.yaml:3:3:", "missing 'settling_time'");
  expect(good + "  margin: 1.2\n", "spec.yaml:7:11:", "margin must be below 1");
  expect(good + "  damp: 0.7\n", "spec.yaml:7:3:", "damp");
  expect("  principal_moments: [50, 46.8]\n  disturbance: 0.005\n  torque_limit: 1\n  settling_time: 1500\n",
         "spec.yaml:3:22:", "lo must not exceed hi");
  expect("  principal_moments: [10, 46.8]\n  disturbance: -1\n  torque_limit: 1\n  settling_time: 1500\n",
         "spec.yaml:4:16:", "must not be negative");
  // Infeasible: too slow for the disturbance (kp ∝ 1 / T_s²) — at the settling time's value.
  expect("  principal_moments: [10, 46.8]\n  disturbance: 0.005\n  torque_limit: 1\n  settling_time: 1e6\n",
         "spec.yaml:6:18:", "ask for a settling time below");
  expect("  principal_moments: [10, 46.8]\n  disturbance: 0.005\n  torque_limit: 0.004\n  settling_time: 1500\n",
         "spec.yaml:5:17:", "must exceed the disturbance bound");
  // The largest moment alone: the range looked at is the decade below it.
  const DesignSpec l = kanedyn::io::load_design_spec_from_string(
      "kanedyn: 1\ndesign:\n  largest_moment: 46.8\n  disturbance: 0.005\n  torque_limit: 1\n  settling_time: 1500\n",
      "spec.yaml");
  EXPECT_DOUBLE_EQ(l.principal_moments[0], 4.68);
  EXPECT_DOUBLE_EQ(l.principal_moments[1], 46.8);
  expect(good + "  largest_moment: 46.8\n", "spec.yaml:7:19:", "not both");
  // A PD part given: its kp must leave room for the disturbance; recipe-only keys are refused.
  const std::string pd = "  principal_moments: [10, 20.7]\n  disturbance: 0.05\n  torque_limit: 1\n";
  expect(pd + "  pd: {kp: 0.2, kd: 10, a: 1, b: 1}\n", "spec.yaml:6:7:", "pd.kp = 0.2");
  expect(pd + "  pd: {kp: 1, kd: 10, a: 1}\n", "spec.yaml:6:7:", "missing gain 'b'");
  expect(pd + "  pd: {kp: 1, kd: 10, a: 1, b: 1}\n  damping: 0.5\n", "spec.yaml:7:12:", "no effect with 'pd'");
}
