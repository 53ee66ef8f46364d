#include "kanedyn/api/attitude_tasks.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <string>

namespace kanedyn {

namespace {
void require_run_count(long runs, const char* what) {
  if (runs < 1 || runs > kMaxMonteCarloRuns)
    throw Error(std::string(what) + " " + std::to_string(runs) + " given, expected 1 to " +
                std::to_string(kMaxMonteCarloRuns) + " per controller (the limit of docs/reliability.md)");
}
}  // namespace

std::vector<attitude::Study> attitude_studies(const attitude::Scenario& sc, const AttitudeStudyOptions& options) {
  std::vector<attitude::Study> studies;
  for (const auto& c : sc.controllers) {
    studies.push_back(attitude::run_study(sc, c));
    if (options.after_controller) options.after_controller();
  }
  return studies;
}

attitude::MonteCarloSummary attitude_monte_carlo(const attitude::Scenario& sc,
                                                 const AttitudeMonteCarloOptions& options) {
  require_run_count(options.runs, "Monte Carlo runs:");
  attitude::MonteCarloSummary summary;
  summary.spec = sc.monte_carlo;
  summary.spec.runs = options.runs;
  summary.spec.seed = options.seed;
  summary.conditions = {sc.integrator.sampling, sc.plant.torque_limit_B};
  for (const auto& c : sc.controllers)
    for (auto& w : attitude::monte_carlo_warnings(sc, c)) summary.warnings.push_back(std::move(w));
  attitude::IntegratorOptions integrator = sc.integrator;
  // At most about 1000 output samples per case (every case's samples are kept): the settling time
  // is resolved to duration / 1000.
  integrator.output_step = std::max(integrator.output_step, sc.integrator.duration / 1000);
  for (const auto& c : sc.controllers) {
    auto samples = attitude::monte_carlo(sc.plant, c.law, integrator, sc.settling, summary.spec, options.progress);
    summary.reports.push_back({c.name, c.law, samples, attitude::statistics(samples)});
    if (options.after_controller) options.after_controller();
  }
  return summary;
}

AttitudeDesign attitude_design(const attitude::DesignSpec& spec, const AttitudeDesignOptions& options) {
  AttitudeDesign out{attitude::design_gains(spec), std::nullopt};
  if (options.monte_carlo) {
    require_run_count(*options.monte_carlo, "Monte Carlo runs of the design check:");
    out.check = attitude::check_design(out.design, spec, *options.monte_carlo, options.seed, options.progress);
  }
  return out;
}

}  // namespace kanedyn
