#include "commands.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/io/escape.hpp"

#include <iostream>

int main(int argc, char** argv) {
  CLI::App app{"kanedyn: constrained multibody dynamics by Kane's method"};
  app.require_subcommand(1);
  kanedyn::app::add_impulse_command(app);
  kanedyn::app::add_equations_command(app);
  kanedyn::app::add_attitude_command(app);
  kanedyn::app::add_sensitivity_command(app);
  kanedyn::app::add_sweep_command(app);
  kanedyn::app::add_optimize_command(app);
  kanedyn::app::add_simulate_command(app);
  kanedyn::app::add_linearize_command(app);
  kanedyn::app::add_codegen_command(app);
  try {
    app.parse(argc, argv);
    std::cout.flush();  // a full device or a closed pipe fails only once the buffer is written
    if (!std::cout) throw kanedyn::Error("writing the standard output failed (device full or closed)");
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const kanedyn::Error& e) {
    std::cerr << "kanedyn: " << kanedyn::io::terminal_text(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "kanedyn: internal error: " << kanedyn::io::terminal_text(e.what()) << "\n";
    return 3;
  }
  return 0;
}
