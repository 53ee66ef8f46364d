#include "kanedyn/api/compiled_model.hpp"

#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/compile_equations.hpp"
#include "kanedyn/impulse/compile_problem.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/linearize/compile_linearization.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/sensitivity/compile_tangents.hpp"
#include "kanedyn/symbolic/guard.hpp"

namespace kanedyn {

namespace {
Location file_of(const model::Description& d) { return Location{d.file, 0, 0}; }

// The coordinates the state's `solve:` lists, one per holonomic constraint: the ones that follow
// the others along the constraints when a sensitivity moves the configuration.
std::vector<std::size_t> solved_coordinates(const model::Description& d) {
  if (!d.state) throw Error(file_of(d), "the model has no 'state:' section giving the configuration at the impulse");
  std::vector<std::size_t> out = model::solved_coordinate_indices(d);
  if (out.size() != d.constraints.holonomic.size())
    throw Error(d.state->where, "state: solve: lists " + std::to_string(out.size()) + " coordinate(s) for " +
                                    std::to_string(d.constraints.holonomic.size()) +
                                    " holonomic constraint(s); sensitivities move along the constraints, so list one "
                                    "coordinate per constraint for them to determine");
  return out;
}
}  // namespace

const impulse::Problem& CompiledModel::impulse() const {
  if (!problem_)
    throw Error(file_of(description()), "the model has no 'impulse:' section; add impacts:, applied: or activate:");
  return *problem_;
}

const dynamics::Equations& CompiledModel::equations() const {
  if (!equations_)
    throw Error(file_of(description()),
                "the model has no 'simulate:' section (duration:, integrator:, contacts:, events:)");
  return *equations_;
}

const sensitivity::Tangents& CompiledModel::tangents() const {
  KANEDYN_THROW_UNLESS(tangents_ != nullptr, "the model was compiled without tangents (CompileOptions::tangents)");
  return *tangents_;
}

const linearize::Linearization& CompiledModel::linearization() const {
  KANEDYN_THROW_UNLESS(linearization_ != nullptr,
                       "the model was compiled without the linearization (CompileOptions::linearization)");
  return *linearization_;
}

// The derivation locates what it can (a frame, a point: kane::derive); a GiNaC or CLN exception
// from any later stage is located at the model file.
CompiledModel compile_model(model::Description description, const CompileOptions& options) {
  auto d = std::make_shared<const model::Description>(std::move(description));
  return symbolic::guarded(Location{d->file, 0, 0}, "cannot derive the model's equations", [&] {
    auto symbolic = std::make_shared<SymbolicModel>();
    symbolic->derivation = kane::derive(*d);
    kane::CompiledSystem cs = kane::compile_system(d, symbolic->derivation);

    CompiledModel m;
    m.system_ = std::make_shared<const kane::System>(cs.system);
    const bool tangents = options.tangents || (options.tangents_if_possible && d->impulse && d->state &&
                                               d->state->solve.size() == d->constraints.holonomic.size());
    if (d->impulse) {
      impulse::CompiledProblem cp = impulse::compile_problem(*m.system_, symbolic->derivation, *d->impulse);
      if (tangents)
        m.tangents_ = std::make_shared<const sensitivity::Tangents>(
            sensitivity::compile_tangents(cs, cp, solved_coordinates(*d)));
      m.problem_ = std::make_shared<const impulse::Problem>(std::move(cp.problem));
    } else if (options.tangents) {
      m.impulse();  // throws the missing-section message
    }
    if (d->simulate || options.equations || options.linearization) {
      const model::SimulateSpec spec = d->simulate ? *d->simulate : model::SimulateSpec{};
      dynamics::CompiledEquations ce = dynamics::compile_equations(*m.system_, symbolic->derivation, spec);
      m.equations_ = std::make_shared<const dynamics::Equations>(std::move(ce.equations));
      if (options.linearization)
        m.linearization_ = std::make_shared<const linearize::Linearization>(
            linearize::compile_linearization(*m.system_, ce.derivation, ce.forces));
      symbolic->dynamics = SymbolicModel::Dynamics{std::move(ce.derivation), std::move(ce.forces)};
    }
    m.symbolic_ = std::move(symbolic);
    return m;
  });
}

CompiledModel with_linearization(const CompiledModel& model) {
  if (model.linearization_) return model;
  const model::Description& d = model.description();
  return symbolic::guarded(Location{d.file, 0, 0}, "cannot derive the model's linearization", [&] {
    CompiledModel m = model;
    auto symbolic = std::make_shared<SymbolicModel>(*model.symbolic_);
    if (!symbolic->dynamics) {
      const model::SimulateSpec spec = d.simulate ? *d.simulate : model::SimulateSpec{};
      dynamics::CompiledEquations ce = dynamics::compile_equations(*m.system_, symbolic->derivation, spec);
      m.equations_ = std::make_shared<const dynamics::Equations>(std::move(ce.equations));
      symbolic->dynamics = SymbolicModel::Dynamics{std::move(ce.derivation), std::move(ce.forces)};
    }
    m.linearization_ = std::make_shared<const linearize::Linearization>(
        linearize::compile_linearization(*m.system_, symbolic->dynamics->derivation, symbolic->dynamics->forces));
    m.symbolic_ = std::move(symbolic);
    return m;
  });
}

bool CompiledModel::has_state() const { return description().state.has_value(); }

ModelNames model_names(const CompiledModel& m) {
  const model::Description& d = m.description();
  const kane::System& s = m.system();
  ModelNames n;
  n.model = d.name;
  n.file = d.file;
  n.coordinates = d.coordinate_names;
  n.speeds = d.speed_names;
  n.parameters = d.parameter_names;
  if (m.has_impulse())
    for (const auto& i : m.impulse().impacts()) n.impacts.push_back(i.name);
  for (auto i : s.independent()) n.independent_speeds.push_back(d.speed_names[i]);
  for (auto i : s.dependent()) n.dependent_speeds.push_back(d.speed_names[i]);
  if (d.state) n.solved_coordinates = d.state->solve;
  for (const auto& p : d.points) n.points.push_back(p.name);
  for (const auto& b : d.bodies) n.bodies.push_back(b.name);
  return n;
}

}  // namespace kanedyn
