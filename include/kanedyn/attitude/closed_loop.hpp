// The closed loop plant + law as one ODE over a fixed-size state, evaluated without allocation.
#pragma once

#include "kanedyn/attitude/controllers.hpp"
#include "kanedyn/attitude/plant.hpp"

namespace kanedyn::attitude {

// [η, ε (3) of q_NB, ω_NB_B (3), filter x (3), integral ξ (3)]; unused controller states stay zero.
using StateVector = Eigen::Matrix<double, 13, 1>;
namespace slot {
constexpr int eta = 0, eps = 1, w = 4, x = 7, xi = 10;
}

inline Quaternion quaternion_of(const StateVector& s) { return {s[slot::eta], s.segment<3>(slot::eps)}; }
inline ControllerState controller_state_of(const StateVector& s) {
  return {s.segment<3>(slot::x), s.segment<3>(slot::xi)};
}
inline StateVector pack(const Quaternion& q_NB, const Eigen::Vector3d& w_NB_B, const ControllerState& c) {
  StateVector s;
  s << q_NB.eta, q_NB.eps, w_NB_B, c.x, c.xi;
  return s;
}
// Plant at q0, ω0 with the law's initial controller state.
inline StateVector initial_state(const Controller& law, const Quaternion& q0_NB, const Eigen::Vector3d& w0_NB_B) {
  return pack(q0_NB, w0_NB_B, initial_controller_state(law, q0_NB));
}

struct Evaluation {
  StateVector rate;
  Eigen::Vector3d u_B;  // applied (saturated) control torque
};

// The plant's rates at (t, s) under the applied torque u_B; the controller rows are left to the caller.
inline Evaluation plant_rate(const Plant& plant, double t, const StateVector& s, const Eigen::Vector3d& u_B,
                             PlantWorkspace& ws) {
  const Quaternion q = quaternion_of(s);
  const Eigen::Vector3d w = s.segment<3>(slot::w);
  Evaluation e;
  e.u_B = u_B;
  const Eigen::Vector3d d =
      plant.disturbance.is_constant() ? plant.disturbance.constant : disturbance_torque(plant.disturbance, t, ws);
  const RigidBody& body = plant.body;
  e.rate[slot::eta] = -0.5 * q.eps.dot(w);
  e.rate.segment<3>(slot::eps) = 0.5 * (q.eta * w + q.eps.cross(w));
  e.rate.segment<3>(slot::w) = body.J_B_inv * (e.u_B + d - w.cross(body.J_B * w));
  return e;
}

template <class Law>
[[gnu::flatten]] Evaluation closed_loop(const Plant& plant, const Law& law, double t, const StateVector& s,
                                        PlantWorkspace& ws) {
  const ControllerOutput c =
      evaluate(law, measure<Law>(t, quaternion_of(s), s.segment<3>(slot::w)), controller_state_of(s));
  Evaluation e = plant_rate(plant, t, s, saturate(plant, c.u_B), ws);
  e.rate.segment<3>(slot::x) = c.rate.x;
  e.rate.segment<3>(slot::xi) = c.rate.xi;
  return e;
}

// A sampled controller between two samples: the measurement of the last sample and the torque
// computed from it are held (zero-order hold); the controller's own states follow their ODE
// driven by the held measurement.
template <class Law>
struct Hold {
  typename Law::Measurement measurement;
  Eigen::Vector3d u_B;  // applied (saturated) torque
};
template <class Law>
Hold<Law> sample_and_hold(const Plant& plant, const Law& law, const typename Law::Measurement& m,
                          const StateVector& s) {
  return {m, saturate(plant, evaluate(law, m, controller_state_of(s)).u_B)};
}
template <class Law>
Evaluation closed_loop(const Plant& plant, const Law& law, const Hold<Law>& hold, double t, const StateVector& s,
                       PlantWorkspace& ws) {
  const ControllerOutput c = evaluate(law, hold.measurement, controller_state_of(s));
  Evaluation e = plant_rate(plant, t, s, hold.u_B, ws);
  e.rate.segment<3>(slot::x) = c.rate.x;
  e.rate.segment<3>(slot::xi) = c.rate.xi;
  return e;
}

}  // namespace kanedyn::attitude
