// Equilibria under a constant disturbance, and gain validation.
#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
const Matrix3d kJ = (Matrix3d() << 20, 1.2, 0.9, 1.2, 17, 1.4, 0.9, 1.4, 15).finished();
const Vector3d kD(0.005, -0.003, 0.004);

// Runs long enough for the slowest linear mode to decay by e^-30 (≈ 1e-13), so what is left is
// the equilibrium plus integration error (RK4 at h = 0.05 s on modes slower than 1/s: < 1e-12).
StateVector settle(const Controller& law) {
  Plant p{make_rigid_body(kJ), {}, std::nullopt};
  p.disturbance.constant = kD;
  const double slowest = -linearize(p.body, law).spectral_abscissa;
  const double T = std::ceil(30 / slowest);
  PlantWorkspace ws(p);
  const StateVector s0 = initial_state(law, from_axis_angle(Vector3d(1, 1, 1), 2.0), Vector3d(0.05, -0.05, 0.02));
  return simulate(p, law, s0, {Method::rk4, T, 0.05, 0, T}, ws).samples.back().s;
}
}  // namespace

TEST(Controllers, ProportionalLawsSettleAtDOverKp) {
  // Equilibrium of laws 1 and 3: ω = 0, y = 0, so u = -kp ε and u + d = 0 give ε* = d / kp exactly.
  for (const Controller& law : {Controller{FullStatePd{1, 10}}, Controller{VelocityFreePd{2, 10, 1, 1}}}) {
    const double kp = std::visit([](const auto& g) { return g.kp; }, law);
    const StateVector s = settle(law);
    EXPECT_LT((s.segment<3>(slot::eps) - kD / kp).norm(), 1e-9) << type_name(law);
    EXPECT_LT(s.segment<3>(slot::w).norm(), 1e-10) << type_name(law);
  }
}

TEST(Controllers, IntegralLawsRemoveTheSteadyStateError) {
  // Equilibrium of laws 2 and 4: dξ/dt = ε = 0, and the integral carries the disturbance,
  // -ki ξ* + d = 0, i.e. ξ* = d / ki.
  for (const Controller& law : {Controller{FullStatePid{1, 10, 0.05}}, Controller{VelocityFreePi{1, 10, 0.05, 1, 1}}}) {
    ASSERT_LT(make_rigid_body(kJ).lambda_max, *inertia_bound_formula(law));
    const StateVector s = settle(law);
    EXPECT_LT(s.segment<3>(slot::eps).norm(), 1e-9) << type_name(law);
    EXPECT_LT((s.segment<3>(slot::xi) - kD / 0.05).norm(), 1e-6)
        << type_name(law);  // ξ ~ 0.1: same 1e-8 relative margin
    EXPECT_LT(s.segment<3>(slot::w).norm(), 1e-10) << type_name(law);
  }
}

TEST(Controllers, FilterStartsAtRest) {
  // x(0) = -b ε(0) makes y(0) = x(0) + b ε(0) = 0: no torque kick from the filter at t = 0.
  const Quaternion q = from_axis_angle(Vector3d(0, 1, 0), 1.0);
  const VelocityFreePi law{1, 10, 0.05, 1, 3};
  const ControllerState c = initial_controller_state(law, q);
  EXPECT_LT((c.x + law.b * q.eps).norm(), 1e-16);
  EXPECT_EQ(c.xi, Vector3d::Zero());
  EXPECT_LT((evaluate(law, {0, q}, c).u_B + law.kp * q.eps).norm(), 1e-15);
}

TEST(Controllers, GainsAreValidated) {
  EXPECT_FALSE(gain_problem(VelocityFreePi{1, 10, 0.05, 1, 1}));
  const auto p = gain_problem(VelocityFreePd{1, -10, 1, 1});
  ASSERT_TRUE(p);
  EXPECT_EQ(p->gain, "kd");
  EXPECT_NE(p->message.find("positive"), std::string::npos) << p->message;
  EXPECT_EQ(gain_problem(FullStatePid{1, 10, 0})->gain, "ki");
  EXPECT_EQ(gain_problem(FullStatePd{std::nan(""), 1})->gain, "kp");
  // a b kd / 2 = 5: ki = 5 is on the boundary, not admissible.
  const auto q = gain_problem(VelocityFreePi{1, 10, 5, 1, 1});
  ASSERT_TRUE(q);
  EXPECT_EQ(q->gain, "ki");
  EXPECT_NE(q->message.find("a b kd / 2 = 5"), std::string::npos) << q->message;
  EXPECT_THROW(validate_gains(VelocityFreePi{1, 10, 6, 1, 1}), kanedyn::Error);
  EXPECT_NO_THROW(validate_gains(VelocityFreePi{1, 10, 4.9, 1, 1}));
}
