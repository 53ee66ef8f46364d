#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/linearize_report.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>

namespace kanedyn::app {

namespace {
struct LinearizeOptions {
  std::string model, vary, csv, plot, keep, inputs;
  std::vector<std::string> sets;
  bool json = false;
};

std::vector<std::string> split_names(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

template <typename Write>
void to_file_or_stdout(const std::string& path, Write write) {
  if (path.empty() || path == "-") return write(std::cout);
  std::ofstream f(path);
  if (!f) throw Error("--csv: cannot write '" + path + "'");
  write(f);
}

void run_linearize(const LinearizeOptions& o) {
  if (!o.plot.empty() && o.vary.empty())
    throw Error("--plot draws eigenvalues against --vary; give --vary NAME=FROM:TO:COUNT");
  const CompiledModel m = kanedyn::load(o.model, io::parse_overrides(o.sets), {.linearization = true});
  const kane::State state = kanedyn::file_state(m);
  linearize::Selection selection = kanedyn::file_selection(m);
  if (!o.keep.empty()) selection.keep = split_names(o.keep);
  if (!o.inputs.empty()) selection.inputs = split_names(o.inputs);
  const std::string& name = m.description().name;
  if (o.vary.empty()) {
    const linearize::LinearModel lm = kanedyn::linearize_at(m, state, selection);
    if (o.json) std::cout << io::linearization_json(name, lm).dump(2) << "\n";
    else if (o.csv.empty()) io::print_linearization(std::cout, name, lm);
    if (!o.csv.empty()) to_file_or_stdout(o.csv, [&](std::ostream& os) { io::write_linearization_csv(os, lm); });
    return;
  }
  const linearize::VaryResult r = kanedyn::linearize_along(m, state, selection, o.vary, "--vary");
  if (o.json) std::cout << io::vary_json(name, r).dump(2) << "\n";
  else io::print_crossings(std::cout, r);
  if (!o.csv.empty()) to_file_or_stdout(o.csv, [&](std::ostream& os) { io::write_vary_csv(os, r); });
  if (!o.plot.empty()) io::plot_eigenvalues(o.plot, name, r);
}
}  // namespace

void add_linearize_command(CLI::App& app) {
  auto o = std::make_shared<LinearizeOptions>();
  CLI::App* cmd = app.add_subcommand(
      "linearize", "Linearize the equations of motion about the model's state: A, B, eigenvalues, M, C, K");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_option("--keep", o->keep,
                  "comma-separated coordinates and speeds to keep (default: linearize.keep, else cyclic coordinates "
                  "and decoupled conserved speeds are dropped)");
  cmd->add_option("--inputs", o->inputs,
                  "comma-separated parameters that are the inputs w (default: linearize.inputs)");
  cmd->add_option("--vary", o->vary,
                  "NAME=FROM:TO:COUNT: eigenvalues on a grid of a parameter, independent coordinate or speed, and "
                  "where a real part crosses zero (bisection)");
  cmd->add_option("--plot", o->plot, "with --vary: plot real and imaginary parts of the eigenvalues (.svg or .png)");
  cmd->add_option("--csv", o->csv,
                  "write the matrices (or with --vary the eigenvalue table) as CSV to FILE ('-': stdout)");
  cmd->add_flag("--json", o->json, "print the result as JSON (stable keys, see docs/model-format.md)");
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--csv", io::OutputKind::file_or_stdout}, {"--plot", io::OutputKind::plot}});
    run_linearize(*o);
  });
}

}  // namespace kanedyn::app
