// Time integration of the closed loop: fixed-step RK4, or SUNDIALS CVODE (BDF, error control,
// projection onto |q| = 1). Both keep |q| = 1 and report how far it drifted before correction.
#pragma once

#include "kanedyn/attitude/closed_loop.hpp"

#include <vector>

namespace kanedyn::attitude {

enum class Method { rk4, cvode };

struct IntegratorOptions {
  Method method = Method::rk4;
  double duration = 0;      // s
  double step = 0.01;       // s, RK4
  double tolerance = 1e-9;  // relative and absolute, CVODE
  double output_step = 0;   // s between recorded samples; 0 records every RK4 step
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
  long rhs_evaluations = 0;
};

Trajectory simulate_rk4(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                 PlantWorkspace& ws);
Trajectory simulate_cvode(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                   PlantWorkspace& ws);

inline Trajectory simulate(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                    PlantWorkspace& ws) {
  return o.method == Method::rk4 ? simulate_rk4(plant, law, s0, o, ws) : simulate_cvode(plant, law, s0, o, ws);
}

}  // namespace kanedyn::attitude
