// Linearization of the four laws, and the inertia bound J_max of the integral laws: formula,
// eigenvalue bisection, and the behaviour of linear and nonlinear runs on either side of it.
#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

namespace {
Controller random_law(int type, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> g(0.3, 4);
  const double kp = g(rng), kd = 3 * g(rng), a = g(rng), b = g(rng);
  // ki strictly inside (0, a b kd / 2) for the PI; any positive ki for the PID.
  const double ki = std::uniform_real_distribution<double>(0.05, 0.9)(rng) * a * b * kd / 2;
  switch (type) {
    case 0:
      return FullStatePd{kp, kd};
    case 1:
      return FullStatePid{kp, kd, 0.1 * ki};
    case 2:
      return VelocityFreePd{kp, kd, a, b};
    default:
      return VelocityFreePi{kp, kd, ki, a, b};
  }
}
Matrix3d random_inertia(long k, double lo, double hi) {
  MonteCarloSpec spec;
  spec.principal_moments = {lo, hi};
  return random_case(spec, k).J_B;
}
// Roots of the per-axis characteristic polynomial c[0] sⁿ + ... + c[n] (companion matrix).
Eigen::VectorXcd roots(const std::vector<double>& c) {
  const int n = static_cast<int>(c.size()) - 1;
  MatrixXd C = MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) C(0, j) = -c[j + 1] / c[0];
  for (int i = 1; i < n; ++i) C(i, i - 1) = 1;
  return Eigen::EigenSolver<MatrixXd>(C, false).eigenvalues();
}
}  // namespace

TEST(Linearization, AnalyticJacobianMatchesFiniteDifferences) {
  // Central differences with h = 1e-6: truncation ~ h² |f'''| ≈ 1e-12, roundoff ~ 1e-16 |f| / h
  // ≈ 1e-10; 1e-8 relative to the largest entry bounds both.
  std::mt19937_64 rng(21);
  for (int k = 0; k < 40; ++k) {
    const RigidBody body = make_rigid_body(random_inertia(k, 1, 50));
    const Controller law = random_law(k % 4, rng);
    const MatrixXd A = jacobian_analytic(body, law), N = jacobian_numeric(body, law);
    ASSERT_EQ(A.rows(), static_cast<long>(linear_state_names(law).size()));
    EXPECT_LT((A - N).cwiseAbs().maxCoeff(), 1e-8 * A.cwiseAbs().maxCoeff()) << type_name(law) << "\n" << A - N;
  }
}

TEST(Linearization, EigenvaluesAreRootsOfThePerAxisPolynomials) {
  // With J = V Λ Vᵀ the axes decouple; the closed-loop eigenvalues are the roots of
  //   PID: λ s³ + kd s² + kp/2 s + ki/2
  //   PI:  2λ s⁴ + 2λ a s³ + (kp + kd b/2) s² + (a kp + ki) s + a ki
  // for the three principal moments λ (derivation in docs/attitude.md).
  std::mt19937_64 rng(22);
  for (int k = 0; k < 20; ++k) {
    const RigidBody body = make_rigid_body(random_inertia(100 + k, 2, 30));
    const Controller law = random_law(k % 2 ? 3 : 1, rng);
    const Vector3d lambda = Eigen::SelfAdjointEigenSolver<Matrix3d>(body.J_B).eigenvalues();
    std::vector<std::complex<double>> expected;
    for (int i = 0; i < 3; ++i) {
      const double l = lambda[i];
      Eigen::VectorXcd r;
      if (const auto* g = std::get_if<FullStatePid>(&law)) r = roots({l, g->kd, g->kp / 2, g->ki / 2});
      if (const auto* g = std::get_if<VelocityFreePi>(&law))
        r = roots({2 * l, 2 * l * g->a, g->kp + g->kd * g->b / 2, g->a * g->kp + g->ki, g->a * g->ki});
      for (int j = 0; j < r.size(); ++j) expected.push_back(r[j]);
    }
    const Linearization lin = linearize(body, law);
    ASSERT_EQ(lin.modes.size(), expected.size());
    for (const Mode& m : lin.modes) {
      double nearest = 1e300;
      for (const auto& e : expected) nearest = std::min(nearest, std::abs(e - m.eigenvalue));
      // Both are eigenvalue computations on O(1) matrices; 1e-7 absolute allows for the
      // sensitivity of (nearly) repeated roots.
      EXPECT_LT(nearest, 1e-7) << type_name(law) << " " << m.eigenvalue;
      if (m.eigenvalue.real() < 0) {
        EXPECT_NEAR(m.damping_ratio, -m.eigenvalue.real() / std::abs(m.eigenvalue), 1e-15);
        EXPECT_NEAR(m.time_constant, -1 / m.eigenvalue.real(), 1e-12 * m.time_constant);
      }
    }
  }
}

TEST(InertiaBound, DesignExample) {
  // kp = 1, kd = 10, ki = 0.05, a = b = 1: (1.05)(5 - 0.05) / (2 · 0.05) = 51.975 kg m².
  EXPECT_NEAR(*inertia_bound_formula(VelocityFreePi{1, 10, 0.05, 1, 1}), 51.975, 1e-12);
  // PID: kd kp / ki.
  EXPECT_NEAR(*inertia_bound_formula(FullStatePid{2, 10, 0.5}), 40, 1e-12);
  EXPECT_FALSE(inertia_bound_formula(VelocityFreePd{1, 10, 1, 1}));
  EXPECT_FALSE(inertia_bound_formula(FullStatePd{1, 10}));
}

TEST(InertiaBound, FormulaAgreesWithEigenvalueBisection) {
  // Bisection runs on eigenvalues of the finite-difference Jacobian of the nonlinear loop, so it
  // shares nothing with the Routh–Hurwitz formula. Its resolution is set by the Jacobian's error
  // (~1e-10): 1e-6 relative is a safe bound.
  std::mt19937_64 rng(23);
  for (int k = 0; k < 16; ++k) {
    const Controller law = random_law(k % 2 ? 3 : 1, rng);
    const Matrix3d shape = random_inertia(200 + k, 1, 10);
    const double formula = *inertia_bound_formula(law);
    const std::optional<double> bisection = inertia_bound_bisection(shape, law);
    ASSERT_TRUE(bisection) << type_name(law);
    EXPECT_NEAR(*bisection / formula, 1, 1e-6) << type_name(law) << " J_max " << formula;
  }
  // Laws without integral action: stable for every inertia the bisection tries (1e-3 .. 1e6).
  EXPECT_FALSE(inertia_bound_bisection(random_inertia(1, 1, 10), VelocityFreePd{1, 10, 1, 1}));
  EXPECT_FALSE(inertia_bound_bisection(random_inertia(1, 1, 10), FullStatePd{1, 10}));
}

namespace {
// Max over the last fifth of a run of the attitude error, relative to its initial value.
double growth(const Trajectory& r) {
  const double e0 = r.samples.front().s.segment<3>(slot::eps).norm();
  double m = 0;
  for (std::size_t k = r.samples.size() * 4 / 5; k < r.samples.size(); ++k)
    m = std::max(m, r.samples[k].s.segment<3>(slot::eps).norm());
  return m / e0;
}
// The same for the linearized loop z' = A z, integrated by RK4 (independent of eigenvalues).
double linear_growth(const MatrixXd& A, const Eigen::VectorXd& z0, double T, double h) {
  Eigen::VectorXd z = z0;
  const long n = std::lround(T / h);
  double m = 0;
  for (long k = 0; k < n; ++k) {
    const Eigen::VectorXd k1 = A * z, k2 = A * (z + h / 2 * k1), k3 = A * (z + h / 2 * k2), k4 = A * (z + h * k3);
    z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    if (k >= n * 4 / 5) m = std::max(m, z.head<3>().norm());
  }
  return m / z0.head<3>().norm();
}
}  // namespace

TEST(InertiaBound, RunsConvergeBelowAndDivergeAboveTheBound) {
  // Gains with a small J_max so that the modes near the stability boundary are not too slow.
  const Controller laws[] = {VelocityFreePi{1, 4, 0.5, 1, 1}, FullStatePid{1, 2, 0.5}};
  const Matrix3d shape = random_inertia(7, 1, 2);
  for (const Controller& law : laws) {
    const double J_max = *inertia_bound_formula(law);
    for (const double factor : {0.9, 1.1}) {
      const RigidBody body = make_rigid_body(factor * J_max * shape / make_rigid_body(shape).lambda_max);
      const Linearization lin = linearize(body, law);
      EXPECT_EQ(lin.stable(), factor < 1) << type_name(law) << " at " << factor << " J_max";
      // Long enough for the slowest mode to change the amplitude by e^8 ≈ 3000 either way.
      const double T = 8 / std::abs(lin.spectral_abscissa);
      const Quaternion q0 = from_axis_angle(Vector3d(1, -2, 0.5), 1e-3);
      Eigen::VectorXd z0 = Eigen::VectorXd::Zero(lin.A.rows());
      z0.head<3>() = q0.eps;
      if (has_filter(law)) z0.segment<3>(6) = -std::get<VelocityFreePi>(law).b * q0.eps;  // y(0) = 0
      const double lg = linear_growth(lin.A, z0, T, 0.02);
      const Plant plant{body, {}, std::nullopt};
      PlantWorkspace ws(plant);
      const Trajectory run =
          simulate(plant, law, initial_state(law, q0, Vector3d::Zero()), {Method::rk4, T, 0.02, 0, 0.1}, ws);
      const double ng = growth(run);
      if (factor < 1) {
        EXPECT_LT(lg, 1e-2) << type_name(law) << " linear, T = " << T;
        EXPECT_LT(ng, 1e-2) << type_name(law) << " nonlinear, T = " << T;
      } else {
        EXPECT_GT(lg, 1e2) << type_name(law) << " linear, T = " << T;
        EXPECT_GT(ng, 1e2) << type_name(law) << " nonlinear, T = " << T;
      }
    }
  }
}
