#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/optimize_report.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct OptimizeCliOptions {
  std::string model, maximize, minimize, algorithm = "slsqp", plot;
  std::vector<std::string> over, sets;
  std::size_t plot_points = 201;
  bool json = false;
};

void run_optimize(const OptimizeCliOptions& o) {
  if (o.maximize.empty() == o.minimize.empty())
    throw Error("optimize: give exactly one of --maximize EXPR or --minimize EXPR");
  const DesignStudy study = design_study(o.model, io::parse_overrides(o.sets));
  const std::string option = o.maximize.empty() ? "--minimize" : "--maximize";
  const sensitivity::Objective objective(study.system, study.problem, o.maximize.empty() ? o.minimize : o.maximize,
                                         option);
  std::vector<sensitivity::Bound> bounds;
  for (const auto& text : o.over) {
    const sensitivity::Range range = sensitivity::parse_range(text, "--over", false);
    const auto& var = sensitivity::state_variable(study.system, study.tangents, study.variables, range.name, "--over");
    for (const auto& b : bounds)
      if (b.variable.name == var.name) throw Error("--over " + text + ": '" + var.name + "' is given twice");
    // The optimizer may evaluate anywhere between the bounds: a mass is checked on a grid of
    // them (exact for masses and inertias linear in the parameter, as they usually are).
    naming_sets(o.sets, [&] {
      require_physical(study.system, study.state.parameters, var, Eigen::VectorXd::LinSpaced(65, range.from, range.to),
                       "--over");
    });
    bounds.push_back({var, range.from, range.to});
  }
  sensitivity::OptimizeOptions opt;
  opt.maximize = !o.maximize.empty();
  opt.algorithm = o.algorithm;
  const sensitivity::OptimizeResult r =
      sensitivity::optimize(study.system, study.problem, study.tangents, study.state, objective, bounds, opt);

  if (o.json) std::cout << io::optimize_json(objective, bounds, opt, r).dump(2) << "\n";
  else io::print_optimize(std::cout, objective, bounds, opt, r);
  print_warnings(r.warnings, "at the optimum: ");
  if (!o.plot.empty())
    io::plot_optimize(o.plot, study.system, study.problem, study.tangents, objective, bounds, opt, r, o.plot_points);
}
}  // namespace

void add_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "optimize", "Minimize or maximize an objective of the impulse problem over bounded state variables");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option(
      "--maximize", o->maximize,
      "objective: an expression in exit speeds (speed names), impulses (impact names), KE_before, KE_after, energy_lost");
  cmd->add_option("--minimize", o->minimize, "objective to minimize (as --maximize)");
  cmd->add_option(
         "--over", o->over,
         "NAME=FROM:TO: an independent coordinate, parameter or independent speed before, with bounds (repeatable)")
      ->required();
  cmd->add_option("--algorithm", o->algorithm, "NLopt gradient method: slsqp (LD_SLSQP) or mma (LD_MMA)")
      ->check(CLI::IsMember({"slsqp", "mma"}));
  cmd->add_option("--plot", o->plot, "plot the objective along each search variable (.svg or .png)");
  cmd->add_option("--plot-points", o->plot_points, "points per plotted curve (default 201)")
      ->check(CLI::Range(2, 100000));
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->callback([o] { run_optimize(*o); });
}

}  // namespace kanedyn::app
