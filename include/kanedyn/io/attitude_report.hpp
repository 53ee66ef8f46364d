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

nlohmann::json studies_json(const attitude::Scenario& scenario, const std::vector<attitude::Study>& studies);
void print_studies(std::ostream& os, const attitude::Scenario& scenario, const std::vector<attitude::Study>& studies);
// Long format: one row per (controller, sample).
void write_csv(const std::string& path, const std::vector<attitude::Study>& studies);
// Principal angle, ε, ω, torque, V (law 3) and integral state, the controllers overlaid.
void plot_studies(const std::string& path, const attitude::Scenario& scenario,
                  const std::vector<attitude::Study>& studies);

// The Monte Carlo types are the attitude stage's (attitude/monte_carlo.hpp), named here as the
// reports always named them.
using attitude::MonteCarloConditions;
using attitude::MonteCarloReport;
using attitude::MonteCarloSummary;

nlohmann::json monte_carlo_json(const MonteCarloSummary& summary);
void print_monte_carlo(std::ostream& os, const MonteCarloSummary& summary);
// Histogram of the final error, and final error against λ_max(J) with J_max marked.
void plot_monte_carlo(const std::string& path, const std::vector<MonteCarloReport>& reports);

}  // namespace kanedyn::io
