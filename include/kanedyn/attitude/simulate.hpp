// Time integration of the closed loop on kanedyn's integrator layer (kanedyn/integrate):
// fixed-step RK4 renormalizing q after every step, or CVODE BDF (error control, CVODE's projection
// onto |q| = 1). Both report how far |q| drifted before correction.
#pragma once

#include "kanedyn/attitude/closed_loop.hpp"
#include "kanedyn/integrate/integrator.hpp"

#include <cstdint>
#include <vector>

namespace kanedyn::attitude {

// rk4 or bdf; adams is refused (CVODE projects onto |q| = 1 only with BDF).
using integrate::Method;

// A digital controller (docs/attitude.md, "Flight hardware"): at t_k = k / rate it reads the
// attitude through a star tracker whose error is a small random rotation (each component Gaussian,
// 1σ = noise, independent between samples), computes the torque and holds it until t_k+1 (zero-order
// hold); its own states (filter, integral) follow their ODE driven by the held measurement (the
// ZOH equivalent of the continuous law). The plant is integrated continuously in between.
struct Sampling {
  double rate = 0;         // Hz; 0: the continuous law, read without noise
  double noise = 0;        // rad, 1σ per axis of the measured attitude's error rotation
  std::uint64_t seed = 1;  // of the noise sequence
  bool sampled() const { return rate > 0; }
};

struct IntegratorOptions {
  Method method = Method::rk4;
  double duration = 0;      // s
  double step = 0.01;       // s, RK4
  double tolerance = 1e-9;  // relative and absolute, CVODE
  double output_step = 0;   // s between recorded samples; 0: every RK4 step, duration / 1000 for CVODE
  Sampling sampling = {};   // continuous by default
};

struct Sample {
  double t;
  StateVector s;
  Eigen::Vector3d u_B;  // applied torque
};

struct Trajectory {
  std::vector<Sample> samples;  // t = 0, every output_step (sampled: the controller sample nearest it), t = duration
  double peak_torque = 0;       // max over steps of max_i |u_i|, N m
  double effort = 0;            // ∫ |u| dt (trapezoid over integrator steps), N m s
  double max_norm_drift = 0;    // max over steps of | |q| - 1 | before renormalization
  long steps = 0;
  long rhs_evaluations = 0;  // closed-loop right-hand sides the integrator asked for
};

Trajectory simulate(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                    PlantWorkspace& ws);

}  // namespace kanedyn::attitude
