// The integrator layer's hooks on problems with closed-form solutions: the observer sees every
// accepted step, the post-step hook keeps a state on its manifold, roots are found where the
// solution crosses zero, also when CVODE steps past a root beyond the requested stop.
#include "kanedyn/integrate/integrator.hpp"
#include "kanedyn/error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace kanedyn::integrate;

namespace {
// x' = -y, y' = x: the unit circle, angle = t.
const Function kRotation = [](double, const double* y, double* f) {
  f[0] = -y[1];
  f[1] = y[0];
};

Settings settings(Method m) {
  Settings s;
  s.method = m;
  s.rtol = s.atol = 1e-10;
  s.step = 0.01;
  s.t_end = 10;
  return s;
}
}  // namespace

TEST(Integrator, ObserverAndPostStepOnTheCircle) {
  for (const Method m : {Method::rk4, Method::bdf}) {
    Settings s = settings(m);
    long seen = 0;
    double t_last = 0, max_off = 0;
    s.post_step = [](double, double* y, double*) {
      const double n = std::hypot(y[0], y[1]);
      y[0] /= n, y[1] /= n;
    };
    s.observer = [&](double t, const double* y) {
      ++seen;
      EXPECT_GT(t, t_last);  // accepted steps only, in order
      t_last = t;
      max_off = std::max(max_off, std::abs(std::hypot(y[0], y[1]) - 1));
    };
    auto integrator = make_integrator(s, 2, kRotation, {});
    Eigen::VectorXd y(2);
    y << 1, 0;
    integrator->reset(0, y);
    std::vector<int> roots;
    EXPECT_DOUBLE_EQ(integrator->advance(10, y, roots), 10);
    EXPECT_EQ(seen, integrator->steps);
    EXPECT_DOUBLE_EQ(t_last, 10);
    // The hook ran on every observed state: |y| = 1 to round-off (a few ulps of 1).
    EXPECT_LT(max_off, 1e-15);
    // On the circle only the phase can be wrong: RK4 at h = 0.01 errs ~h^4 t / 120 ~ 1e-9 over 10
    // rad; CVODE at 1e-10 tolerances about 1e-8 after 10 rad.
    EXPECT_NEAR(y[0], std::cos(10.0), 1e-7);
    EXPECT_NEAR(y[1], std::sin(10.0), 1e-7);
  }
}

TEST(Integrator, RootsWithAnObserverAreFoundAndNotLost) {
  // y' = 1 from y(0) = -(0.5 + 1e-6): root just after the first stop 0.5. CVODE takes large steps
  // on a linear problem, so its step across 0.5 also crosses the root: the root must come back
  // on the next advance, y(0.5) interpolated meanwhile.
  for (const Method m : {Method::rk4, Method::bdf, Method::adams, Method::erk}) {
    Settings s = settings(m);
    long seen = 0;
    s.observer = [&](double, const double*) { ++seen; };
    RootFunctions g{1, {0}, [](double, const double* y, double* out) { out[0] = y[0]; }};
    auto integrator = make_integrator(
        s, 1, [](double, const double*, double* f) { f[0] = 1; }, g);
    Eigen::VectorXd y(1);
    y << -(0.5 + 1e-6);
    integrator->reset(0, y);
    std::vector<int> roots;
    EXPECT_DOUBLE_EQ(integrator->advance(0.5, y, roots), 0.5);
    EXPECT_EQ(roots, std::vector<int>{0});
    EXPECT_NEAR(y[0], -1e-6, 1e-12);  // exact for every method on a linear solution, to round-off
    const double t = integrator->advance(1.0, y, roots);
    EXPECT_EQ(roots, std::vector<int>{1});
    // CVODE's and ARKODE's root finders stop within 100 ulp(t) + |h| 1e-14 (rootfinding docs);
    // RK4's bisection brackets the crossing to 4e-16 (|t| + h).
    EXPECT_NEAR(t, 0.5 + 1e-6, 1e-12);
    EXPECT_NEAR(y[0], 0, 1e-12);
    EXPECT_GT(seen, 0);
  }
}

TEST(Integrator, ErkFollowsTheCircleToItsTolerance) {
  // Without a projection only the integration error moves y off cos t, sin t: Verner's 6(5) pair
  // at rtol = atol = 1e-10 keeps the local error below 1e-10 per step, ~1e-9 after 10 rad (the
  // same bound as CVODE's above). Normal mode and one step at a time (observer) alike.
  for (const bool observe : {false, true}) {
    Settings s = settings(Method::erk);
    long seen = 0;
    if (observe) s.observer = [&](double, const double*) { ++seen; };
    auto integrator = make_integrator(s, 2, kRotation, {});
    Eigen::VectorXd y(2);
    y << 1, 0;
    integrator->reset(0, y);
    std::vector<int> roots;
    for (int k = 1; k <= 10; ++k) EXPECT_DOUBLE_EQ(integrator->advance(k, y, roots), k);
    EXPECT_NEAR(y[0], std::cos(10.0), 1e-8);
    EXPECT_NEAR(y[1], std::sin(10.0), 1e-8);
    EXPECT_GT(integrator->steps, 10);
    if (observe) {
      EXPECT_EQ(seen, integrator->steps);
    }
  }
}

TEST(Integrator, AdamsAndErkRefuseAPostStepHook) {
  for (const Method m : {Method::adams, Method::erk}) {
    Settings s = settings(m);
    s.post_step = [](double, double*, double*) {};
    EXPECT_THROW(make_integrator(s, 2, kRotation, {}), kanedyn::Error);
  }
  Settings rk4_without_step;
  rk4_without_step.method = Method::rk4;
  EXPECT_THROW(make_integrator(rk4_without_step, 2, kRotation, {}), kanedyn::Error);
}
