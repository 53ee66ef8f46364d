#include "commands.hpp"

#include "kanedyn/api/attitude_tasks.hpp"
#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/attitude/study.hpp"
#include "kanedyn/io/attitude_design_report.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/io/attitude_report.hpp"
#include "kanedyn/io/html_report.hpp"
#include "kanedyn/io/plot.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>

namespace kanedyn::app {

namespace {
struct AttitudeOptions {
  std::string scenario;
  bool json = false;
  std::string csv, plot, html;
  long monte_carlo = 0;
  std::uint64_t seed = 1;
};

void warn_inertia_bound(const attitude::Scenario& sc, const attitude::ControllerSpec& c) {
  if (!attitude::outside_inertia_bound(sc.plant.body, c.law)) return;
  std::cerr << "kanedyn: warning: controller '" << c.name << "' (" << attitude::type_name(c.law)
            << "): lambda_max(J) = " << sc.plant.body.lambda_max
            << " kg m^2 is not below its inertia bound J_max = " << *attitude::inertia_bound_formula(c.law)
            << " kg m^2; the linearized closed loop is unstable (integral action bounds the admissible inertia)\n";
}

// Law 5 cancels a constant disturbance only while ξ* = d / ki stays in its exact-PI ball
// |ξ| ≤ ξ₀ = xi_max / 2; beyond it the projection bounds ki |ξ| below |d| and an error remains.
void warn_bounded_integrator(const attitude::ControllerSpec& c, double disturbance_norm, const char* which) {
  const auto* g = std::get_if<attitude::VelocityFreePiBounded>(&c.law);
  if (!g) return;
  const double cancellable = g->ki * attitude::kBoundedIntegratorInner * g->xi_max;
  if (disturbance_norm < cancellable) return;
  std::cerr << "kanedyn: warning: controller '" << c.name << "' (velocity-free-pi-bounded): " << which
            << " |d| = " << disturbance_norm << " N m is not below ki xi_max / 2 = " << cancellable
            << " N m; the bounded integrator cannot cancel it (raise xi_max, keeping ki xi_max < kp - |d|)\n";
}

std::vector<attitude::Study> run_studies(const attitude::Scenario& sc) {
  std::vector<attitude::Study> studies;
  for (const auto& c : sc.controllers) {
    warn_inertia_bound(sc, c);
    if (sc.plant.disturbance.is_constant())
      warn_bounded_integrator(c, sc.plant.disturbance.constant.norm(), "the constant disturbance");
    studies.push_back(attitude::run_study(sc, c));
  }
  return studies;
}

void run_attitude(const AttitudeOptions& o) {
  if (!o.plot.empty()) io::check_plot_path(o.plot);
  // Every run's samples are kept for the report: 10^5 runs is hours of CPU and about 1 GB.
  constexpr long kMaxMonteCarloRuns = 100000;
  if (o.monte_carlo < 0 || o.monte_carlo > kMaxMonteCarloRuns)
    throw Error("--monte-carlo " + std::to_string(o.monte_carlo) + ": expected 1 to " +
                std::to_string(kMaxMonteCarloRuns) + " runs per controller (the limit of docs/reliability.md)");
  const attitude::Scenario sc = io::load_scenario(o.scenario);
  if (o.monte_carlo > 0) {
    if (!o.csv.empty()) throw Error("--csv writes time histories of single runs; omit it with --monte-carlo");
    const std::array<double, 2>& moments = sc.monte_carlo.principal_moments;
    for (const auto& c : sc.controllers) {
      if (const auto bound = attitude::inertia_bound_formula(c.law); bound && moments[1] >= *bound)
        std::cerr << "kanedyn: warning: controller '" << c.name << "' (" << attitude::type_name(c.law)
                  << "): the sampled principal moments reach " << moments[1]
                  << " kg m^2, beyond its inertia bound J_max = " << *bound
                  << " kg m^2; those cases are expected to diverge\n";
      warn_bounded_integrator(c, std::sqrt(3.0) * sc.monte_carlo.max_disturbance, "the largest sampled disturbance");
    }
    const io::MonteCarloSummary mc = attitude_monte_carlo(sc, {o.monte_carlo, o.seed, &std::cerr});
    if (o.json) std::cout << io::monte_carlo_json(mc).dump(2) << "\n";
    else io::print_monte_carlo(std::cout, mc);
    if (!o.plot.empty()) io::plot_monte_carlo(o.plot, mc.reports);
    // The page shows the scenario's own runs beside the scatter of the cases.
    if (!o.html.empty()) io::write_view_page(o.html, io::attitude_view(sc, run_studies(sc), &mc.spec, &mc.reports));
    return;
  }
  const std::vector<attitude::Study> studies = run_studies(sc);
  if (o.json) std::cout << io::studies_json(sc, studies).dump(2) << "\n";
  else io::print_studies(std::cout, sc, studies);
  if (!o.csv.empty()) io::write_csv(o.csv, studies);
  if (!o.plot.empty()) io::plot_studies(o.plot, sc, studies);
  if (!o.html.empty()) io::write_view_page(o.html, io::attitude_view(sc, studies));
}
struct DesignOptions {
  std::string spec;
  bool json = false;
  long monte_carlo = 0;
  std::uint64_t seed = 1;
};

void run_design(const DesignOptions& o) {
  const attitude::DesignSpec spec = io::load_design_spec(o.spec);
  const attitude::Design design = attitude::design_gains(spec);
  if (o.json)  // the text report lists them itself
    for (const auto& w : design.warnings) std::cerr << "kanedyn: warning: " << w << "\n";
  std::optional<attitude::DesignCheck> check;
  if (o.monte_carlo > 0) check = attitude::check_design(design, spec, o.monte_carlo, o.seed, &std::cerr);
  if (o.json) std::cout << io::design_json(spec, design, check).dump(2) << "\n";
  else io::print_design(std::cout, spec, design, check);
}

void add_design_command(CLI::App& attitude) {
  auto o = std::make_shared<DesignOptions>();
  CLI::App* cmd = attitude.add_subcommand(
      "design", "Choose the gains of the anti-windup velocity-free PI from a specification (docs/attitude.md)");
  cmd->add_option("spec", o->spec, "design file (YAML, docs/attitude.md \"Gain design\")")->required();
  cmd->add_flag("--json", o->json, "print the design as JSON (stable keys, docs/attitude.md)");
  cmd->add_option("--monte-carlo", o->monte_carlo, "check the design on N random cases at its own margin")
      ->check(CLI::Range(1L, 100000L));
  cmd->add_option("--seed", o->seed, "seed of the Monte Carlo cases (default 1)");
  cmd->callback([o] { run_design(*o); });
}
}  // namespace

void add_attitude_command(CLI::App& app) {
  auto o = std::make_shared<AttitudeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "attitude", "Attitude stabilization without rate measurement: run and analyse the scenario's controllers");
  // Not required(): `kanedyn attitude design SPEC` has none; checked in the callback instead.
  cmd->add_option("scenario", o->scenario, "scenario file (YAML, docs/attitude.md)");
  cmd->add_flag("--json", o->json, "print the results as JSON (stable keys, docs/attitude.md)");
  cmd->add_option("--csv", o->csv, "write the time histories to this CSV file");
  cmd->add_option("--plot", o->plot, "plot to this file (.svg or .png, needs gnuplot)");
  cmd->add_option("--html", o->html, "write the interactive page (self-contained HTML, docs/viewer.md) to FILE");
  cmd->add_option("--monte-carlo", o->monte_carlo, "run N random cases per controller instead of the scenario's one")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "seed of the Monte Carlo cases (default 1)");
  add_design_command(*cmd);
  cmd->callback([o, cmd] {
    if (cmd->get_subcommand("design")->parsed()) return;
    if (o->scenario.empty()) throw CLI::RequiredError("scenario");
    run_attitude(*o);
  });
}

}  // namespace kanedyn::app
