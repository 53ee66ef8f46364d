// The five attitude laws of docs/attitude.md. Each law declares the measurement it reads; the
// velocity-free laws read AttitudeMeasurement, which has no angular velocity in it, so a rate
// cannot reach them (tests/attitude/measurement_types_test.cpp documents this at compile time).
#pragma once

#include "kanedyn/attitude/quaternion.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <optional>
#include <string>
#include <variant>

namespace kanedyn::attitude {

// The laws regulate B onto the target (reference) frame R: they read the attitude error q_RB and
// drive it to the identity. R is at rest in N, so ω of B relative to R is w_NB_B.
// What a velocity-free controller may read: time and attitude error.
struct AttitudeMeasurement {
  double t;
  Quaternion q_RB;
};
// What a full-state controller reads.
struct FullStateMeasurement {
  double t;
  Quaternion q_RB;
  Eigen::Vector3d w_NB_B;
};

// Dynamic states of the laws: passivity filter x (y = x + b ε) and integral ξ of ε. A law uses
// only the ones it has; the others stay zero.
struct ControllerState {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();
};
struct ControllerOutput {
  Eigen::Vector3d u_B;   // commanded torque, N m
  ControllerState rate;  // d/dt of the controller state
};

// 1. u = -kp ε - kd ω
struct FullStatePd {
  using Measurement = FullStateMeasurement;
  double kp, kd;
};
// 2. u = -kp ε - kd ω - ki ξ,  dξ/dt = ε
struct FullStatePid {
  using Measurement = FullStateMeasurement;
  double kp, kd, ki;
};
// 3. y = x + b ε, dx/dt = -a y, u = -kp ε - ½ kd Gᵀ(q) y  (Lizarralde–Wen passivity filter)
struct VelocityFreePd {
  using Measurement = AttitudeMeasurement;
  double kp, kd, a, b;
};
// 4. as 3, plus -ki ξ with dξ/dt = ε  (an integral extension in the spirit of Subbarao & Akella 2004)
struct VelocityFreePi {
  using Measurement = AttitudeMeasurement;
  double kp, kd, ki, a, b;
};
// 5. as 4 with an integrator that cannot wind up: |ξ| ≤ xi_max by a smooth projection,
//    dξ/dt = ε - φ(ξ) max(0, ξ·ε) ξ / |ξ|²,  φ = max(0, (|ξ|² - ξ₀²) / (xi_max² - ξ₀²)),  ξ₀ = ½ xi_max.
//    Inside |ξ| ≤ ξ₀ it is law 4 exactly; on |ξ| = xi_max the outward rate is zero, beyond it is
//    inward (φ > 1), so a numerical overshoot is pulled back. Needs ki xi_max < kp.
struct VelocityFreePiBounded {
  using Measurement = AttitudeMeasurement;
  double kp, kd, ki, a, b, xi_max;
};
// ξ₀ / xi_max of law 5: the integral torque that law 5 reproduces exactly is ki ξ₀.
constexpr double kBoundedIntegratorInner = 0.5;

using Controller = std::variant<FullStatePd, FullStatePid, VelocityFreePd, VelocityFreePi, VelocityFreePiBounded>;

// Gᵀ(q) y = η y - ε × y
inline Eigen::Vector3d G_transpose_times(const Quaternion& q, const Eigen::Vector3d& y) {
  return q.eta * y - q.eps.cross(y);
}

inline ControllerOutput evaluate(const FullStatePd& c, const FullStateMeasurement& m, const ControllerState&) {
  return {-c.kp * m.q_RB.eps - c.kd * m.w_NB_B, {}};
}
inline ControllerOutput evaluate(const FullStatePid& c, const FullStateMeasurement& m, const ControllerState& s) {
  ControllerOutput out{-c.kp * m.q_RB.eps - c.kd * m.w_NB_B - c.ki * s.xi, {}};
  out.rate.xi = m.q_RB.eps;
  return out;
}
inline ControllerOutput evaluate(const VelocityFreePd& c, const AttitudeMeasurement& m, const ControllerState& s) {
  const Eigen::Vector3d y = s.x + c.b * m.q_RB.eps;
  ControllerOutput out{-c.kp * m.q_RB.eps - 0.5 * c.kd * G_transpose_times(m.q_RB, y), {}};
  out.rate.x = -c.a * y;
  return out;
}
inline ControllerOutput evaluate(const VelocityFreePi& c, const AttitudeMeasurement& m, const ControllerState& s) {
  const Eigen::Vector3d y = s.x + c.b * m.q_RB.eps;
  ControllerOutput out{-c.kp * m.q_RB.eps - c.ki * s.xi - 0.5 * c.kd * G_transpose_times(m.q_RB, y), {}};
  out.rate.x = -c.a * y;
  out.rate.xi = m.q_RB.eps;
  return out;
}
inline ControllerOutput evaluate(const VelocityFreePiBounded& c, const AttitudeMeasurement& m,
                                 const ControllerState& s) {
  const Eigen::Vector3d y = s.x + c.b * m.q_RB.eps;
  ControllerOutput out{-c.kp * m.q_RB.eps - c.ki * s.xi - 0.5 * c.kd * G_transpose_times(m.q_RB, y), {}};
  out.rate.x = -c.a * y;
  out.rate.xi = m.q_RB.eps;
  const double r2 = s.xi.squaredNorm(), inner2 = std::pow(kBoundedIntegratorInner * c.xi_max, 2);
  const double outward = s.xi.dot(m.q_RB.eps);
  if (r2 > inner2 && outward > 0) out.rate.xi -= (r2 - inner2) / (c.xi_max * c.xi_max - inner2) * outward / r2 * s.xi;
  return out;
}

// The only place a measurement is made from the true state: a law gets exactly its Measurement.
// The target frame R of kanedyn's scenarios is N itself (q_NR = identity), so q_RB = q_NB.
template <class Law>
typename Law::Measurement measure(double t, const Quaternion& q_NB, const Eigen::Vector3d& w_NB_B) {
  const Quaternion& q_RB = q_NB;
  if constexpr (std::is_same_v<typename Law::Measurement, AttitudeMeasurement>) return AttitudeMeasurement{t, q_RB};
  else return FullStateMeasurement{t, q_RB, w_NB_B};
}

// "full-state-pd", "full-state-pid", "velocity-free-pd", "velocity-free-pi", "velocity-free-pi-bounded".
std::string type_name(const Controller& c);
bool has_filter(const Controller& c);
bool has_integral(const Controller& c);
// The first violated gain condition, or nullopt when the gains are valid: every gain positive and
// finite; for the velocity-free PIs also a b kd / 2 > ki, and for law 5 ki xi_max < kp.
struct GainProblem {
  std::string gain;     // the offending gain's name
  std::string message;  // a sentence naming it and what was expected
};
std::optional<GainProblem> gain_problem(const Controller& c);
void validate_gains(const Controller& c);  // throws kanedyn::Error with the problem's message

// Controller state at t = 0: x(0) = -b ε(0), so that y(0) = 0; ξ(0) = 0.
ControllerState initial_controller_state(const Controller& c, const Quaternion& q0_NB);

// J_max from Routh–Hurwitz on the per-axis characteristic polynomial (docs/attitude.md):
//   full-state PID:    kd kp / ki
//   velocity-free PI (laws 4 and 5):  (a kp + ki)(a b kd / 2 - ki) / (2 a³ ki)
// nullopt for the laws that are stable for every inertia.
std::optional<double> inertia_bound_formula(const Controller& c);

}  // namespace kanedyn::attitude
