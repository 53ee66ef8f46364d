// The attitude pipelines each written once: a scenario's studies (run, metrics, analysis and
// warnings per controller), its Monte Carlo study (its ranges, its integrator with the settling
// resolution, its sampling and torque limit) and the gain design with its Monte Carlo check. The
// `attitude` command and kanedyn.attitude both call them, so their reports cannot differ.
#pragma once

#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/attitude/study.hpp"

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <vector>

namespace kanedyn {

// Every Monte Carlo run's samples are kept for the report: 10^5 runs per controller is hours of CPU
// and about 1 GB (docs/reliability.md).
constexpr long kMaxMonteCarloRuns = 100000;

struct AttitudeStudyOptions {
  // Called after each controller's study (Python checks for Ctrl-C there; it may throw).
  std::function<void()> after_controller = {};
};

// One attitude::Study per controller of the scenario, in order; each carries its warnings.
std::vector<attitude::Study> attitude_studies(const attitude::Scenario& scenario,
                                              const AttitudeStudyOptions& options = {});

struct AttitudeMonteCarloOptions {
  long runs = 100;         // cases per controller, 1 to kMaxMonteCarloRuns
  std::uint64_t seed = 1;  // case k depends only on (seed, k)
  std::ostream* progress = nullptr;
  // Called after each controller's cases (Python checks for Ctrl-C there; it may throw).
  std::function<void()> after_controller = {};
};

// Every controller of the scenario on the same random cases: the scenario's Monte Carlo ranges with
// `runs` and `seed` from the options, the conditions the cases ran under (the scenario's sampling
// and torque limit) and attitude::monte_carlo_warnings, ready for io::monte_carlo_json /
// io::print_monte_carlo. Throws for a run count outside 1 to kMaxMonteCarloRuns.
attitude::MonteCarloSummary attitude_monte_carlo(const attitude::Scenario& scenario,
                                                 const AttitudeMonteCarloOptions& options);

struct AttitudeDesignOptions {
  std::optional<long> monte_carlo = std::nullopt;  // cases of the check, 1 to kMaxMonteCarloRuns
  std::uint64_t seed = 1;
  std::ostream* progress = nullptr;
};

struct AttitudeDesign {
  attitude::Design design;                     // gains, bounds and design warnings
  std::optional<attitude::DesignCheck> check;  // the Monte Carlo check, when asked for
};

// The gains of the anti-windup velocity-free PI for the specification, and their Monte Carlo check.
AttitudeDesign attitude_design(const attitude::DesignSpec& spec, const AttitudeDesignOptions& options);

}  // namespace kanedyn
