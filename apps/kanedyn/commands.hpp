// Subcommands of the kanedyn program. Each adds itself to the app; its callback throws
// kanedyn::Error for anything the user can fix, and main turns that into a message and exit 1.
#pragma once

#include <CLI/CLI.hpp>

namespace kanedyn::app {

void add_impulse_command(CLI::App& app);
void add_equations_command(CLI::App& app);
void add_attitude_command(CLI::App& app);
void add_sensitivity_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_optimize_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_linearize_command(CLI::App& app);
void add_codegen_command(CLI::App& app);

}  // namespace kanedyn::app
