// The attitude pipelines each written once: a scenario's Monte Carlo study (its ranges, its
// integrator with the settling resolution, its sampling and torque limit). The `attitude` command
// and kanedyn.attitude both call it, so their reports cannot differ.
#pragma once

#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/scenario.hpp"

#include <cstdint>
#include <functional>
#include <iosfwd>

namespace kanedyn {

struct AttitudeMonteCarloOptions {
  long runs = 100;         // cases per controller
  std::uint64_t seed = 1;  // case k depends only on (seed, k)
  std::ostream* progress = nullptr;
  // Called after each controller's cases (Python checks for Ctrl-C there; it may throw).
  std::function<void()> after_controller = {};
};

// Every controller of the scenario on the same random cases: the scenario's Monte Carlo ranges with
// `runs` and `seed` from the options, and the conditions the cases ran under (the scenario's
// sampling and torque limit), ready for io::monte_carlo_json / io::print_monte_carlo.
attitude::MonteCarloSummary attitude_monte_carlo(const attitude::Scenario& scenario,
                                                 const AttitudeMonteCarloOptions& options);

}  // namespace kanedyn
