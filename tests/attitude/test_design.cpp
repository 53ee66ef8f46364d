// Gain design: the closed form of ki_max against eigenvalue bisection and against the J_max
// formula it inverts.
#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/linearization.hpp"

#include <gtest/gtest.h>

#include <random>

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
