#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/optimize_report.hpp"
#include "kanedyn/kanedyn.hpp"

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
  OptimizeRequest request{o.maximize.empty() ? o.minimize : o.maximize, !o.maximize.empty(), o.over, o.algorithm};
  request.objective_option = o.maximize.empty() ? "--minimize" : "--maximize";
  const Optimization opt = naming_sets(o.sets, [&] { return kanedyn::optimize(study, request); });
  const sensitivity::OptimizeResult& r = opt.result;

  if (o.json) std::cout << io::optimize_json(opt.objective, opt.bounds, opt.options, r).dump(2) << "\n";
  else io::print_optimize(std::cout, opt.objective, opt.bounds, opt.options, r);
  print_warnings(r.warnings, "at the optimum: ");
  if (!o.plot.empty())
    io::plot_optimize(o.plot, study.system, study.problem, study.tangents, opt.objective, opt.bounds, opt.options, r,
                      o.plot_points);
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
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--plot", io::OutputKind::plot}});
    run_optimize(*o);
  });
}

}  // namespace kanedyn::app
