// Time integration of the closed loop on kanedyn's integrator layer (kanedyn/integrate):
// fixed-step RK4 renormalizing q after every step, or CVODE BDF (error control, CVODE's projection
// onto |q| = 1). Both report how far |q| drifted before correction.
#pragma once

#include "kanedyn/attitude/closed_loop.hpp"
#include "kanedyn/integrate/integrator.hpp"

#include <vector>

namespace kanedyn::attitude {

// rk4 or bdf; adams is refused (CVODE projects onto |q| = 1 only with BDF).
using integrate::Method;

struct IntegratorOptions {
  Method method = Method::rk4;
  double duration = 0;      // s
  double step = 0.01;       // s, RK4
  double tolerance = 1e-9;  // relative and absolute, CVODE
  double output_step = 0;   // s between recorded samples; 0: every RK4 step, duration / 1000 for CVODE
};

struct Sample {
  double t;
  StateVector s;
  Eigen::Vector3d u_B;  // applied torque
};

struct Trajectory {
  std::vector<Sample> samples;  // t = 0, every output_step, and t = duration
  double peak_torque = 0;       // max over steps of max_i |u_i|, N m
  double effort = 0;            // ∫ |u| dt (trapezoid over integrator steps), N m s
  double max_norm_drift = 0;    // max over steps of | |q| - 1 | before renormalization
  long steps = 0;
  long rhs_evaluations = 0;  // closed-loop right-hand sides the integrator asked for
};

Trajectory simulate(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                    PlantWorkspace& ws);

}  // namespace kanedyn::attitude
