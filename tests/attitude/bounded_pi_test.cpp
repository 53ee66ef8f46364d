// Law 5, the velocity-free PI with a bounded (smoothly projected) integrator: it is law 4 near the
// equilibrium (same Jacobian, same J_max), its integral state cannot leave |ξ| ≤ xi_max, it keeps
// integral action (zero steady error under a constant disturbance), and it loses stability past
// J_max like law 4. The velocity-free type check is in measurement_types_test.cpp.
#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include "example_laws.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

using example::kBounded;
using example::kPi;
using example::kShape;

namespace {

double max_xi_norm(const Trajectory& run) {
  double m = 0;
  for (const Sample& s : run.samples) m = std::max(m, s.s.segment<3>(slot::xi).norm());
  return m;
}
}  // namespace

TEST(BoundedPi, SameLinearizationAndInertiaBoundAsThePlainPi) {
  // Inside |ξ| ≤ xi_max / 2 the law is law 4 term by term, so the finite-difference Jacobian at
  // rest equals law 4's analytic one (tolerance: central differences, as in test_linearization).
  const RigidBody body = make_rigid_body(kShape);
  const Eigen::MatrixXd A = jacobian_analytic(body, kPi), N = jacobian_numeric(body, kBounded);
  EXPECT_LT((A - N).cwiseAbs().maxCoeff(), 1e-8 * A.cwiseAbs().maxCoeff());
  EXPECT_EQ(*inertia_bound_formula(kBounded), *inertia_bound_formula(kPi));
  // The bisection works on the nonlinear law 5 itself; 1e-9 relative covers its 1e-12 bracket and
  // the finite-difference Jacobian near the crossing (as for law 4 in test_linearization).
  EXPECT_NEAR(*inertia_bound_bisection(kShape, kBounded), 51.975, 1e-9 * 51.975);
}

TEST(BoundedPi, GainConditions) {
  EXPECT_FALSE(gain_problem(kBounded));
  const auto p = gain_problem(VelocityFreePiBounded{1, 10, 0.05, 1, 1, 20});  // ki xi_max = kp
  ASSERT_TRUE(p);
  EXPECT_EQ(p->gain, "xi_max");
  EXPECT_EQ(gain_problem(VelocityFreePiBounded{1, 10, 5, 1, 1, 0.1})->gain, "ki");  // ki ≥ a b kd / 2
  EXPECT_EQ(gain_problem(VelocityFreePiBounded{1, 10, 0.05, 1, 1, 0})->gain, "xi_max");
}

TEST(BoundedPi, SettlesFromAnyAttitudeWhereThePlainPiWindsUp) {
  // The Monte Carlo of examples/attitude/pi_anti_windup.yaml at a fifth of its size (the CLI's
  // 500-case figure is in docs/attitude.md): λ_max up to 0.9 J_max, attitudes uniform on SO(3),
  // 6000 s. Law 5 settles in every case with |ξ| ≤ xi_max (1 % covers the RK4 overshoot the
  // projection pulls back); the plain PI fails on some (its integral winds up).
  MonteCarloSpec spec;
  spec.runs = 100;
  spec.principal_moments = {10, 0.9 * 51.975};
  const Plant base{make_rigid_body(Matrix3d::Identity()), {}, std::nullopt};
  const IntegratorOptions o{Method::rk4, 6000, 0.1, 0, 6};
  const MonteCarloStats plain = statistics(monte_carlo(base, kPi, o, {}, spec, nullptr));
  const MonteCarloStats bounded = statistics(monte_carlo(base, kBounded, o, {}, spec, nullptr));
  EXPECT_EQ(bounded.violations, 0);
  EXPECT_GE(bounded.converged, 99);
  EXPECT_LT(plain.converged, bounded.converged);
  // Zero steady error: the settled runs end within 1e-3° (the PD's offset here is up to 1°).
  EXPECT_LT(bounded.error_max_deg, 1e-3);
  for (long k = 0; k < 5; ++k) {  // the bound along the runs themselves
    const MonteCarloCase c = random_case(spec, k);
    Plant plant{make_rigid_body(c.J_B), {}, std::nullopt};
    plant.disturbance.constant = c.d_B;
    PlantWorkspace ws(plant);
    const Trajectory run = simulate(plant, kBounded, initial_state(kBounded, c.q0_NB, c.w0_NB_B), o, ws);
    EXPECT_LE(max_xi_norm(run), 1.01 * kBounded.xi_max) << k;
  }
}

TEST(BoundedPi, ZeroSteadyErrorUnderConstantDisturbanceAndDivergencePastTheBound) {
  // Near the equilibrium (10° error) law 5 is law 4: at 0.9 J_max the error goes to zero and the
  // integral settles at ξ* = d / ki (integral action kept; the PD would keep ε ≈ d / kp ≈ 0.4°);
  // at 1.1 J_max the linearization has a right-half-plane pole and the run does not settle.
  const Vector3d d(0.005, -0.003, 0.004);
  const Quaternion q0 = from_axis_angle(Vector3d(1, -2, 0.5), 10 * M_PI / 180);
  for (const double f : {0.9, 1.1}) {
    Plant plant{make_rigid_body(f * 51.975 / make_rigid_body(kShape).lambda_max * kShape), {}, std::nullopt};
    plant.disturbance.constant = d;
    PlantWorkspace ws(plant);
    EXPECT_EQ(linearize(plant.body, kBounded).stable(), f < 1) << f;
    const Trajectory run =
        simulate(plant, kBounded, initial_state(kBounded, q0, Vector3d::Zero()), {Method::rk4, 3000, 0.05, 0, 1}, ws);
    const Metrics m = compute_metrics(run, {});
    if (f < 1) {
      ASSERT_TRUE(m.converged());
      // Near J_max the slowest mode is slow: after 3000 s the measured residue is 4e-4° (and the
      // integral torque within 2e-6 N m of d); 1e-3° and 1e-5 N m bound them, 400x below the PD's offset.
      EXPECT_LT(m.steady_state_error_deg, 1e-3);
      EXPECT_LT((kBounded.ki * run.samples.back().s.segment<3>(slot::xi) - d).norm(), 1e-5);
    } else {
      EXPECT_FALSE(m.converged());
    }
  }
}
