// Output of the attitude program: summary table, JSON (stable keys, docs/attitude.md), CSV, plots.
#pragma once

#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/study.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::io {

// One controller's Monte Carlo cases and their statistics, as the reports below take them.
struct MonteCarloReport {
  std::string name;
  attitude::Controller law;
  std::vector<attitude::MonteCarloSample> samples;
  attitude::MonteCarloStats stats;
};

nlohmann::json studies_json(const attitude::Scenario& scenario, const std::vector<attitude::Study>& studies);
void print_studies(std::ostream& os, const attitude::Scenario& scenario, const std::vector<attitude::Study>& studies);
// Long format: one row per (controller, sample).
void write_csv(const std::string& path, const std::vector<attitude::Study>& studies);
// Principal angle, ε, ω, torque, V (law 3) and integral state, the controllers overlaid.
void plot_studies(const std::string& path, const attitude::Scenario& scenario,
                  const std::vector<attitude::Study>& studies);

// How the cases ran beyond their ranges (reported beside them): the controller's sampling and
// sensor noise, and the torque limit (none: unsaturated).
struct MonteCarloConditions {
  attitude::Sampling sampling = {};
  std::optional<Eigen::Vector3d> torque_limit_B = std::nullopt;
};
// A Monte Carlo study as reported: its ranges, runs and seed, each controller's cases, and the
// conditions they ran under (made by kanedyn::attitude_monte_carlo, api/attitude_tasks.hpp).
struct MonteCarloSummary {
  attitude::MonteCarloSpec spec;
  std::vector<MonteCarloReport> reports;
  MonteCarloConditions conditions;
};
nlohmann::json monte_carlo_json(const MonteCarloSummary& summary);
void print_monte_carlo(std::ostream& os, const MonteCarloSummary& summary);
// Histogram of the final error, and final error against λ_max(J) with J_max marked.
void plot_monte_carlo(const std::string& path, const std::vector<MonteCarloReport>& reports);

}  // namespace kanedyn::io
