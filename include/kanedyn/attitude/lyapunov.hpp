// The Lyapunov function of the velocity-free PD (law 3), for d = 0:
//   V = ½ ωᵀ J ω + 2 kp (1 - η) + (kd / 2b) yᵀ y,   dV/dt = -(kd a / b) |y|² ≤ 0.
#pragma once

#include "kanedyn/attitude/closed_loop.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <vector>

namespace kanedyn::attitude {

double lyapunov(const RigidBody& body, const VelocityFreePd& law, const StateVector& s);
// The analytic dV/dt along solutions with d = 0 and no saturation.
double lyapunov_rate(const VelocityFreePd& law, const StateVector& s);

struct LyapunovCheck {
  std::vector<double> V;  // at each sample of the run
  double max_increase;    // max_k V[k+1] - V[k] (≤ 0 when V never increases)
  bool nonincreasing;     // max_increase ≤ tolerance
};
// tolerance: the integration error allowed per sample interval, in the units of V.
LyapunovCheck check_lyapunov(const RigidBody& body, const VelocityFreePd& law, const Trajectory& run, double tolerance);

}  // namespace kanedyn::attitude
