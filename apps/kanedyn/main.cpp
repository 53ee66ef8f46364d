#include "commands.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/suggest.hpp"

#include <iostream>
#include <new>
#include <string>
#include <vector>

namespace {
// "kanedyn impulses FILE": CLI11 says only "A subcommand is required"; name the word and the
// nearest command instead.
void require_known_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return;
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  const std::string word = argv[1];
  for (const auto& n : names)
    if (n == word) return;
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw kanedyn::Error("unknown command '" + word + "'" + kanedyn::did_you_mean(word, names) + " (commands: " + list +
                       "; kanedyn --help)");
}
}  // namespace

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
    require_known_command(app, argc, argv);
    app.parse(argc, argv);
    std::cout.flush();  // a full device or a closed pipe fails only once the buffer is written
    if (!std::cout) throw kanedyn::Error("writing the standard output failed (device full or closed)");
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, ...) for a bad option: status 1 like every input error
    // (docs/reliability.md); --help and --version stay 0.
    return app.exit(e) == 0 ? 0 : 1;
  } catch (const kanedyn::Error& e) {
    std::cerr << "kanedyn: " << kanedyn::io::terminal_text(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "kanedyn: error: out of memory: the model or the run is too large for this machine's memory "
                 "(see the limits in docs/reliability.md)\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "kanedyn: internal error: " << kanedyn::io::terminal_text(e.what()) << "\n";
    return 3;
  }
  return 0;
}
