// Metrics on a run with known answers, and two integrators agreeing on the integrals.
#include "kanedyn/attitude/metrics.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace kanedyn::attitude;
using Eigen::Vector3d;

TEST(Metrics, SettlingTimeOnAKnownHistory) {
  // Principal angle 10°, 8°, ..., 2°, then 0 from t = 5 s on; band 0.5°: settled at t = 5 s.
  Trajectory r;
  for (int k = 0; k <= 20; ++k) {
    const double deg = std::max(0.0, 10.0 * (1 - k / 5.0));
    r.samples.push_back({double(k),
                         pack(from_axis_angle(Vector3d::UnitZ(), deg * std::numbers::pi / 180), Vector3d::Zero(), {}),
                         Vector3d::Zero()});
  }
  Metrics m = compute_metrics(r, {0.5, 1e-4});
  ASSERT_TRUE(m.settling_time);
  EXPECT_EQ(*m.settling_time, 5);
  EXPECT_NEAR(m.steady_state_error_deg, 0, 1e-12);
  // A rate above the threshold at the end: not settled.
  r.samples.back().s[slot::w] = 1e-3;
  EXPECT_FALSE(compute_metrics(r, {0.5, 1e-4}).settling_time);
  // Settling only in the last 10 % of the run is not reported as settled.
  r.samples.back().s[slot::w] = 0;
  r.samples[19].s = pack(from_axis_angle(Vector3d::UnitZ(), 0.1), Vector3d::Zero(), {});
  EXPECT_FALSE(compute_metrics(r, {0.5, 1e-4}).settling_time);
}

TEST(Metrics, PeakTorqueAndEffortAgreeBetweenIntegrators) {
  // ∫|u| dt by RK4's trapezoid over fixed steps and by CVODE's over its own adaptive steps: both
  // are second-order quadratures of the same integral (error ~ h² |u''| T / 12 ≈ 1e-6 relative).
  const Plant p{
      make_rigid_body((Eigen::Matrix3d() << 20, 1.2, 0.9, 1.2, 17, 1.4, 0.9, 1.4, 15).finished()), {}, std::nullopt};
  const VelocityFreePi law{1, 10, 0.05, 1, 1};
  const StateVector s0 = initial_state(law, from_axis_angle(Vector3d(1, 1, 1), 2.0), Vector3d(0.05, -0.05, 0.02));
  PlantWorkspace ws(p);
  const Trajectory a = simulate(p, law, s0, {Method::rk4, 100, 0.01, 0, 1}, ws);
  const Trajectory b = simulate(p, law, s0, {Method::bdf, 100, 0.01, 1e-10, 1}, ws);
  EXPECT_NEAR(a.effort / b.effort, 1, 1e-4);
  EXPECT_NEAR(a.peak_torque / b.peak_torque, 1, 1e-4);
  // At t = 0, y = 0 and ξ = 0, so u(0) = -kp ε(0): the peak is at least kp max|ε_i(0)| = sin(1)/√3.
  EXPECT_GE(a.peak_torque, std::sin(1.0) / std::sqrt(3.0) - 1e-15);
}
