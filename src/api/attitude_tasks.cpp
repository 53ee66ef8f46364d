#include "kanedyn/api/attitude_tasks.hpp"

#include <algorithm>

namespace kanedyn {

attitude::MonteCarloSummary attitude_monte_carlo(const attitude::Scenario& sc,
                                                 const AttitudeMonteCarloOptions& options) {
  attitude::MonteCarloSummary summary;
  summary.spec = sc.monte_carlo;
  summary.spec.runs = options.runs;
  summary.spec.seed = options.seed;
  summary.conditions = {sc.integrator.sampling, sc.plant.torque_limit_B};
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

}  // namespace kanedyn
