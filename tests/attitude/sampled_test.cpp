// The sampled controller (zero-order hold, star-tracker noise): its ZOH-discretized linearization
// against the sampled nonlinear simulation, the sampled inertia bound against the continuous one,
// and the steady error the noise leaves (discrete Lyapunov equation against simulation).
#include "kanedyn/attitude/sampled.hpp"
#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include "example_laws.hpp"

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <numbers>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

using example::kBounded;
using example::kPi;
using example::kShape;

namespace {
constexpr double kArcsec = std::numbers::pi / (180 * 3600);

IntegratorOptions sampled_options(double duration, double rate, double noise) {
  IntegratorOptions o{Method::rk4, duration, 0.01, 0, 1 / rate};
  o.sampling = {rate, noise, 7};
  return o;
}
// z = [ε, ω, x, ξ] of the filter laws (the first n components: 9 for law 3, 12 for laws 4, 5).
Eigen::VectorXd minimal(const StateVector& s, long n) {
  Eigen::VectorXd z(12);
  z << s.segment<3>(slot::eps), s.segment<3>(slot::w), s.segment<3>(slot::x), s.segment<3>(slot::xi);
  return z.head(n);
}
}  // namespace

TEST(Sampled, DiscreteLinearizationPredictsTheSampledSimulation) {
  // From a 1e-6 rad error, 40 samples at 1 Hz: the nonlinear sampled loop follows Φ^k z0 up to
  // its quadratic terms (relative 1e-6 of |z0|) and RK4's error at h = 0.01 (h|λ| ≤ 0.02: far
  // smaller); 1e-4 relative allows for the growth of both over 40 samples.
  for (const Controller& law : {Controller{kPi}, Controller{VelocityFreePd{1, 10, 1, 1}}, Controller{kBounded}}) {
    const Plant plant{make_rigid_body(kShape), {}, std::nullopt};
    PlantWorkspace ws(plant);
    const StateVector s0 = initial_state(law, from_axis_angle(Vector3d(1, -2, 0.5), 1e-6), Vector3d(1e-7, 0, -2e-7));
    const Trajectory run = simulate(plant, law, s0, sampled_options(40, 1, 0), ws);
    const long n = jacobian_analytic(plant.body, law).rows();
    const Eigen::VectorXd z0 = minimal(s0, n);
    const SampledLinearization lin = linearize_sampled(plant.body, law, 1.0);
    Eigen::VectorXd z = z0;
    for (int k = 0; k < 40; ++k) z = lin.Phi * z;
    const Eigen::VectorXd sim = minimal(run.samples.back().s, n);
    EXPECT_LT((sim - z).norm(), 1e-4 * z0.norm()) << type_name(law);
    // And the continuous loop differs from it by far more: the hold matters at 1 Hz.
    const Eigen::VectorXd cont = (jacobian_analytic(plant.body, law) * 40.0).exp() * z0;
    EXPECT_GT((cont - z).norm(), 1e-2 * z0.norm()) << type_name(law);
  }
}

TEST(Sampled, SampledInertiaBoundTendsToTheContinuousOne) {
  // J_max = 51.975 kg m² continuous. Sampled, the bound differs by a gap first order in T: the
  // gap times the rate tends to a constant (measured: 23.9, 20.1, 19.7, 19.7 kg m² Hz at 1, 10,
  // 100, 1000 Hz). Its sign is what the ZOH-equivalent law gives: the sampled loop tolerates *more*
  // inertia (53.99 kg m² at 10 Hz); RunsConvergeBelowAndDivergeAboveTheSampledBound confirms it on
  // the nonlinear loop.
  const double J_c = *inertia_bound_formula(kPi);
  double previous = 0;
  for (const double rate : {1.0, 10.0, 100.0, 1000.0}) {
    const auto iv = sampled_inertia_interval(kShape, kPi, 1 / rate);
    ASSERT_TRUE(iv && iv->upper) << rate;
    const double gap = *iv->upper - J_c;
    EXPECT_GT(gap, 0) << rate;
    // First order: between decades the scaled gap changes by less than 20 %, and from 100 Hz on by
    // less than 1 %.
    if (previous > 0) {
      EXPECT_NEAR(gap * rate, previous, (rate > 100 ? 0.01 : 0.2) * previous) << rate;
    }
    previous = gap * rate;
  }
  EXPECT_LT(previous / 1000, 1e-3 * J_c);  // at 1 kHz within 1e-3 relative
  // Law 5's sampled bound equals law 4's (the same linearization).
  EXPECT_NEAR(*sampled_inertia_interval(kShape, kBounded, 0.1)->upper,
              *sampled_inertia_interval(kShape, kPi, 0.1)->upper, 1e-8 * J_c);
}

TEST(Sampled, RunsConvergeBelowAndDivergeAboveTheSampledBound) {
  // At 1 Hz the sampled bound (75.8 kg m²) lies well above the continuous one (51.975): at 0.9 of
  // it the sampled nonlinear loop settles where the continuous law diverges; at 1.1 it does not.
  const double rate = 1, upper = *sampled_inertia_interval(kShape, kPi, 1 / rate)->upper;
  ASSERT_GT(0.9 * upper, *inertia_bound_formula(kPi));
  const Quaternion q0 = from_axis_angle(Vector3d(1, 1, 0), 0.05);
  for (const double f : {0.9, 1.1}) {
    const Plant plant{make_rigid_body(f * upper / make_rigid_body(kShape).lambda_max * kShape), {}, std::nullopt};
    PlantWorkspace ws(plant);
    EXPECT_EQ(linearize_sampled(plant.body, kPi, 1 / rate).stable(), f < 1) << f;
    const StateVector s0 = initial_state(kPi, q0, Vector3d::Zero());
    const Metrics sampled = compute_metrics(simulate(plant, kPi, s0, sampled_options(20000, rate, 0), ws), {});
    EXPECT_EQ(sampled.converged(), f < 1) << f;
    const Metrics continuous = compute_metrics(simulate(plant, kPi, s0, {Method::rk4, 20000, 0.05, 0, 1}, ws), {});
    EXPECT_FALSE(continuous.converged()) << f;
  }
}

TEST(Sampled, NoiseLeavesTheSteadyErrorTheLyapunovEquationPredicts) {
  // 10 Hz, 5 arcsec (1σ per axis), law 5 on the example's body from rest at the target with the
  // example's disturbance cancelled (ξ(0) = d / ki): the RMS principal angle over 20000 s against
  // 2 √(tr P_εε) from the discrete Lyapunov equation. The slowest mode (τ ≈ 27 s) leaves about
  // 370 independent stretches: the RMS estimate scatters by ~4 %; 15 % is the tolerance.
  const Vector3d d(0.005, -0.003, 0.004);
  Plant plant{make_rigid_body(kShape), {}, std::nullopt};
  plant.disturbance.constant = d;
  PlantWorkspace ws(plant);
  StateVector s0 = initial_state(kBounded, Quaternion{}, Vector3d::Zero());
  s0.segment<3>(slot::xi) = d / kBounded.ki;
  const Trajectory run = simulate(plant, kBounded, s0, sampled_options(20000, 10, 5 * kArcsec), ws);
  double sum = 0, worst = 0;
  long n = 0;
  for (const Sample& s : run.samples) {
    if (s.t < 500) continue;  // the noise's own transient from an exact start
    const double angle = principal_angle(quaternion_of(s.s));
    sum += angle * angle;
    worst = std::max(worst, angle);
    ++n;
  }
  const double rms = std::sqrt(sum / double(n));
  const double predicted = noise_rms_angle(linearize_sampled(plant.body, kBounded, 0.1), 5 * kArcsec);
  EXPECT_NEAR(rms, predicted, 0.15 * predicted) << rms / kArcsec << " arcsec measured, " << predicted / kArcsec;
  // The bound the docs quote: a 3-D Gaussian error exceeds 5 × its RMS with probability ~1e-17.
  EXPECT_LT(worst, 5 * predicted) << worst / kArcsec;
  // Far below the sensor's own noise: the loop averages it.
  EXPECT_LT(predicted, 5 * kArcsec);
}

TEST(Sampled, ZeroSteadyErrorWithoutNoise) {
  // Sampled at 10 Hz, law 5 still removes the constant disturbance's error (the held integral
  // keeps its fixed point ε = 0): after 3000 s from a 10° error the error is below 1e-3°.
  Plant plant{make_rigid_body(kShape), {}, std::nullopt};
  plant.disturbance.constant = Vector3d(0.005, -0.003, 0.004);
  PlantWorkspace ws(plant);
  const Trajectory run = simulate(
      plant, kBounded,
      initial_state(kBounded, from_axis_angle(Vector3d(1, -2, 0.5), 10 * std::numbers::pi / 180), Vector3d::Zero()),
      sampled_options(3000, 10, 0), ws);
  const Metrics m = compute_metrics(run, {});
  ASSERT_TRUE(m.converged());
  EXPECT_LT(m.steady_state_error_deg, 1e-3);
}
