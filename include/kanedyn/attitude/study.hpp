// Everything the program reports about one law on a scenario: the run, its metrics, the
// linearization with J_max (formula and bisection), and V along the run for law 3.
#pragma once

#include "kanedyn/attitude/linearization.hpp"
#include "kanedyn/attitude/lyapunov.hpp"
#include "kanedyn/attitude/sampled.hpp"
#include "kanedyn/attitude/scenario.hpp"

#include <optional>
#include <string>
#include <vector>

namespace kanedyn::attitude {

struct Study {
  std::string name;
  Controller law;
  Trajectory run;
  Metrics metrics;
  Linearization linearization;
  std::optional<double> inertia_bound;            // J_max, formula (null: stable for every J)
  std::optional<double> inertia_bound_bisection;  // J_max, eigenvalue bisection
  std::optional<LyapunovCheck> lyapunov;          // law 3 only
  // Sampled scenarios only (nullopt otherwise): the ZOH-discretized linearization at the
  // scenario's inertia, the stable interval of λ_max for its shape (nullopt: unstable at J), and
  // the RMS principal angle the sensor noise leaves in steady state (deg; stable loops only).
  std::optional<SampledLinearization> sampled = std::nullopt;
  std::optional<InertiaInterval> sampled_inertia_interval = std::nullopt;
  std::optional<double> noise_rms_deg = std::nullopt;
  // What the analysis says against the run (study_warnings): each names the controller.
  std::vector<std::string> warnings = {};
};

// V may rise by at most this fraction of V(0) between samples and still count as nonincreasing
// (RK4 at the scenario's step: see tests/attitude/lyapunov_test.cpp for the measured error).
constexpr double kLyapunovRelativeTolerance = 1e-8;

// True when the law has an inertia bound and λ_max(J) ≥ J_max.
bool outside_inertia_bound(const RigidBody& body, const Controller& law);

// The scenario's own plant against the law's limits: λ_max(J) at or beyond the inertia bound (the
// linearized loop is unstable); a constant disturbance that law 5's bounded integrator cannot cancel.
std::vector<std::string> study_warnings(const Scenario& scenario, const ControllerSpec& spec);

// The same limits against the Monte Carlo ranges: sampled principal moments reaching the bound, and
// the largest sampled disturbance (|d| up to √3 max_disturbance) beyond the integrator's reach.
std::vector<std::string> monte_carlo_warnings(const Scenario& scenario, const ControllerSpec& spec);

// The run, its metrics and analysis, with study_warnings.
Study run_study(const Scenario& scenario, const ControllerSpec& spec);

}  // namespace kanedyn::attitude
