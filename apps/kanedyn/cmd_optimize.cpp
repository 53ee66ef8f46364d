#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/plot.hpp"
#include "kanedyn/sensitivity/optimize.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iomanip>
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
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets), {.tangents = true});
  const kane::State state = kanedyn::file_state(compiled);
  const std::vector<sensitivity::Variable> variables = kanedyn::sensitivity_variables(compiled);
  const std::string option = o.maximize.empty() ? "--minimize" : "--maximize";
  const sensitivity::Objective objective(compiled.system(), compiled.impulse(), o.maximize.empty() ? o.minimize : o.maximize, option);
  std::vector<sensitivity::Bound> bounds;
  for (const auto& text : o.over) {
    const sensitivity::Range range = sensitivity::parse_range(text, "--over", false);
    const auto& var = sensitivity::state_variable(compiled.system(), compiled.tangents(), variables, range.name, "--over");
    for (const auto& b : bounds)
      if (b.variable.name == var.name) throw Error("--over " + text + ": '" + var.name + "' is given twice");
    bounds.push_back({var, range.from, range.to});
  }
  sensitivity::OptimizeOptions opt;
  opt.maximize = !o.maximize.empty();
  opt.algorithm = o.algorithm;
  const sensitivity::OptimizeResult r =
      sensitivity::optimize(compiled.system(), compiled.impulse(), compiled.tangents(), state, objective, bounds, opt);

  if (o.json) {
    nlohmann::json out;
    out["objective"] = {{"expression", objective.text()}, {"sense", opt.maximize ? "maximize" : "minimize"}, {"value", r.objective}};
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      out["optimum"][bounds[i].variable.name] = r.x[i];
      out["gradient"][bounds[i].variable.name] = r.gradient[static_cast<Eigen::Index>(i)];
    }
    out["gradient_norm"] = r.gradient_norm;
    out["projected_gradient_norm"] = r.projected_gradient_norm;
    out["evaluations"] = r.evaluations;
    out["status"] = r.status;
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << std::setprecision(10) << (opt.maximize ? "maximize " : "minimize ") << objective.text() << " ("
              << o.algorithm << ", analytic gradient)\n";
    for (std::size_t i = 0; i < bounds.size(); ++i)
      std::cout << "  " << bounds[i].variable.name << " = " << r.x[i] << "   in [" << bounds[i].lower << ", "
                << bounds[i].upper << "], d objective/d " << bounds[i].variable.name << " = "
                << r.gradient[static_cast<Eigen::Index>(i)] << "\n";
    std::cout << "  objective = " << r.objective << "\n  gradient norm = " << r.gradient_norm
              << " (without components held by an active bound: " << r.projected_gradient_norm << ")\n  "
              << r.evaluations << " evaluations, " << r.status << "\n";
  }
  if (o.plot.empty()) return;
  // The objective along each search variable, the others at the optimum.
  io::Figure fig;
  fig.title = (opt.maximize ? "maximize " : "minimize ") + objective.text();
  sensitivity::ObjectiveScratch scratch(objective);
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    const sensitivity::Range range{bounds[i].variable.name, bounds[i].lower, bounds[i].upper, o.plot_points};
    const auto s = sensitivity::sweep(compiled.system(), compiled.impulse(), compiled.tangents(), r.state, bounds[i].variable, range, 2, false);
    io::Series curve{objective.text(), {}, {}};
    for (Eigen::Index p = 0; p < s.values.size(); ++p) {
      curve.x.push_back(s.values[p]);
      curve.y.push_back(sensitivity::objective_value(objective, scratch, s.u_after.row(p).transpose(),
                                                     s.impulses.row(p).transpose(), s.energy(p, 0), s.energy(p, 1)));
    }
    // The optimum as a vertical line across the curve's range.
    const auto [lo, hi] = std::minmax_element(curve.y.begin(), curve.y.end());
    io::Series optimum{"optimum", {r.x[i], r.x[i]}, {*lo, *hi}};
    fig.panels.push_back({"along " + bounds[i].variable.name, bounds[i].variable.name, objective.text(), {curve, optimum}});
  }
  fig.columns = static_cast<int>(std::min<std::size_t>(bounds.size(), 3));
  io::write_plot(fig, o.plot);
}
}  // namespace

void add_optimize_command(CLI::App& app) {
  auto o = std::make_shared<OptimizeCliOptions>();
  CLI::App* cmd = app.add_subcommand("optimize", "Minimize or maximize an objective of the impulse problem over bounded state variables");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--maximize", o->maximize, "objective: an expression in exit speeds (speed names), impulses (impact names), KE_before, KE_after, energy_lost");
  cmd->add_option("--minimize", o->minimize, "objective to minimize (as --maximize)");
  cmd->add_option("--over", o->over, "NAME=FROM:TO: an independent coordinate, parameter or independent speed before, with bounds (repeatable)")
      ->required();
  cmd->add_option("--algorithm", o->algorithm, "NLopt gradient method: slsqp (LD_SLSQP) or mma (LD_MMA)")
      ->check(CLI::IsMember({"slsqp", "mma"}));
  cmd->add_option("--plot", o->plot, "plot the objective along each search variable (.svg or .png)");
  cmd->add_option("--plot-points", o->plot_points, "points per plotted curve (default 201)")->check(CLI::Range(2, 100000));
  cmd->add_flag("--json", o->json, "print the result as JSON");
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->callback([o] { run_optimize(*o); });
}

}  // namespace kanedyn::app
