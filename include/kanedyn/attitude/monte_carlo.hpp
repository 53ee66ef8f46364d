// Monte Carlo over inertia, initial state and disturbance. Case k depends only on (seed, k), so
// results do not depend on the number of threads, and every law sees the same cases.
#pragma once

#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <array>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::attitude {

struct MonteCarloSpec {
  long runs = 100;
  std::uint64_t seed = 1;
  std::array<double, 2> principal_moments{5, 60};  // uniform in [lo, hi], kg m², triangle inequality enforced
  double max_rate = 0.05;                          // each initial rate component uniform in ±max_rate, rad/s
  double max_disturbance = 0.005;                  // each constant disturbance component uniform in ±, N m
  int threads = 0;                                 // 0: std::thread::hardware_concurrency()
};

struct MonteCarloCase {
  Eigen::Matrix3d J_B;  // R diag(λ) Rᵀ with R uniform on SO(3)
  Quaternion q0_NB;     // uniform on SO(3) (normalized 4-D Gaussian)
  Eigen::Vector3d w0_NB_B;
  Eigen::Vector3d d_B;
};
MonteCarloCase random_case(const MonteCarloSpec& spec, long index);

struct MonteCarloSample {
  double lambda_max;    // largest principal moment of the case, kg m²
  bool violates_bound;  // λ_max ≥ J_max of the law
  Metrics metrics;
};

// `base` provides saturation; inertia and a constant disturbance come from the cases.
// Progress goes to `progress` (stderr in the program) when not null.
std::vector<MonteCarloSample> monte_carlo(const Plant& base, const Controller& law, const IntegratorOptions& o,
                                          const SettlingThreshold& th, const MonteCarloSpec& spec,
                                          std::ostream* progress);

struct MonteCarloStats {
  long runs = 0, converged = 0, violations = 0, converged_despite_violation = 0;
  double error_mean_deg = 0, error_median_deg = 0, error_p95_deg = 0, error_max_deg = 0;  // over converged runs
  std::optional<double> settling_mean, settling_max;                                      // over converged runs
  double peak_torque_max = 0;
  // Unwinding, over converged runs that start with η(0) < 0: how many went the long way round
  // (rotation angle travelled > 180°, Metrics::angle_travelled_deg) and the largest angle travelled.
  long started_negative = 0, unwound = 0;
  double travelled_max_deg = 0;
};
MonteCarloStats statistics(const std::vector<MonteCarloSample>& samples);

// One controller's Monte Carlo cases and their statistics, as the reports (io/attitude_report.hpp) take them.
struct MonteCarloReport {
  std::string name;
  Controller law;
  std::vector<MonteCarloSample> samples;
  MonteCarloStats stats;
};

// How the cases ran beyond their ranges (reported beside them): the controller's sampling and
// sensor noise, and the torque limit (none: unsaturated).
struct MonteCarloConditions {
  Sampling sampling = {};
  std::optional<Eigen::Vector3d> torque_limit_B = std::nullopt;
};
// A Monte Carlo study as reported: its ranges, runs and seed, each controller's cases, and the
// conditions they ran under (made by kanedyn::attitude_monte_carlo, api/attitude_tasks.hpp).
struct MonteCarloSummary {
  MonteCarloSpec spec;
  std::vector<MonteCarloReport> reports;
  MonteCarloConditions conditions;
  std::vector<std::string> warnings = {};  // monte_carlo_warnings of each controller, in order
};

}  // namespace kanedyn::attitude
