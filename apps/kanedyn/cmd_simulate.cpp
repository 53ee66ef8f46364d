#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/html_report.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/simulate_report.hpp"
#include "kanedyn/kanedyn.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct SimulateOptions {
  std::string model;
  std::vector<std::string> sets;
  bool json = false;
  std::string csv, plot, html;
  std::vector<std::string> signals;
};

void run_simulate(const SimulateOptions& o) {
  // --signals alone was ignored in silence; the user asked for a plot and got none.
  if (!o.signals.empty() && o.plot.empty() && o.html.empty())
    throw Error(
        "--signals chooses the signals of --plot and --html; give --plot FILE.svg or --html FILE, or omit "
        "--signals");
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets));
  warn_missing_speeds(compiled);
  const dynamics::Equations& eq = compiled.equations();
  const model::Description& d = compiled.description();
  const double t0 = d.state ? d.state->time : 0.0;

  // Progress on stderr, only once a run has taken more than a second.
  const auto t_start = std::chrono::steady_clock::now();
  bool shown = false;
  double next_report = 1.0;  // s of wall time; then every half second
  dynamics::Options options;
  options.progress = [&](double t) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    if (elapsed < next_report) return;
    next_report = elapsed + 0.5;
    shown = true;
    std::cerr << "\rkanedyn simulate: t = " << t << " of " << t0 + d.simulate->duration << " ("
              << static_cast<int>(100 * (t - t0) / d.simulate->duration) << "%)" << std::flush;
  };
  const dynamics::Result result = kanedyn::simulate(compiled, options);
  if (shown) std::cerr << "\n";

  if (!o.csv.empty()) {
    std::ofstream out(o.csv);
    if (!out) throw Error("--csv: cannot write '" + o.csv + "'");
    io::write_csv(out, eq, result);
    out.close();  // a full device fails only once the buffer is written
    if (!out) throw Error("--csv: writing '" + o.csv + "' failed (device full or not writable)");
  }
  if (!o.plot.empty()) io::plot_signals(eq, result, o.signals, o.plot);
  if (!o.html.empty()) io::write_view_page(o.html, io::simulate_view(compiled, result, o.signals));
  if (o.json) {
    std::cout << io::simulate_json(eq, result).dump(2) << "\n";
    return;
  }
  io::print_summary(std::cout, eq, result);
}
}  // namespace

void add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run the model's simulate section: motion, events, impacts, latches");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_flag("--json", o->json, "print the summary as JSON (stable keys, see docs/dynamics.md)");
  cmd->add_option("--csv", o->csv, "write the time series (t, q, u, energy, residuals) to FILE");
  cmd->add_option("--plot", o->plot, "plot signals to FILE.svg or FILE.png (gnuplot)");
  cmd->add_option("--html", o->html, "write the run's interactive page (self-contained HTML, docs/viewer.md) to FILE");
  cmd->add_option("--signals", o->signals, "signals to plot (CSV column names; default: the coordinates)")
      ->delimiter(',');
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--csv"}, {"--plot", io::OutputKind::plot}, {"--html"}});
    run_simulate(*o);
  });
}

}  // namespace kanedyn::app
