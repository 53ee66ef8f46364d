#include "commands.hpp"

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/impulse_report.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"

#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct ImpulseOptions {
  std::string model;
  std::vector<std::string> sets;
  bool json = false;
  std::string method;
};

void run_impulse(const ImpulseOptions& o) {
  model::Description d = io::load_model(o.model, io::parse_overrides(o.sets));
  if (!d.impulse) throw Error(Location{o.model, 0, 0}, "the model has no 'impulse:' section; add impacts:, applied: or activate:");
  if (!d.state) throw Error(Location{o.model, 0, 0}, "the model has no 'state:' section giving the configuration at the impulse");
  if (o.method == "minimal") d.impulse->method = model::ImpulseMethod::minimal;
  if (o.method == "nonminimal") d.impulse->method = model::ImpulseMethod::nonminimal;
  const kane::System system(d);
  kane::Workspace kws(system);
  const kane::State state = kane::prepare_state(system, kws);
  const impulse::Problem problem(system, *d.impulse);
  impulse::Workspace ws(system, problem);
  const impulse::Result result = impulse::solve(system, ws, state, problem);
  if (o.json) {
    std::cout << io::impulse_json(system, state, problem, result).dump(2) << "\n";
    for (const auto& w : result.warnings) std::cerr << "kanedyn: warning: " << w << "\n";
  } else {
    io::print_impulse_table(std::cout, system, state, problem, result);
  }
}
}  // namespace

void add_impulse_command(CLI::App& app) {
  auto o = std::make_shared<ImpulseOptions>();
  CLI::App* cmd = app.add_subcommand("impulse", "Solve the model's impulse problem (impacts, applied impulses, activation)");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_flag("--json", o->json, "print the result as JSON (stable keys, see docs/model-format.md)");
  cmd->add_option("--method", o->method, "override impulse.method")->check(CLI::IsMember({"nonminimal", "minimal"}));
  cmd->callback([o] { run_impulse(*o); });
}

}  // namespace kanedyn::app
