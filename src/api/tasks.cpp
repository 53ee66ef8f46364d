#include "kanedyn/api/tasks.hpp"

#include "kanedyn/api/checks.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/kane/mass_matrix.hpp"
#include "kanedyn/model/description.hpp"

namespace kanedyn {

kane::State file_state(const CompiledModel& model) {
  const model::Description& d = model.description();
  if (!d.state)
    throw Error(Location{d.file, 0, 0}, "the model has no 'state:' section giving the configuration at the impulse");
  kane::KinematicsWorkspace ws(model.system());
  return kane::prepare_state(model.system(), ws);
}

void prepare_state(const CompiledModel& model, kane::KinematicsWorkspace& ws, kane::State& st, Preparation how,
                   const std::vector<std::string>& given) {
  const kane::System& s = model.system();
  kane::follow_state_expressions(s, ws, st, given);
  if (how == Preparation::speeds_only) return kane::complete_speeds(s, ws, st);
  kane::complete_state(
      s, ws, st,
      how == Preparation::solve ? model::solved_coordinate_indices(model.description()) : std::vector<std::size_t>{});
}

Kinematics kinematics_at(const CompiledModel& model, kane::KinematicsWorkspace& ws, const kane::State& state) {
  const kane::System& s = model.system();
  kane::evaluate_kinematics(s, ws, state);
  kane::assemble_mass_matrix(s, ws);
  Kinematics k;
  k.Q = ws.Q;
  k.C = kane::C(s, ws);
  k.c = kane::c(s, ws);
  if (s.num_constraints() > 0) {
    kane::partition_constraints(s, ws);
    k.constrained = true;
    k.A = ws.constraints.A;
    k.B = ws.constraints.B;
  }
  for (std::size_t i = 0; i < s.points().size(); ++i) k.v_r_N.emplace_back(kane::J(s, ws, i));
  for (const kane::BodyLayout& b : s.bodies()) {
    const Eigen::Map<const Eigen::MatrixXd> w_r_B(ws.kin.data() + b.Wb, 3, static_cast<Eigen::Index>(s.nu()));
    const Eigen::Map<const Eigen::Matrix3d> R_NB(ws.kin.data() + b.R_NB);
    k.w_r_B.emplace_back(w_r_B);
    k.w_r_N.emplace_back(R_NB * w_r_B);
  }
  return k;
}

impulse::Problem impulse_problem(const CompiledModel& model, std::optional<impulse::Method> method) {
  const impulse::Problem& own = model.impulse();
  return method && *method != own.method() ? own.with_method(*method) : own;
}

impulse::Result solve_impulse(const CompiledModel& model, const kane::State& state, const impulse::Problem& problem) {
  impulse::ImpulseWorkspace ws(model.system(), problem);
  return impulse::solve(model.system(), ws, state, problem);
}

impulse::Result solve_impulse(const CompiledModel& model, const kane::State& state,
                              std::optional<impulse::Method> method) {
  const impulse::Problem& own = model.impulse();
  if (method && *method != own.method()) return solve_impulse(model, state, own.with_method(*method));
  return solve_impulse(model, state, own);
}

dynamics::Result simulate(const CompiledModel& model, const dynamics::Options& options, const kane::State* start) {
  const dynamics::Equations& eq = model.equations();
  dynamics::DynamicsWorkspace ws(eq);
  return dynamics::simulate(eq, dynamics::initial_state(eq, ws, start), options);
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

sensitivity::SweepResult sweep(const CompiledModel& model, const std::string& range_text, const std::string& option,
                               std::size_t threads, bool derivatives) {
  const sensitivity::Range range = sensitivity::parse_range(range_text, option, true);
  const std::vector<sensitivity::Variable> variables = sensitivity_variables(model);
  const sensitivity::Variable& variable =
      sensitivity::state_variable(model.system(), model.tangents(), variables, range.name, option);
  const kane::State state = file_state(model);
  require_physical(model.system(), state.parameters, variable,
                   Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(range.count), range.from, range.to), option);
  return sensitivity::sweep(model.system(), model.impulse(), model.tangents(), state, variable, range, threads,
                            derivatives);
}

namespace {
std::vector<sensitivity::Bound> optimize_bounds(const DesignStudy& study, const OptimizeRequest& request) {
  std::vector<sensitivity::Bound> bounds;
  for (const auto& text : request.over) {
    const std::string& option = request.over_option;
    const sensitivity::Range range = sensitivity::parse_range(text, option, false);
    const auto& var = sensitivity::state_variable(study.system, study.tangents, study.variables, range.name, option);
    for (const auto& b : bounds)
      if (b.variable.name == var.name) throw Error(option + " " + text + ": '" + var.name + "' is given twice");
    // The optimizer may evaluate anywhere between the bounds: a mass is checked on a grid of
    // them (exact for masses and inertias linear in the parameter, as they usually are).
    require_physical(study.system, study.state.parameters, var, Eigen::VectorXd::LinSpaced(65, range.from, range.to),
                     option);
    bounds.push_back({var, range.from, range.to});
  }
  return bounds;
}
}  // namespace

Optimization optimize(const DesignStudy& study, const OptimizeRequest& request) {
  Optimization out{sensitivity::Objective(study.system, study.problem, request.objective, request.objective_option),
                   optimize_bounds(study, request),
                   {},
                   {}};
  out.options.maximize = request.maximize;
  out.options.algorithm = request.algorithm;
  out.result = sensitivity::optimize(study.system, study.problem, study.tangents, study.state, out.objective,
                                     out.bounds, out.options);
  return out;
}

std::vector<sensitivity::Variable> batch_variables(const CompiledModel& model, const std::vector<std::string>& names,
                                                   const std::string& context) {
  const std::vector<sensitivity::Variable> all = sensitivity_variables(model);
  std::vector<sensitivity::Variable> vars;
  for (const auto& n : names)
    vars.push_back(sensitivity::state_variable(model.system(), model.tangents(), all, n, context));
  return vars;
}

sensitivity::BatchResult batch(const CompiledModel& model, const kane::State& state,
                               const std::vector<sensitivity::Variable>& variables, const Eigen::MatrixXd& values,
                               const sensitivity::BatchOptions& options) {
  return sensitivity::batch(model.system(), model.impulse(), model.tangents(), state, variables, values, options);
}

std::vector<std::size_t> solved_coordinates(const CompiledModel& model) {
  const model::Description& d = model.description();
  std::vector<std::size_t> out = model::solved_coordinate_indices(d);
  if (out.size() != d.constraints.holonomic.size())
    throw Error(d.state ? d.state->where : Location{d.file, 0, 0},
                "linearize: list under state: solve: one coordinate per holonomic constraint (" +
                    std::to_string(d.constraints.holonomic.size()) +
                    "); those coordinates follow the others and are not states of the linearization");
  return out;
}

linearize::Selection file_selection(const CompiledModel& model) {
  const model::Description& d = model.description();
  if (!d.linearize) return {};
  return {d.linearize->keep, d.linearize->inputs};
}

linearize::LinearModel linearize_at(const CompiledModel& model, const kane::State& state,
                                    const linearize::Selection& selection) {
  linearize::LinearizeWorkspace ws(model.equations(), model.linearization());
  return linearize::linearize(model.equations(), model.linearization(), ws, state, solved_coordinates(model),
                              selection);
}

linearize::VaryResult linearize_along(const CompiledModel& model, const kane::State& state,
                                      const linearize::Selection& selection, const std::string& range_text,
                                      const std::string& option) {
  const sensitivity::Range range = sensitivity::parse_range(range_text, option, true);
  std::vector<double> values;
  for (std::size_t i = 0; i < range.count; ++i)
    values.push_back(range.count == 1 ? range.from
                                      : range.from + (range.to - range.from) * static_cast<double>(i) /
                                                         static_cast<double>(range.count - 1));
  return linearize::vary(model.equations(), model.linearization(), state, solved_coordinates(model), selection,
                         range.name, values, option);
}

}  // namespace kanedyn
