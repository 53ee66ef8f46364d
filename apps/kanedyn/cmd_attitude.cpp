#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/api/attitude_tasks.hpp"
#include "kanedyn/io/attitude_design_report.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/io/attitude_report.hpp"
#include "kanedyn/io/html_report.hpp"

#include <iostream>
#include <memory>
#include <optional>

namespace kanedyn::app {

namespace {
struct AttitudeOptions {
  std::string scenario;
  bool json = false;
  std::string csv, plot, html;
  std::optional<long> monte_carlo;  // given: the Monte Carlo study instead of the scenario's runs
  std::uint64_t seed = 1;
};

void run_attitude(const AttitudeOptions& o) {
  if (o.monte_carlo && !o.csv.empty())
    throw Error("--csv writes time histories of single runs; omit it with --monte-carlo");
  const attitude::Scenario sc = io::load_scenario(o.scenario);
  if (o.monte_carlo) {
    const attitude::MonteCarloSummary mc = attitude_monte_carlo(sc, {*o.monte_carlo, o.seed, &std::cerr});
    print_warnings(mc.warnings);
    if (o.json) std::cout << io::monte_carlo_json(mc).dump(2) << "\n";
    else io::print_monte_carlo(std::cout, mc);
    if (!o.plot.empty()) io::plot_monte_carlo(o.plot, mc.reports);
    // The page shows the scenario's own runs beside the scatter of the cases.
    if (!o.html.empty())
      io::write_view_page(o.html, io::attitude_view(sc, attitude_studies(sc), &mc.spec, &mc.reports));
    return;
  }
  const std::vector<attitude::Study> studies = attitude_studies(sc);
  for (const auto& st : studies) print_warnings(st.warnings);
  if (o.json) std::cout << io::studies_json(sc, studies).dump(2) << "\n";
  else io::print_studies(std::cout, sc, studies);
  if (!o.csv.empty()) io::write_csv(o.csv, studies);
  if (!o.plot.empty()) io::plot_studies(o.plot, sc, studies);
  if (!o.html.empty()) io::write_view_page(o.html, io::attitude_view(sc, studies));
}
struct DesignOptions {
  std::string spec;
  bool json = false;
  std::optional<long> monte_carlo;  // given: the Monte Carlo check of the design
  std::uint64_t seed = 1;
};

void run_design(const DesignOptions& o) {
  const attitude::DesignSpec spec = io::load_design_spec(o.spec);
  const AttitudeDesign d = attitude_design(spec, {o.monte_carlo, o.seed, &std::cerr});
  if (o.json) print_warnings(d.design.warnings);  // the text report lists them itself
  if (o.json) std::cout << io::design_json(spec, d.design, d.check).dump(2) << "\n";
  else io::print_design(std::cout, spec, d.design, d.check);
}

void add_design_command(CLI::App& attitude) {
  auto o = std::make_shared<DesignOptions>();
  CLI::App* cmd = attitude.add_subcommand(
      "design", "Choose the gains of the anti-windup velocity-free PI from a specification (docs/attitude.md)");
  cmd->add_option("spec", o->spec, "design file (YAML, docs/attitude.md \"Gain design\")")->required();
  cmd->add_flag("--json", o->json, "print the design as JSON (stable keys, docs/attitude.md)");
  cmd->add_option("--monte-carlo", o->monte_carlo, "check the design on N random cases at its own margin");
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
  cmd->add_option("--monte-carlo", o->monte_carlo, "run N random cases per controller instead of the scenario's one");
  cmd->add_option("--seed", o->seed, "seed of the Monte Carlo cases (default 1)");
  add_design_command(*cmd);
  cmd->callback([o, cmd] {
    if (cmd->get_subcommand("design")->parsed()) return;
    if (o->scenario.empty()) throw CLI::RequiredError("scenario");
    check_output_options(*cmd, {{"--csv"}, {"--plot", io::OutputKind::plot}, {"--html"}});
    run_attitude(*o);
  });
}

}  // namespace kanedyn::app
