#include "commands.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <nlohmann/json.hpp>

#include <iomanip>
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
  const CompiledModel compiled = kanedyn::load(o.model, io::parse_overrides(o.sets), {.tangents = true});
  const kane::State state = kanedyn::file_state(compiled);
  const std::vector<sensitivity::Variable> vars = kanedyn::sensitivity_variables(compiled);
  const sensitivity::Jacobians J = kanedyn::jacobians(compiled, state, vars);
  const auto& speeds = compiled.system().description().speed_names;
  const auto& impacts = compiled.impulse().impacts();
  auto row = [&](auto value) {
    nlohmann::json r = nlohmann::json::object();
    for (std::size_t j = 0; j < vars.size(); ++j) r[vars[j].name] = value(static_cast<Eigen::Index>(j)) + 0.0;  // no -0
    return r;
  };
  if (o.json) {
    nlohmann::json out;
    out["d_speeds_after"] = nlohmann::json::object();
    for (std::size_t r = 0; r < speeds.size(); ++r)
      out["d_speeds_after"][speeds[r]] = row([&](Eigen::Index j) { return J.d_speeds_after(static_cast<Eigen::Index>(r), j); });
    out["d_impulses"] = nlohmann::json::object();
    for (std::size_t c = 0; c < impacts.size(); ++c)
      out["d_impulses"][impacts[c].name] = row([&](Eigen::Index j) { return J.d_impulses(static_cast<Eigen::Index>(c), j); });
    out["d_kinetic_energy_before"] = row([&](Eigen::Index j) { return J.d_kinetic_energy_before[j]; });
    out["d_kinetic_energy_after"] = row([&](Eigen::Index j) { return J.d_kinetic_energy_after[j]; });
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "Jacobians of the impulse problem of " << compiled.system().description().name << "\n"
            << "(rows: quantities after the instant; columns: variables; dependent coordinates follow the holonomic\n"
            << " constraints, dependent speeds before follow the constraints in force before the instant)\n\n";
  std::cout << std::setw(14) << "";
  for (const auto& v : vars) std::cout << std::setw(std::max<int>(14, static_cast<int>(v.name.size()) + 2)) << v.name;
  std::cout << "\n" << std::setprecision(6);
  auto print = [&](const std::string& label, auto value) {
    std::cout << std::setw(14) << label;
    for (std::size_t j = 0; j < vars.size(); ++j)
      std::cout << std::setw(std::max<int>(14, static_cast<int>(vars[j].name.size()) + 2)) << value(static_cast<Eigen::Index>(j)) + 0.0;
    std::cout << "\n";
  };
  for (std::size_t r = 0; r < speeds.size(); ++r)
    print(speeds[r] + " after", [&](Eigen::Index j) { return J.d_speeds_after(static_cast<Eigen::Index>(r), j); });
  for (std::size_t c = 0; c < impacts.size(); ++c)
    print(impacts[c].name, [&](Eigen::Index j) { return J.d_impulses(static_cast<Eigen::Index>(c), j); });
  print("KE after", [&](Eigen::Index j) { return J.d_kinetic_energy_after[j]; });
  print("KE lost", [&](Eigen::Index j) { return J.d_kinetic_energy_before[j] - J.d_kinetic_energy_after[j]; });
}
}  // namespace

void add_sensitivity_command(CLI::App& app) {
  auto o = std::make_shared<SensitivityOptions>();
  CLI::App* cmd = app.add_subcommand("sensitivity", "Jacobians of the exit speeds and impulses of the model's impulse problem");
  cmd->add_option("model", o->model, "model file (YAML)")->required();
  cmd->add_option("--set", o->sets, "override a parameter or state value: NAME=VALUE (repeatable)");
  cmd->add_flag("--json", o->json, "print {d_speeds_after: {SPEED: {VARIABLE: value}}, d_impulses: {IMPULSE: {VARIABLE: value}}, ...}");
  cmd->callback([o] { run_sensitivity(*o); });
}

}  // namespace kanedyn::app
