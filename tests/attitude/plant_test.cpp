// The plant and the integrators: invariants of torque-free motion, order of RK4, CVODE agreement,
// |q| kept at 1, disturbances and saturation.
#include "kanedyn/attitude/simulate.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
const Matrix3d kJ = (Matrix3d() << 20, 1.2, 0.9, 1.2, 17, 1.4, 0.9, 1.4, 15).finished();
const FullStatePd kTorqueFree{0, 0};  // u = 0

Plant free_plant() { return {make_rigid_body(kJ), {}, std::nullopt}; }
StateVector tumbling() {
  return initial_state(kTorqueFree, from_axis_angle(Vector3d(1, 2, 3), 0.7), Vector3d(0.3, -0.2, 0.5));
}
double energy(const StateVector& s) {
  const Vector3d w = s.segment<3>(slot::w);
  return 0.5 * w.dot(kJ * w);
}
Vector3d momentum_N(const StateVector& s) {  // H_N = R_NB J ω_B: constant without torque
  return rotation_matrix(quaternion_of(s)) * kJ * s.segment<3>(slot::w);
}
Trajectory run(const Plant& p, const Controller& c, const StateVector& s0, IntegratorOptions o) {
  PlantWorkspace ws(p);
  return simulate(p, c, s0, o, ws);
}
}  // namespace

TEST(Plant, TorqueFreeRk4ConservesEnergyAndInertialMomentum) {
  const Plant p = free_plant();
  const StateVector s0 = tumbling();
  const Trajectory r = run(p, kTorqueFree, s0, {Method::rk4, 100, 0.01, 0, 1.0});
  // RK4's global error is ~ C h⁴ T; with |ω| h ≈ 0.006 that is far below 1e-10 relative: the bound
  // leaves margin for roundoff accumulated over 10⁴ steps (~1e-12).
  for (const Sample& s : r.samples) {
    EXPECT_NEAR(energy(s.s) / energy(s0), 1, 1e-10);
    EXPECT_LT((momentum_N(s.s) - momentum_N(s0)).norm() / momentum_N(s0).norm(), 1e-10);
    EXPECT_NEAR(quaternion_of(s.s).eps.squaredNorm() + s.s[0] * s.s[0], 1, 1e-15);
  }
  // The drift corrected by renormalization is reported: nonzero, of the order of the local error.
  EXPECT_GT(r.max_norm_drift, 0);
  EXPECT_LT(r.max_norm_drift, 1e-10);
}

TEST(Plant, Rk4ConvergesAtFourthOrder) {
  // Richardson estimate without a reference solution: with y_h = y + C h⁴ + O(h⁵),
  // |y_h - y_h/2| / |y_h/2 - y_h/4| = 2⁴ = 16, i.e. order log2(ratio) = 4.
  const Plant p = free_plant();
  const StateVector s0 = tumbling();
  auto final_state = [&](double h) { return run(p, kTorqueFree, s0, {Method::rk4, 20, h, 0, 20}).samples.back().s; };
  const StateVector y1 = final_state(0.4), y2 = final_state(0.2), y3 = final_state(0.1);
  const double order = std::log2((y1 - y2).norm() / (y2 - y3).norm());
  EXPECT_NEAR(order, 4, 0.2);
}

TEST(Plant, CvodeConservesInvariantsAndAgreesWithRk4) {
  const Plant p = free_plant();
  const StateVector s0 = tumbling();
  const Trajectory c = run(p, kTorqueFree, s0, {Method::bdf, 100, 0.01, 1e-10, 1.0});
  // Local error control at 1e-10 over a few thousand steps: 1e-7 relative is a conservative bound
  // on the accumulated error (the measured figure is ~1e-9).
  for (const Sample& s : c.samples) {
    EXPECT_NEAR(energy(s.s) / energy(s0), 1, 1e-7);
    EXPECT_LT((momentum_N(s.s) - momentum_N(s0)).norm() / momentum_N(s0).norm(), 1e-7);
  }
  EXPECT_GT(c.max_norm_drift, 0);  // projection happened and was measured
  EXPECT_LT(c.max_norm_drift, 1e-8);
  // Two independent integrators reach the same final state (RK4 error ~1e-11, CVODE ~1e-8).
  const Trajectory r = run(p, kTorqueFree, s0, {Method::rk4, 100, 0.005, 0, 1.0});
  ASSERT_EQ(r.samples.size(), c.samples.size());
  EXPECT_NEAR(r.samples.back().t, 100, 1e-12);
  EXPECT_LT((r.samples.back().s - c.samples.back().s).norm(), 1e-6);
  EXPECT_LT((r.samples[37].s - c.samples[37].s).norm(), 1e-6);  // interpolated sample at t = 37 s
}

TEST(Plant, DisturbanceFormsAgree) {
  // d = 0.01 sin(0.3 t + φ) given as a sinusoid and as an expression in t: same torque.
  Disturbance sine;
  sine.amplitude = Vector3d(0.01, 0.02, 0);
  sine.frequency = 0.3;
  sine.phase = Vector3d(0.2, 0, 0);
  Disturbance expr;
  expr.expression = compile_disturbance({"0.01*sin(0.3*t + 0.2)", "0.02*sin(0.3*t)", "0"}, {});
  const Plant ps{make_rigid_body(kJ), sine, std::nullopt}, pe{make_rigid_body(kJ), expr, std::nullopt};
  PlantWorkspace ws_s(ps), ws_e(pe);
  for (double t = 0; t < 50; t += 0.7)
    EXPECT_LT((disturbance_torque(sine, t, ws_s) - disturbance_torque(expr, t, ws_e)).norm(), 1e-15) << t;
  EXPECT_FALSE(expr.is_constant());
  // An unknown name in an expression is an error naming it.
  try {
    compile_disturbance({"0.01*sin(omega*t)", "0", "0"}, {});
    FAIL();
  } catch (const kanedyn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("omega"), std::string::npos) << e.what();
  }
}

TEST(Plant, SaturationLimitsEachAxis) {
  Plant p = free_plant();
  p.torque_limit_B = Vector3d(0.01, 0.02, 0.03);
  const FullStatePd pd{5, 50};
  const Trajectory r = run(p, pd, initial_state(pd, from_axis_angle(Vector3d(1, 1, 1), 2.0), Vector3d::Zero()),
                           {Method::rk4, 50, 0.01, 0, 0.5});
  for (const Sample& s : r.samples)
    for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(s.u_B[i]), (*p.torque_limit_B)[i]);
  // Unsaturated, u(0) = -kp ε(0) would be 5 sin(1)/√3 ≈ 2.4 N m per axis: the limit is reached.
  EXPECT_DOUBLE_EQ(r.peak_torque, 0.03);
}

TEST(Plant, InertiaIsValidated) {
  Matrix3d asym = kJ;
  asym(0, 1) += 0.1;
  EXPECT_THROW(make_rigid_body(asym), kanedyn::Error);
  try {
    make_rigid_body(Eigen::Vector3d(1, 2, -3).asDiagonal());
    FAIL();
  } catch (const kanedyn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("positive definite"), std::string::npos) << e.what();
  }
  EXPECT_NEAR(make_rigid_body(kJ).lambda_max, Eigen::SelfAdjointEigenSolver<Matrix3d>(kJ).eigenvalues()[2], 1e-12);
}
