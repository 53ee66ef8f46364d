// Controller 3's Lyapunov function: the derivative identity at random states, and V never
// increasing along runs with random full inertia matrices and random initial states.
#include "kanedyn/attitude/lyapunov.hpp"
#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kanedyn::attitude;
using Eigen::Vector3d;

TEST(Lyapunov, DerivativeIdentityHoldsAtRandomStates) {
  // dV/dt by the chain rule through the closed-loop right-hand side (with d = 0) must equal the
  // analytic -(kd a / b) |y|² at any state: the Gᵀ in the torque cancels the cross terms exactly.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), g(0.2, 5);
  MonteCarloSpec spec;
  spec.principal_moments = {1, 80};
  for (int k = 0; k < 200; ++k) {
    const MonteCarloCase c = random_case(spec, k);
    const Plant plant{make_rigid_body(c.J_B), {}, std::nullopt};
    PlantWorkspace ws(plant);
    const VelocityFreePd law{g(rng), g(rng), g(rng), g(rng)};
    const StateVector s =
        pack(c.q0_NB, Vector3d(u(rng), u(rng), u(rng)), {Vector3d(u(rng), u(rng), u(rng)), Vector3d::Zero()});
    const StateVector f = closed_loop(plant, law, 0.0, s, ws).rate;
    const Vector3d w = s.segment<3>(slot::w), y = s.segment<3>(slot::x) + law.b * s.segment<3>(slot::eps);
    const double chain = w.dot(c.J_B * f.segment<3>(slot::w)) - 2 * law.kp * f[slot::eta] +
                         law.kd / law.b * y.dot(f.segment<3>(slot::x) + law.b * f.segment<3>(slot::eps));
    // Roundoff of terms of size ~ kd |ω| |J| |y| ≈ 10³: 1e-11 relative to that scale.
    const double scale = 1 + law.kd * (c.J_B.norm() + 1) * (w.norm() + 1) * (y.norm() + 1);
    EXPECT_NEAR(chain, lyapunov_rate(law, s), 1e-12 * scale) << k;
  }
}

TEST(Lyapunov, NeverIncreasesAndRunsConverge) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> g(0.5, 3);
  MonteCarloSpec spec;
  spec.principal_moments = {2, 60};
  spec.max_rate = 0.2;
  double worst = -1;
  for (int k = 0; k < 12; ++k) {
    const MonteCarloCase c = random_case(spec, k);
    const Plant plant{make_rigid_body(c.J_B), {}, std::nullopt};
    const VelocityFreePd law{g(rng), 5 * g(rng), g(rng), g(rng)};
    // Long enough for the slowest linear mode to decay by e^-20 from the final approach.
    const double T = std::min(3000.0, std::ceil(20 / -linearize(plant.body, law).spectral_abscissa) + 100);
    PlantWorkspace ws(plant);
    const Trajectory run =
        simulate(plant, law, initial_state(law, c.q0_NB, c.w0_NB_B), {Method::rk4, T, 0.02, 0, 0.1}, ws);
    const double V0 = lyapunov(plant.body, law, run.samples.front().s);
    // Tolerance: RK4's local error at h = 0.02 s on these slow dynamics is ~1e-12 V(0) per step;
    // 1e-10 V(0) per sample interval (5 steps) is a bound on integration error, far below any
    // real increase (dV/dt = -(kd a / b)|y|² is of order V(0) per second early in the run).
    const LyapunovCheck check = check_lyapunov(plant.body, law, run, 1e-10 * V0);
    EXPECT_TRUE(check.nonincreasing) << "case " << k << ": V rose by " << check.max_increase << " (V0 = " << V0 << ")";
    worst = std::max(worst, check.max_increase / V0);
    // Converged: V dropped by 10 orders of magnitude, and the attitude error is at the target (η = ±1).
    EXPECT_LT(check.V.back(), 1e-10 * V0) << "case " << k;
    EXPECT_LT(principal_angle(quaternion_of(run.samples.back().s)), 1e-4) << "case " << k;
  }
  std::cout << "largest V increase between samples, relative to V(0): " << worst << "\n";
}

TEST(Lyapunov, DecreaseMatchesTheIntegratedRate) {
  // V(T) - V(0) from the states equals ∫ dV/dt dt integrated from the analytic rate (trapezoid
  // on 1 ms samples: error ~ T h² max|V'''| / 12 ≈ 1e-7 of V(0)).
  const MonteCarloCase c = random_case(MonteCarloSpec{}, 3);
  const Plant plant{make_rigid_body(c.J_B), {}, std::nullopt};
  const VelocityFreePd law{1, 10, 1, 1};
  PlantWorkspace ws(plant);
  const Trajectory run =
      simulate(plant, law, initial_state(law, c.q0_NB, c.w0_NB_B), {Method::rk4, 30, 0.001, 0, 0.001}, ws);
  double integral = 0;
  for (std::size_t k = 1; k < run.samples.size(); ++k)
    integral += 0.5 * (lyapunov_rate(law, run.samples[k - 1].s) + lyapunov_rate(law, run.samples[k].s)) *
                (run.samples[k].t - run.samples[k - 1].t);
  const double V0 = lyapunov(plant.body, law, run.samples.front().s),
               VT = lyapunov(plant.body, law, run.samples.back().s);
  EXPECT_LT(integral, -0.1 * V0);  // a substantial decrease, not a trivially small one
  EXPECT_NEAR(VT - V0, integral, 1e-6 * V0);
}
