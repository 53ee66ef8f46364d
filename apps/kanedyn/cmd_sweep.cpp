#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/sweep_report.hpp"
#include "kanedyn/kanedyn.hpp"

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

void run_sweep(const SweepOptions& o) {
  const DesignStudy study = design_study(o.model, io::parse_overrides(o.sets));
  const auto start = std::chrono::steady_clock::now();
  const sensitivity::SweepResult r =
      naming_sets(o.sets, [&] { return kanedyn::sweep(study.model, o.vary, "--vary", o.threads, o.derivatives); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cerr << "kanedyn: sweep of " << r.variable.name << " over " << r.values.size() << " points in " << seconds * 1e3
            << " ms on " << o.threads << " thread(s)\n";
  if (o.csv.empty()) {
    io::write_csv(std::cout, study.system, study.problem, r);
  } else {
    std::ofstream f(o.csv);
    if (!f) throw Error("--csv: cannot write '" + o.csv + "'");
    io::write_csv(f, study.system, study.problem, r);
    f.close();  // a full device fails only once the buffer is written
    if (!f) throw Error("--csv: writing '" + o.csv + "' failed (device full or not writable)");
  }
  if (!o.plot.empty()) io::plot_sweep(o.plot, study.system, study.problem, r);
  print_warnings(r.warnings, r.variable, r.values, "--vary");
}
}  // namespace

void add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* cmd =
      app.add_subcommand("sweep", "Evaluate the impulse problem on a grid of one state variable (CSV and a plot)");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--vary", o->vary,
                  "NAME=FROM:TO:COUNT: an independent coordinate, a parameter or an independent speed before")
      ->required();
  cmd->add_option("--csv", o->csv, "write the table here (default: standard output)");
  cmd->add_option("--plot", o->plot, "plot the exit speeds, impulses and energies against the variable (.svg or .png)");
  cmd->add_option("--threads", o->threads, "threads, each with its own workspace (default 2)")
      ->check(CLI::Range(1, 64));
  cmd->add_flag("--derivatives", o->derivatives, "add the analytic derivatives along the variable to the table");
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--csv"}, {"--plot", io::OutputKind::plot}});
    run_sweep(*o);
  });
}

}  // namespace kanedyn::app
