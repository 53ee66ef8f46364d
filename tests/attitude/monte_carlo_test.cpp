// Monte Carlo: reproducible from the seed whatever the thread count, cases drawn as documented,
// and statistics that match a direct count.
#include "kanedyn/attitude/monte_carlo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

using namespace kanedyn::attitude;

TEST(MonteCarlo, CasesFollowTheirDistributions) {
  MonteCarloSpec spec;
  spec.principal_moments = {5, 60};
  spec.max_rate = 0.05;
  spec.max_disturbance = 0.005;
  const int n = 4000;
  Eigen::Vector4d mean_sq = Eigen::Vector4d::Zero();
  for (int k = 0; k < n; ++k) {
    const MonteCarloCase c = random_case(spec, k);
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.J_B).eigenvalues();
    EXPECT_GE(l[0], 5 - 1e-9);
    EXPECT_LE(l[2], 60 + 1e-9);
    EXPECT_LE(l[2], l[0] + l[1] + 1e-9);  // triangle inequality of a rigid body
    EXPECT_LE(c.w0_NB_B.cwiseAbs().maxCoeff(), 0.05);
    EXPECT_LE(c.d_B.cwiseAbs().maxCoeff(), 0.005);
    EXPECT_NEAR(norm(c.q0_NB), 1, 1e-15);
    const Eigen::Vector4d q(c.q0_NB.eta, c.q0_NB.eps.x(), c.q0_NB.eps.y(), c.q0_NB.eps.z());
    mean_sq += q.cwiseAbs2() / n;
  }
  // Uniform on SO(3) = uniform on S³ (up to sign): E[q_i²] = 1/4 with Var[q_i²] = 1/8 - 1/16, so
  // the sample mean has σ = 0.25 / √4000 ≈ 0.004; 5σ = 0.02.
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(mean_sq[i], 0.25, 0.02) << i;
  // Same index, same case; different seed, different case.
  EXPECT_EQ(random_case(spec, 17).J_B, random_case(spec, 17).J_B);
  MonteCarloSpec other = spec;
  other.seed = 2;
  EXPECT_NE(random_case(spec, 17).J_B, random_case(other, 17).J_B);
}

TEST(MonteCarlo, ReproducibleWhateverTheThreadCount) {
  MonteCarloSpec spec;
  spec.runs = 24;
  spec.principal_moments = {1, 2.6};  // straddles J_max = 2.25 of the law below
  const VelocityFreePi law{1, 4, 0.5, 1, 1};
  const Plant base{make_rigid_body(Eigen::Matrix3d::Identity()), {}, std::nullopt};
  const IntegratorOptions o{Method::rk4, 200, 0.05, 0, 0.5};
  std::ostringstream progress;
  spec.threads = 1;
  const auto one = monte_carlo(base, law, o, {}, spec, nullptr);
  spec.threads = 2;
  const auto two = monte_carlo(base, law, o, {}, spec, &progress);
  ASSERT_EQ(one.size(), two.size());
  long violations = 0;
  for (std::size_t k = 0; k < one.size(); ++k) {
    // Bitwise the same (diverged runs may overflow to NaN on both).
    const double a = one[k].metrics.steady_state_error_deg, b = two[k].metrics.steady_state_error_deg;
    EXPECT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << k << ": " << a << " vs " << b;
    EXPECT_EQ(one[k].metrics.converged(), two[k].metrics.converged());
    EXPECT_EQ(one[k].lambda_max, two[k].lambda_max);
    const double l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(random_case(spec, long(k)).J_B).eigenvalues()[2];
    EXPECT_NEAR(one[k].lambda_max, l, 1e-9);
    violations += l >= 2.25;
  }
  EXPECT_NE(progress.str().find("24/24"), std::string::npos) << progress.str();
  const MonteCarloStats s = statistics(two);
  EXPECT_EQ(s.runs, 24);
  EXPECT_EQ(s.violations, violations);
  EXPECT_GT(s.violations, 0);  // the range was chosen to cross the bound
  EXPECT_LT(s.violations, 24);
  // Beyond the bound the equilibrium is unstable (linearization with a right-half-plane pole), so
  // no case with λ_max ≥ J_max may settle. (Below it convergence is only local: large initial
  // errors can wind the integrator up, so no claim is made about those cases here.)
  EXPECT_EQ(s.converged_despite_violation, 0);
  EXPECT_LE(s.error_median_deg, s.error_p95_deg);
  EXPECT_LE(s.error_p95_deg, s.error_max_deg);
}
