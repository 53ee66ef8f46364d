#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/html_report.hpp"
#include "kanedyn/io/impulse_report.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct ImpulseOptions {
  std::string model;
  std::vector<std::string> sets;
  bool json = false;
  std::string method, html;
};

void run_impulse(const ImpulseOptions& o) {
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets));
  warn_missing_speeds(compiled);
  std::optional<impulse::Method> method;
  if (!o.method.empty()) method = impulse::parse_method(o.method);
  const impulse::Problem problem = impulse_problem(compiled, method);
  const kane::State state = kanedyn::file_state(compiled);
  const kane::System& system = compiled.system();
  const impulse::Result result = naming_sets(o.sets, [&] { return solve_impulse(compiled, state, problem); });
  if (!o.html.empty()) io::write_view_page(o.html, io::impulse_view(compiled, state, problem, result));
  if (o.json) {
    std::cout << io::impulse_json(system, state, problem, result).dump(2) << "\n";
    print_warnings(result.warnings);
  } else {
    io::print_impulse_table(std::cout, system, state, problem, result);
  }
}
}  // namespace

void add_impulse_command(CLI::App& app) {
  auto o = std::make_shared<ImpulseOptions>();
  CLI::App* cmd =
      app.add_subcommand("impulse", "Solve the model's impulse problem (impacts, applied impulses, activation)");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_flag("--json", o->json, "print the result as JSON (stable keys, see docs/model-format.md)");
  cmd->add_option("--method", o->method, "override impulse.method")->check(CLI::IsMember(impulse::method_names()));
  cmd->add_option("--html", o->html,
                  "write the instant's interactive page (self-contained HTML, docs/viewer.md) to FILE");
  cmd->callback([o, cmd] {
    check_output_options(*cmd, {{"--html"}});
    run_impulse(*o);
  });
}

}  // namespace kanedyn::app
