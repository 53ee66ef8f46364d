#include "checks.hpp"
#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/io/sensitivity_report.hpp"
#include "kanedyn/kanedyn.hpp"

#include <iostream>
#include <memory>

namespace kanedyn::app {

namespace {
struct SensitivityOptions {
  std::string model;
  std::vector<std::string> sets;
  bool json = false;
};

void run_sensitivity(const SensitivityOptions& o) {
  const DesignStudy study = design_study(o.model, io::parse_overrides(o.sets));
  const auto& vars = study.variables;
  const sensitivity::Jacobians J =
      naming_sets(o.sets, [&] { return kanedyn::jacobians(study.model, study.state, vars); });
  if (o.json) std::cout << io::jacobians_json(study.system, study.problem, vars, J).dump(2) << "\n";
  else io::print_jacobians(std::cout, study.system, study.problem, vars, J);
  print_warnings(J.result.warnings);
}
}  // namespace

void add_sensitivity_command(CLI::App& app) {
  auto o = std::make_shared<SensitivityOptions>();
  CLI::App* cmd =
      app.add_subcommand("sensitivity", "Jacobians of the exit speeds and impulses of the model's impulse problem");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_flag("--json", o->json,
                "print {d_speeds_after: {SPEED: {VARIABLE: value}}, d_impulses: {IMPULSE: {VARIABLE: value}}, ...}");
  cmd->callback([o] { run_sensitivity(*o); });
}

}  // namespace kanedyn::app
