#include "kanedyn/dynamics/equations.hpp"

namespace kanedyn::dynamics {

using GiNaC::ex;

Equations::Equations(const kane::System& system, const model::SimulateSpec& spec)
    : system_(&system), spec_(spec), derivation_(system.derivation()) {
  const model::Description& d = system.description();
  kane::Derivation& der = derivation_;
  forces_ = derive_generalized_forces(d, der);
  has_loads_ = !d.loads.empty();
  TimeDerivative D(d, der);

  auto add_rows = [&](const model::ConstraintSet& set, int event) {
    std::size_t k = 0;
    for (const auto* list : {&set.holonomic, &set.nonholonomic})
      for (const auto& c : *list) {
        SwitchRow row;
        row.constraint = c;
        row.holonomic = list == &set.holonomic;
        row.dependent = d.speed_index(set.dependent[k++]);
        row.event = event;
        rows_.push_back(std::move(row));
      }
  };
  for (std::size_t e = 0; e < spec.events.size(); ++e) add_rows(spec.events[e].activate, static_cast<int>(e));
  for (std::size_t c = 0; c < spec.contacts.size(); ++c) {
    SwitchRow row;
    row.constraint = {spec.contacts[c].name, spec.contacts[c].gap};
    row.contact = static_cast<int>(c);
    rows_.push_back(std::move(row));
  }

  std::vector<GiNaC::symbol> inputs = system.tape_inputs();
  inputs.insert(inputs.end(), d.speeds.begin(), d.speeds.end());
  compile::TapeBuilder b(inputs, &der.graph);
  std::size_t next = 0;
  auto place = [&](const ex& e) {
    b.add_output(e);
    return next++;
  };
  // g = d/dt (C u + c) at u' = 0: with it the differentiated constraints read C u' = -g.
  auto g_of = [&](const std::vector<ex>& C, const ex& c) {
    ex row = c;
    for (std::size_t r = 0; r < nu(); ++r) row += C[r] * d.speeds[r];
    return D(der.graph.name(row, "Cu"));
  };
  for (const auto& e : forces_.F) place(e);
  for (const auto& e : forces_.L) place(e);
  place(forces_.V);
  for (std::size_t i = 0; i < der.C.size(); ++i) place(g_of(der.C[i], der.c[i]));
  for (auto& row : rows_) {
    model::ConstraintSet one;
    (row.holonomic ? one.holonomic : one.nonholonomic).push_back(row.constraint);
    const kane::ConstraintRows cr = kane::constraint_rows(d, der, one);
    row.C = next;
    for (std::size_t r = 0; r < nu(); ++r) place(cr.C[0][r]);
    place(cr.c[0]);
    place(g_of(cr.C[0], cr.c[0]));
    if (row.holonomic) {
      place(row.constraint.expr.value);
      for (std::size_t j = 0; j < nq(); ++j) place(der.graph.diff(row.constraint.expr.value, d.coordinates[j]));
    }
  }
  tape_ = std::move(b).build();

  compile::TapeBuilder eb(inputs, &der.graph);
  for (const auto& e : spec.events) eb.add_output(e.when.value);
  for (const auto& c : spec.contacts) eb.add_output(c.gap.value);
  event_tape_ = std::move(eb).build();
}

}  // namespace kanedyn::dynamics
