#include "commands.hpp"

#include "kanedyn/io/equations_report.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <unistd.h>
#include <iostream>
#include <memory>

namespace kanedyn::app {

void add_equations_command(CLI::App& app) {
  struct Options {
    std::string model;
    std::vector<std::string> sets;
    bool latex = false;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd =
      app.add_subcommand("equations", "Print the derived kinematics, partial velocities, Q and constraint matrices");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "not available: the equations are printed symbolically (rejected with a message)");
  cmd->add_flag("--latex", o->latex, "print LaTeX (align* blocks) instead of plain text");
  cmd->callback([o] {
    // The equations are symbolic in every parameter and state name: a value would change nothing.
    if (!o->sets.empty())
      throw Error("--set " + o->sets.front() +
                  ": equations prints the equations symbolically, in the names of the parameters and the state, so "
                  "a value has no effect here; use --set with impulse, simulate, sensitivity, sweep or optimize");
    const CompiledModel compiled = kanedyn::load(o->model, io::parse_overrides(o->sets));
    // Progress only on a terminal: a log or a pipe gets the equations alone.
    io::print_equations(std::cout, compiled, o->latex ? io::EquationStyle::latex : io::EquationStyle::plain,
                        isatty(STDERR_FILENO) ? &std::cerr : nullptr);
  });
}

}  // namespace kanedyn::app
