// The integrator a run uses when its model names none (dynamics::default_method): the damping rate
// it is decided by, against closed forms, and the choice it makes; a named method is kept.
#include "kanedyn/dynamics/choose_method.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

using namespace kanedyn;

// A particle of mass m in the plane with linear drag c1 along x and c2 along y, gravity along -y,
// and a spring of stiffness k to the origin: u' = -(c / m) u - (k / m) q - g e_y. du'/du = -diag(c1,
// c2) / m at any configuration, so the damping rate is max(c1, c2) / m exactly.
std::string particle(double c1, double c2, const std::string& integrator = "", double output = 0.01) {
  return "kanedyn: 1\nparameters: {m: 2.0, g: 9.81, k: 3.0, c1: " + std::to_string(c1) + ", c2: " + std::to_string(c2) +
         R"(}
coordinates: [x, y]
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [x, y, 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
  forces: [{point: P, force: ["-c1*u1 - k*x", "-c2*u2 - k*y", 0], frame: N}]
state:
  coordinates: {x: 0.3, y: -0.2}
  speeds: {u1: 1, u2: -2}
simulate: {duration: 1, output: )" +
         std::to_string(output) + (integrator.empty() ? "" : ", integrator: " + integrator) + "}\n";
}

double rate_of(const CompiledModel& m) {
  const dynamics::Equations& eq = m.equations();
  dynamics::DynamicsWorkspace ws(eq);
  const kane::State s = dynamics::initial_state(eq, ws);
  Eigen::VectorXd y(eq.state_size());
  y << s.q, s.u;
  return dynamics::damping_rate(eq, ws, s.t, y);
}

TEST(MethodChoice, TheDampingRateIsTheDragOverTheMass) {
  // Central differences of a linear function: exact to round-off (~1e-11 relative).
  EXPECT_NEAR(rate_of(loads(particle(5, 1), "p.yaml")), 2.5, 1e-9);
  EXPECT_NEAR(rate_of(loads(particle(1, 40), "p.yaml")), 20, 1e-8);
  // Undamped: the spring and gravity act through q only, so du'/du = 0.
  EXPECT_NEAR(rate_of(loads(particle(0, 0), "p.yaml")), 0, 1e-9);
}

TEST(MethodChoice, TheDampingRateOfAChainIgnoresItsVelocityTerms) {
  // A pendulum chain released with speeds: its Coriolis and centripetal terms are quadratic in u,
  // so they drop out at u = 0 and an undamped chain has no damping rate, whatever its speed.
  const std::string yaml = R"(kanedyn: 1
parameters: {l: 1.0, m: 1.0, g: 9.81}
coordinates: [q1, q2]
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: q2}}
points:
  O: {fixed_in: N}
  P: {from: O, position: [l, 0, 0], frame: A}
  Q: {from: P, position: [l, 0, 0], frame: B}
particles: {P: {mass: m}, Q: {mass: m}}
loads: {gravity: [0, -g, 0]}
state: {coordinates: {q1: 0.3, q2: 1.1}, speeds: {u1: 4, u2: -7}}
simulate: {duration: 1}
)";
  EXPECT_NEAR(rate_of(loads(yaml, "chain.yaml")), 0, 1e-7);
}

TEST(MethodChoice, StiffDampingChoosesBdfAndTheRestAdams) {
  // sigma * output against 100: drag 2.5 / s with output 0.01 (0.025) is not stiff; 2e5 / s (2000)
  // is. A model's own method is kept either way.
  EXPECT_EQ(simulate(loads(particle(5, 1), "p.yaml")).method, integrate::Method::adams);
  EXPECT_EQ(simulate(loads(particle(4e5, 1), "p.yaml")).method, integrate::Method::bdf);
  EXPECT_EQ(simulate(loads(particle(4e5, 1, "{method: erk}"), "p.yaml")).method, integrate::Method::erk);
  EXPECT_EQ(simulate(loads(particle(5, 1, "{method: bdf}"), "p.yaml")).method, integrate::Method::bdf);
  // The threshold scales with the output interval: drag 2.5 / s is stiff for output 100 s
  // (a mode that has decayed e^-250-fold within one sample).
  EXPECT_EQ(simulate(loads(particle(5, 1, "", 100), "p.yaml")).method, integrate::Method::bdf);
}

TEST(MethodChoice, BothChoicesFollowTheClosedFormOfTheDampedParticle) {
  // x'' = -(c/m) x' - (k/m) x, uncoupled from y: underdamped, x(T) in closed form. With c2 = 1 the
  // model is not stiff (adams), with c2 = 4e5 its y motion is (bdf); both must give x(T).
  const double m = 2, k = 3, c = 1;  // zeta = c / (2 sqrt(k m)) = 0.20
  const double a = c / (2 * m), w = std::sqrt(k / m - a * a);
  const double x0 = 0.3, v0 = 1, T = 1;
  const double x_T = std::exp(-a * T) * (x0 * std::cos(w * T) + (v0 + a * x0) / w * std::sin(w * T));
  for (const double c2 : {1.0, 4e5}) {  // adams, then bdf
    const dynamics::Result r = simulate(loads(particle(c, c2, "{rtol: 1e-10, atol: 1e-12}"), "p.yaml"));
    // rtol 1e-10 over a second of smooth motion: the global error is a few 1e-10.
    EXPECT_EQ(r.method, c2 > 1 ? integrate::Method::bdf : integrate::Method::adams);
    EXPECT_NEAR(r.final.q[0], x_T, 1e-8) << c2;
  }
}

}  // namespace
