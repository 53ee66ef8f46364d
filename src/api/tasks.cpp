#include "kanedyn/api/tasks.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/model/description.hpp"

namespace kanedyn {

CompiledModel load(const std::string& path, const Overrides& overrides, const CompileOptions& options) {
  return compile_model(io::load_model(path, overrides), options);
}

CompiledModel loads(const std::string& yaml, const std::string& name, const Overrides& overrides,
                    const CompileOptions& options) {
  return compile_model(io::load_model_from_string(yaml, name, overrides), options);
}

kane::State file_state(const CompiledModel& model) {
  const model::Description& d = model.description();
  if (!d.state)
    throw Error(Location{d.file, 0, 0}, "the model has no 'state:' section giving the configuration at the impulse");
  kane::KinematicsWorkspace ws(model.system());
  return kane::prepare_state(model.system(), ws);
}

impulse::Result solve_impulse(const CompiledModel& model, const kane::State& state,
                              std::optional<impulse::Method> method) {
  const impulse::Problem& own = model.impulse();
  if (method && *method != own.method()) {
    const impulse::Problem other = own.with_method(*method);
    impulse::ImpulseWorkspace ws(model.system(), other);
    return impulse::solve(model.system(), ws, state, other);
  }
  impulse::ImpulseWorkspace ws(model.system(), own);
  return impulse::solve(model.system(), ws, state, own);
}

dynamics::Result simulate(const CompiledModel& model, const dynamics::Options& options) {
  const dynamics::Equations& eq = model.equations();
  dynamics::DynamicsWorkspace ws(eq);
  const kane::State start = dynamics::initial_state(eq, ws);
  return dynamics::simulate(eq, start, options);
}

std::vector<sensitivity::Variable> sensitivity_variables(const CompiledModel& model) {
  return sensitivity::all_variables(model.system(), model.impulse(), model.tangents());
}

sensitivity::Jacobians jacobians(const CompiledModel& model, const kane::State& state,
                                 const std::vector<sensitivity::Variable>& variables) {
  const std::vector<sensitivity::Variable> all = variables.empty() ? sensitivity_variables(model) : variables;
  sensitivity::SensitivityWorkspace ws(model.system(), model.impulse(), model.tangents(), all.size());
  sensitivity::Jacobians out;
  sensitivity::jacobians(model.system(), ws, state, model.impulse(), model.tangents(), all, out);
  return out;
}

DesignStudy::DesignStudy(CompiledModel compiled)
    : model(std::move(compiled)),
      system(model.system()),
      problem(model.impulse()),
      tangents(model.tangents()),
      state(file_state(model)),
      variables(sensitivity_variables(model)) {}

DesignStudy design_study(const std::string& path, const Overrides& overrides) {
  return DesignStudy(load(path, overrides, {.tangents = true}));
}

sensitivity::SweepResult sweep(const CompiledModel& model, const std::string& range_text, const std::string& option,
                               std::size_t threads, bool derivatives) {
  const sensitivity::Range range = sensitivity::parse_range(range_text, option, true);
  const std::vector<sensitivity::Variable> variables = sensitivity_variables(model);
  const sensitivity::Variable& variable =
      sensitivity::state_variable(model.system(), model.tangents(), variables, range.name, option);
  return sensitivity::sweep(model.system(), model.impulse(), model.tangents(), file_state(model), variable, range,
                            threads, derivatives);
}

}  // namespace kanedyn
