// Continuous and intermittent motion against truths: closed-form periods and precession rates,
// two coordinate choices of one mechanism, conservation laws, the geometric series of a bouncing
// ball and the rimless wheel's limit cycle.
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace {

using namespace kanedyn;

const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";
const std::string kData = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/dynamics/";

struct SimRun {
  CompiledModel model;
  const dynamics::Equations* eq;
  dynamics::Result result;
};

SimRun run(const std::string& path, const io::Overrides& overrides = {}) {
  SimRun r{load(path, overrides), nullptr, {}};
  r.eq = &r.model.equations();
  r.result = simulate(r.model);
  return r;
}

// The example with its `method: bdf` replaced by another method at the same tolerances.
SimRun run_with(const std::string& path, const std::string& method) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string from = "method: bdf";
  yaml.replace(yaml.find(from), from.size(), "method: " + method);
  SimRun r{loads(yaml, path), nullptr, {}};
  r.eq = &r.model.equations();
  r.result = simulate(r.model);
  EXPECT_EQ(r.result.method, method == "erk"     ? integrate::Method::erk
                             : method == "adams" ? integrate::Method::adams
                                                 : integrate::Method::bdf);
  return r;
}

// The examples' truths hold for CVODE's BDF (the examples' own method), CVODE's Adams (the
// default for non-stiff models) and ARKODE's explicit Runge–Kutta.
class ByMethod : public ::testing::TestWithParam<std::string> {};
INSTANTIATE_TEST_SUITE_P(Methods, ByMethod, ::testing::Values("bdf", "adams", "erk"));

std::vector<const dynamics::EventRecord*> events(const dynamics::Result& r, const std::string& kind) {
  std::vector<const dynamics::EventRecord*> out;
  for (const auto& e : r.events)
    if (e.kind == kind) out.push_back(&e);
  return out;
}

// Complete elliptic integral of the first kind by the arithmetic-geometric mean:
// K(k) = pi / (2 AGM(1, sqrt(1 - k^2))), converging quadratically.
double elliptic_K(double k) {
  double a = 1, b = std::sqrt(1 - k * k);
  while (std::abs(a - b) > 1e-16 * a) {
    const double m = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = m;
  }
  return M_PI / (2 * a);
}

TEST(Dynamics, PendulumPeriodIsTheCompleteEllipticIntegral) {
  const SimRun r = run(kExamples + "pendulum.yaml");
  const auto up = events(r.result, "crossing");
  ASSERT_GE(up.size(), 2u);
  const double theta0 = 2.5, l = 1.0, g = 9.81;
  const double period = 4 * std::sqrt(l / g) * elliptic_K(std::sin(theta0 / 2));
  // rtol 1e-12 over three periods and CVODE's root location (~1e-14 s) give ~1e-10; 1e-8 is the issue's bar.
  for (std::size_t i = 1; i < up.size(); ++i)
    EXPECT_NEAR((up[i]->time - up[i - 1]->time) / period, 1.0, 1e-8) << "period " << i;
  // Energy conserved to the integrator tolerance (rtol 1e-12, ~1000 steps per period): 1e-9 relative.
  EXPECT_NEAR(r.result.energy_final / r.result.energy_initial, 1.0, 1e-9);
}

TEST_P(ByMethod, FourBarNonminimalAndMinimalCoordinatesAgree) {
  const SimRun full = run_with(kExamples + "fourbar_gravity.yaml", GetParam());
  const SimRun minimal = run(kData + "fourbar_gravity_minimal.yaml");
  ASSERT_EQ(full.result.samples.size(), minimal.result.samples.size());
  double worst = 0;
  for (std::size_t i = 0; i < full.result.samples.size(); ++i) {
    ASSERT_EQ(full.result.samples[i].t, minimal.result.samples[i].t);
    worst = std::max(worst, std::abs(full.result.samples[i].q[0] - minimal.result.samples[i].q[0]));
  }
  // Two independent integrations at rtol 1e-12 of a mechanism swinging ~10 times: each is accurate
  // to ~1e-10, so their q1 histories agree well within the issue's 1e-8.
  EXPECT_LT(worst, 1e-8);
  // The motion is not trivial: q1 swings by more than a radian.
  double lo = 1e9, hi = -1e9;
  for (const auto& s : full.result.samples) lo = std::min(lo, s.q[0]), hi = std::max(hi, s.q[0]);
  EXPECT_GT(hi - lo, 1.0);
  for (const SimRun* r : {&full, &minimal}) {
    double drift = 0;
    for (const auto& s : r->result.samples) drift = std::max(drift, std::abs(s.energy - r->result.energy_initial));
    // Conservative: energy is constant up to the integration error, rtol 1e-12 over 1e4 steps.
    EXPECT_LT(drift, 1e-9 * std::max(1.0, std::abs(r->result.energy_initial)));
  }
  EXPECT_LT(full.result.max_constraint_residual, 1e-10);
}

TEST_P(ByMethod, BouncingBallApexRatioAndRestTime) {
  const SimRun r = run_with(kExamples + "bouncing_ball.yaml", GetParam());
  const double e = 0.8, g = 9.81, h0 = 1.0, rest_speed = 0.01;
  const auto apex = events(r.result, "crossing");
  ASSERT_GE(apex.size(), 6u);
  // Each apex height is e^2 times the previous one (rtol 1e-10; heights >= 0.1 m for these five).
  for (std::size_t i = 1; i < 6; ++i) EXPECT_NEAR(apex[i]->q[0] / apex[i - 1]->q[0], e * e, 1e-8) << i;
  EXPECT_NEAR(apex[0]->q[0], e * e * h0, 1e-8);

  // Impact k (k = 1, 2, ...) at speed v_k = e^(k-1) v1; the ball rests at the first impact whose
  // rebound e v_k would be slower than rest_speed. Times from the series of flight times 2 e v_k / g.
  const double v1 = std::sqrt(2 * g * h0);
  double t = std::sqrt(2 * h0 / g), v = v1;
  int impacts = 0;
  while (e * v >= rest_speed) t += 2 * e * v / g, v *= e, ++impacts;
  const auto hits = events(r.result, "impact");
  const auto rest = events(r.result, "rest");
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_EQ(static_cast<int>(hits.size()), impacts);
  // Root location and rtol 1e-10 over ~30 flights: 1e-8 s.
  EXPECT_NEAR(rest[0]->time, t, 1e-8);
  // The infinite series would end later by the flights that were cut: at most 2 rest_speed / (g (1 - e)).
  const double t_inf = std::sqrt(2 * h0 / g) + 2 * e * v1 / (g * (1 - e));
  EXPECT_GT(rest[0]->time, t_inf - 2 * rest_speed / (g * (1 - e)));
  EXPECT_LT(rest[0]->time, t_inf);
  // Then the run goes on with the ball on the floor.
  EXPECT_DOUBLE_EQ(r.result.final.t, 6.0);
  EXPECT_NEAR(r.result.final.q[0], 0.0, 1e-12);
  EXPECT_NEAR(r.result.final.u[0], 0.0, 1e-12);
  EXPECT_TRUE(events(r.result, "release").empty());
}

// H = R(q) J w with R from the Euler parameters.
Eigen::Vector3d angular_momentum(const dynamics::Sample& s, const Eigen::Vector3d& J) {
  const Eigen::Quaterniond q(s.q[0], s.q[1], s.q[2], s.q[3]);
  return q.toRotationMatrix() * J.cwiseProduct(s.u);
}

TEST(Dynamics, TorqueFreeBodyConservesEnergyAndAngularMomentum) {
  const SimRun r = run(kExamples + "spinning_body.yaml");
  const Eigen::Vector3d J(1, 2, 3);
  const Eigen::Vector3d H0 = angular_momentum(r.result.samples.front(), J);
  double dH = 0, dE = 0;
  for (const auto& s : r.result.samples) {
    dH = std::max(dH, (angular_momentum(s, J) - H0).norm());
    dE = std::max(dE, std::abs(s.energy - r.result.energy_initial));
  }
  // rtol 1e-11 over 20 s (a few thousand steps): drift ~1e-9; the body tumbles (w2 about the middle axis).
  EXPECT_LT(dH / H0.norm(), 1e-8);
  EXPECT_LT(dE / r.result.energy_initial, 1e-8);
}

TEST(Dynamics, AxisymmetricBodyPrecessesAtTheClosedFormRate) {
  const SimRun r = run(kExamples + "spinning_body.yaml", {{"I2", 1.0}, {"I3", 1.8}});  // I1 = I2 = 1, I3 = 1.8
  // Euler: (w1 + i w2)' = i lambda (w1 + i w2), lambda = (I3 - I1)/I1 w3, w3 constant.
  const double w10 = 0.3, w20 = 1.0, w3 = 0.4, lambda = (1.8 - 1.0) / 1.0 * w3;
  double worst = 0;
  for (const auto& s : r.result.samples) {
    const double c = std::cos(lambda * s.t), sn = std::sin(lambda * s.t);
    worst = std::max({worst, std::abs(s.u[0] - (w10 * c - w20 * sn)), std::abs(s.u[1] - (w10 * sn + w20 * c)),
                      std::abs(s.u[2] - w3)});
  }
  // rtol 1e-11 over 20 s, ~2.5 precession periods.
  EXPECT_LT(worst, 1e-8);
}

TEST(Dynamics, DerivedEquationsOfARigidBodyAreEulers) {
  const std::string yaml = R"(
kanedyn: 1
parameters: {I1: 1.3, I2: 2.1, I3: 2.9, I12: 0.1, I23: -0.2, I31: 0.15}
coordinates: [e0, e1, e2, e3]
speeds: [w1, w2, w3]
kinematics:
  e0': -(e1*w1 + e2*w2 + e3*w3)/2
  e1': (e0*w1 + e2*w3 - e3*w2)/2
  e2': (e0*w2 + e3*w1 - e1*w3)/2
  e3': (e0*w3 + e1*w2 - e2*w1)/2
frames:
  N: inertial
  B: {parent: N, rotation: {quaternion: [e0, e1, e2, e3]}}
points:
  O: {fixed_in: N}
bodies:
  body: {frame: B, mass_center: O, mass: 1, inertia: [I1, I2, I3, I12, I23, I31]}
loads:
  torques: [{body: body, torque: ["0.1 + w1*e2", -0.2, "0.3*t"], frame: B}]
simulate: {duration: 1}
)";
  const CompiledModel m = loads(yaml, "euler.yaml");
  const dynamics::Equations& eq = m.equations();
  dynamics::DynamicsWorkspace ws(eq);
  Eigen::Matrix3d J;
  J << 1.3, 0.1, 0.15, 0.1, 2.1, -0.2, 0.15, -0.2, 2.9;
  std::srand(7);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector4d q = Eigen::Vector4d::Random().normalized();
    const Eigen::Vector3d w = Eigen::Vector3d::Random() * 2;
    const double t = 0.3 * trial;
    Eigen::VectorXd y(7), yd(7);
    y << q, w;
    dynamics::evaluate_rhs(eq, ws, t, y.data(), yd.data());
    const Eigen::Vector3d T(0.1 + w[0] * q[2], -0.2, 0.3 * t);
    const Eigen::Vector3d euler = J.ldlt().solve(T - w.cross(J * w));
    // Both sides are a handful of floating-point operations on O(1) numbers.
    EXPECT_LT((yd.tail(3) - euler).norm(), 1e-12) << trial;
    EXPECT_LT((ws.kin.Q - J).norm(), 1e-12);
    EXPECT_LT((ws.out.segment(eq.L_offset(), 3) - w.cross(J * w)).norm(), 1e-12);
  }
}

// Angular momentum about the shoulder of the two uniform links of examples/arm_lock.yaml.
double shoulder_momentum(const Eigen::VectorXd& q, const Eigen::VectorXd& u) {
  const double l1 = 1.0, l2 = 0.8, m1 = 2.0, m2 = 1.5, I1 = m1 * l1 * l1 / 12, I2 = m2 * l2 * l2 / 12;
  const double c1 = std::cos(q[0]), s1 = std::sin(q[0]), c12 = std::cos(q[0] + q[1]), s12 = std::sin(q[0] + q[1]);
  const Eigen::Vector2d g1(l1 / 2 * c1, l1 / 2 * s1), v1 = l1 / 2 * u[0] * Eigen::Vector2d(-s1, c1);
  const Eigen::Vector2d g2 = 2 * g1 + l2 / 2 * Eigen::Vector2d(c12, s12);
  const Eigen::Vector2d v2 = 2 * v1 + l2 / 2 * (u[0] + u[1]) * Eigen::Vector2d(-s12, c12);
  auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a[0] * b[1] - a[1] * b[0]; };
  return I1 * u[0] + m1 * cross(g1, v1) + I2 * (u[0] + u[1]) + m2 * cross(g2, v2);
}

TEST(Dynamics, ElbowLockConservesAngularMomentumAboutTheShoulder) {
  const SimRun r = run(kExamples + "arm_lock.yaml");
  const auto lock = events(r.result, "activate");
  ASSERT_EQ(lock.size(), 1u);
  const auto& e = *lock[0];
  const double H_before = shoulder_momentum(e.q, e.u_before), H_after = shoulder_momentum(e.q, e.u_after);
  // The lock impulse is internal; its moment about O vanishes: equal to round-off.
  EXPECT_NEAR(H_after, H_before, 1e-12 * std::abs(H_before));
  EXPECT_NEAR(e.q[1], 0.5, 1e-10);                    // at the lock angle (root location)
  EXPECT_NEAR(e.u_after[1], 0.0, 1e-12);              // the elbow stops
  EXPECT_GT(e.energy_before - e.energy_after, 1e-3);  // a plastic latch dissipates
  double drift = 0;
  for (const auto& s : r.result.samples) drift = std::max(drift, std::abs(shoulder_momentum(s.q, s.u) - H_before));
  // Free in the plane otherwise: conserved to the integrator tolerance (rtol 1e-11).
  EXPECT_LT(drift, 1e-8 * std::abs(H_before));
  EXPECT_NEAR(r.result.final.q[1], 0.5, 1e-10);  // stays locked (projection keeps the residual down)
}

TEST_P(ByMethod, RimlessWheelReachesTheClosedFormLimitCycle) {
  const SimRun r = run_with(kExamples + "rimless_wheel.yaml", GetParam());
  const double n = 8, a = M_PI / n, l = 1, m = 1, I = 0.1, g = 9.81, gam = 0.1;
  const double eta = (m * l * l * std::cos(2 * a) + I) / (m * l * l + I);
  const double w_minus = std::sqrt(4 * m * g * l * std::sin(a) * std::sin(gam) / ((m * l * l + I) * (1 - eta * eta)));
  const double w_plus = eta * w_minus;
  const auto strikes = events(r.result, "activate");
  ASSERT_GT(strikes.size(), 40u);
  for (const auto* s : strikes) {
    // Each strike: angular momentum about the new foot conserved, so w+ = eta w-.
    EXPECT_NEAR(s->u_after[2] / s->u_before[2], eta, 1e-10) << s->time;
  }
  // The error shrinks by ~eta^2 = 0.54 per step: after 40 steps only the integration error (rtol 1e-10) is left.
  for (std::size_t i = strikes.size() - 5; i < strikes.size(); ++i) {
    EXPECT_NEAR(-strikes[i]->u_after[2], w_plus, 1e-7 * w_plus);
    EXPECT_NEAR(-strikes[i]->u_before[2], w_minus, 1e-7 * w_minus);
  }
  // It started away from the cycle.
  EXPECT_GT(std::abs(-strikes[0]->u_after[2] - w_plus), 0.05);
  // BDF projects after every step; Adams and ERK only at the samples, so one output interval's
  // drift remains, the integration error at rtol 1e-10 of coordinates of order 1.
  EXPECT_LT(r.result.max_constraint_residual, GetParam() == "bdf" ? 1e-10 : 1e-9);
}

TEST(Dynamics, IntegratorsAgreeOnThePendulum) {
  const SimRun bdf = run(kExamples + "pendulum.yaml");
  // Adams, ERK and RK4 (step 1e-3: error ~ h^4 = 1e-12 per unit time) on the same model.
  const std::string pendulum = kExamples + "pendulum.yaml";
  for (const char* method : {"adams", "erk", "rk4"}) {
    std::ifstream in(pendulum);
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    const std::string from = "{method: bdf, rtol: 1e-12, atol: 1e-12}";
    yaml.replace(yaml.find(from), from.size(),
                 std::string(method) == "rk4" ? "{method: rk4, step: 1e-3}"
                                              : "{method: " + std::string(method) + ", rtol: 1e-12, atol: 1e-12}");
    const dynamics::Result other = simulate(loads(yaml, "pendulum.yaml"));
    ASSERT_EQ(other.samples.size(), bdf.result.samples.size()) << method;
    double worst = 0;
    for (std::size_t i = 0; i < other.samples.size(); ++i)
      worst = std::max(worst, std::abs(other.samples[i].q[0] - bdf.result.samples[i].q[0]));
    // Adams and ERK at rtol 1e-12 and RK4 at h = 1e-3 over 10 s resolve the angle to ~1e-9.
    EXPECT_LT(worst, 1e-7) << method;
    const auto a = events(other, "crossing"), b = events(bdf.result, "crossing");
    ASSERT_EQ(a.size(), b.size()) << method;
    for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i]->time, b[i]->time, 1e-8) << method;
  }
}

}  // namespace
