// dynamics::simulate — a run through time from a model's state: continuous motion by the
// nonminimal equations, integrated by ARKODE (explicit Runge–Kutta), CVODE (BDF, Adams) or RK4; events, impacts,
// resting contacts and latches handled at the integrator's root crossings; constraint drift projected after each output
// interval.
#pragma once

#include "kanedyn/dynamics/events.hpp"
#include "kanedyn/dynamics/projection.hpp"
#include "kanedyn/integrate/method.hpp"

#include <functional>
#include <optional>

namespace kanedyn::dynamics {

struct Sample {
  double t = 0;
  Eigen::VectorXd q, u;
  double energy = 0;
  Residual residual;  // before any projection at this sample: the drift the integrator left
};

struct Result {
  std::vector<Sample> samples;  // every output interval, the start and the end
  std::vector<EventRecord> events;
  Sample final;
  double energy_initial = 0, energy_final = 0;
  double max_constraint_residual = 0;  // over the samples, before projection
  long steps = 0, projections = 0;
  integrate::Method method = integrate::Method::adams;  // the one used: the model's, or default_method's
};

struct Options {
  std::function<void(double t)> progress;  // called after each output sample; may throw to stop the run
  // Called every kPollInterval right-hand sides, inside the integrator's steps between samples (a
  // run stuck in tiny steps produces no sample); may throw to stop the run (Python's Ctrl-C).
  std::function<void()> poll;
  static constexpr unsigned kPollInterval = 256;
  std::optional<double> duration;  // instead of the spec's duration (the Python package)
};

// The state that starts the run: `start` (a state made ready by kane::complete_state), else the
// model file's prepared state, with `simulate.active` in force (its dependent speeds completed).
// Throws kanedyn::Error if an active holonomic constraint is violated.
kane::State initial_state(const Equations& eq, DynamicsWorkspace& ws, const kane::State* start = nullptr);

Result simulate(const Equations& eq, const kane::State& initial, const Options& options = {});

}  // namespace kanedyn::dynamics
