#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/plot.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct SweepOptions {
  std::string model, vary, csv, plot;
  std::vector<std::string> sets;
  std::size_t threads = 2;
  bool derivatives = false;
};

std::vector<double> column(const Eigen::MatrixXd& m, Eigen::Index j) {
  return {m.col(j).data(), m.col(j).data() + m.rows()};
}

void run_sweep(const SweepOptions& o) {
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets), {.tangents = true});
  const kane::State state = kanedyn::file_state(compiled);
  const std::vector<sensitivity::Variable> variables = kanedyn::sensitivity_variables(compiled);
  const sensitivity::Range range = sensitivity::parse_range(o.vary, "--vary", true);
  const sensitivity::Variable& var =
      sensitivity::state_variable(compiled.system(), compiled.tangents(), variables, range.name, "--vary");
  const auto start = std::chrono::steady_clock::now();
  const sensitivity::SweepResult r =
      sensitivity::sweep(compiled.system(), compiled.impulse(), compiled.tangents(), state, var, range, o.threads, o.derivatives);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "kanedyn: sweep of " << var.name << " over " << range.count << " points in " << seconds * 1e3 << " ms on "
            << o.threads << " thread(s)\n";
  if (o.csv.empty()) {
    sensitivity::write_csv(std::cout, compiled.system(), compiled.impulse(), r);
  } else {
    std::ofstream f(o.csv);
    if (!f) throw Error("--csv: cannot write '" + o.csv + "'");
    sensitivity::write_csv(f, compiled.system(), compiled.impulse(), r);
  }
  if (o.plot.empty()) return;
  const std::vector<double> x(r.values.data(), r.values.data() + r.values.size());
  io::Figure fig;
  fig.title = compiled.system().description().name;
  io::Panel speeds{"exit speeds", var.name, "speed after", {}};
  for (Eigen::Index j = 0; j < r.u_after.cols(); ++j)
    speeds.series.push_back({compiled.system().description().speed_names[static_cast<std::size_t>(j)], x, column(r.u_after, j)});
  fig.panels.push_back(speeds);
  if (r.impulses.cols() > 0) {
    io::Panel impulses{"impact impulses", var.name, "impulse", {}};
    for (Eigen::Index j = 0; j < r.impulses.cols(); ++j)
      impulses.series.push_back({compiled.impulse().impacts()[static_cast<std::size_t>(j)].name, x, column(r.impulses, j)});
    fig.panels.push_back(impulses);
  }
  const Eigen::VectorXd lost = r.energy.col(0) - r.energy.col(1);
  fig.panels.push_back({"kinetic energy", var.name, "energy",
                        {{"before", x, column(r.energy, 0)},
                         {"after", x, column(r.energy, 1)},
                         {"lost", x, std::vector<double>(lost.data(), lost.data() + lost.size())}}});
  fig.columns = static_cast<int>(fig.panels.size());
  io::write_plot(fig, o.plot);
}
}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd = app.add_subcommand("sweep", "Evaluate the impulse problem on a grid of one state variable (CSV and a plot)");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--vary", o->vary, "NAME=FROM:TO:COUNT: an independent coordinate, a parameter or an independent speed before")
      ->required();
  cmd->add_option("--csv", o->csv, "write the table here (default: standard output)");
  cmd->add_option("--plot", o->plot, "plot the exit speeds, impulses and energies against the variable (.svg or .png)");
  cmd->add_option("--threads", o->threads, "threads, each with its own workspace (default 2)")->check(CLI::Range(1, 64));
  cmd->add_flag("--derivatives", o->derivatives, "add the analytic derivatives along the variable to the table");
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->callback([o] { run_sweep(*o); });
}

}  // namespace kanedyn::app
