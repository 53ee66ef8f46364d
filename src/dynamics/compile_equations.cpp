#include "kanedyn/dynamics/compile_equations.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/impulse/compile_problem.hpp"
#include "kanedyn/kane/compile_system.hpp"

namespace kanedyn::dynamics {

using GiNaC::ex;

struct EquationsCompiler {
  static CompiledEquations run(const kane::System& system, const kane::Derivation& derivation,
                               const model::SimulateSpec& spec);
};

CompiledEquations compile_equations(const kane::System& system, const kane::Derivation& derivation,
                                    const model::SimulateSpec& spec) {
  return EquationsCompiler::run(system, derivation, spec);
}

CompiledEquations EquationsCompiler::run(const kane::System& system, const kane::Derivation& derivation,
                                         const model::SimulateSpec& spec) {
  CompiledEquations out{Equations{}, derivation, {}};
  Equations& eq = out.equations;
  eq.system_ = &system;
  eq.spec_ = std::make_shared<const model::SimulateSpec>(spec);
  const model::Description& d = system.description();
  kane::Derivation& der = out.derivation;
  out.forces = derive_generalized_forces(d, der);
  eq.has_loads_ = !d.loads.empty();
  TimeDerivative D(d, der);
  const std::size_t nq = system.nq(), nu = system.nu();

  // The constraint behind each switchable row, in rows_ order.
  std::vector<model::Constraint> constraints;
  auto add_rows = [&](const model::ConstraintSet& set, int event) {
    std::size_t k = 0;
    for (const auto* list : {&set.holonomic, &set.nonholonomic})
      for (const auto& c : *list) {
        SwitchRow row;
        row.name = c.name;
        row.holonomic = list == &set.holonomic;
        row.dependent = d.speed_index(set.dependent[k++]);
        row.event = event;
        eq.rows_.push_back(std::move(row));
        constraints.push_back(c);
      }
  };
  for (std::size_t e = 0; e < spec.events.size(); ++e) add_rows(spec.events[e].activate, static_cast<int>(e));
  for (std::size_t c = 0; c < spec.contacts.size(); ++c) {
    SwitchRow row;
    row.name = spec.contacts[c].name;
    row.contact = static_cast<int>(c);
    eq.rows_.push_back(std::move(row));
    constraints.push_back({spec.contacts[c].name, spec.contacts[c].gap, std::nullopt});
  }

  std::vector<GiNaC::symbol> inputs = kane::tape_inputs(d);
  inputs.insert(inputs.end(), d.speeds.begin(), d.speeds.end());
  // g = d/dt (C u + c) at u' = 0: with it the differentiated constraints read C u' = -g.
  auto g_of = [&](const std::vector<ex>& C, const ex& c) {
    ex row = c;
    for (std::size_t r = 0; r < nu; ++r) row += C[r] * d.speeds[r];
    return D(der.graph.name(row, "Cu"));
  };
  compile::Outputs dyn, jump;
  for (const auto& e : out.forces.F) dyn.place(e);
  for (const auto& e : out.forces.L) dyn.place(e);
  dyn.place(out.forces.V);
  for (std::size_t i = 0; i < der.C.size(); ++i) dyn.place(g_of(der.C[i], der.c[i]));
  for (const auto& c : spec.contacts)
    for (const auto& e : impulse::unit_normal(d, der, c.normal)) jump.place(e);
  for (std::size_t k = 0; k < eq.rows_.size(); ++k) {
    SwitchRow& row = eq.rows_[k];
    const model::Constraint& constraint = constraints[k];
    model::ConstraintSet one;
    (row.holonomic ? one.holonomic : one.nonholonomic).push_back(constraint);
    const kane::ConstraintRows cr = kane::constraint_rows(d, der, one);
    row.C = dyn.size();
    for (std::size_t r = 0; r < nu; ++r) dyn.place(cr.C[0][r]);
    dyn.place(cr.c[0]);
    dyn.place(g_of(cr.C[0], cr.c[0]));
    row.jump_C = jump.size();
    for (std::size_t r = 0; r < nu; ++r) jump.place(cr.C[0][r]);
    jump.place(cr.c[0]);
    if (row.holonomic) {
      const ex f = kane::holonomic_function(d, der, constraint);
      dyn.place(f);
      for (std::size_t j = 0; j < nq; ++j) dyn.place(der.graph.diff(f, d.coordinates[j]));
      jump.place(f);
    }
  }
  eq.tape_ = compile::TapeBuilder::from(inputs, &der.graph, dyn);

  compile::Outputs roots;
  for (const auto& e : spec.events) roots.place(e.when.value);
  for (const auto& c : spec.contacts) roots.place(c.gap.value);
  eq.event_tape_ = compile::TapeBuilder::from(inputs, &der.graph, roots);
  eq.jump_tape_ =
      std::make_shared<const compile::Tape>(compile::TapeBuilder::from(kane::tape_inputs(d), &der.graph, jump));
  return out;
}

}  // namespace kanedyn::dynamics
