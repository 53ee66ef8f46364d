#include "kanedyn/dynamics/compile_equations.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/error.hpp"
#include "kanedyn/impulse/compile_problem.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/linalg.hpp"
#include "kanedyn/model/description.hpp"

namespace kanedyn::dynamics {

using GiNaC::ex;

namespace {

bool is_zero(const kane::Vec3& v) { return v[0].is_zero() && v[1].is_zero() && v[2].is_zero(); }

// Whether the recursion of recursive_forces.hpp gives L: a hinge tree whose mass points and
// bodies move with no explicit-time terms (the recursion has no velocity or acceleration
// remainders), so that the pass over the axes and pivots is the whole of each acceleration.
bool recursion_applies(const kane::System& s, const kane::Derivation& der) {
  const kane::CompositeLayout& cl = s.composite();
  if (cl.order.empty()) return false;
  const GiNaC::symbol& t = s.description().time;
  for (const kane::CompositeMember& mb : cl.members) {
    const std::size_t point = mb.body ? s.bodies()[mb.index].point : s.particles()[mb.index].point;
    const kane::Vec3& p = der.points[point].p_NoP_N;
    if (!is_zero(der.points[point].v_NP_N.remainder) || der.graph.depends_on(p[0], t) ||
        der.graph.depends_on(p[1], t) || der.graph.depends_on(p[2], t))
      return false;
    if (mb.body && !is_zero(der.bodies[mb.index].w_NB_B.remainder)) return false;
  }
  return true;
}

// Estimated work of the two: the tape's interpreted terms of each mass point's acceleration and
// weight against its partial velocities (per speed of its support, and of a body's angular
// support), against the recursion's fixed work per speed, per member and per body's inertia.
// Calibrated on the chain (bench_dynamics BM_ChainRhsRecursion against BM_ChainRhsTape; figures in
// docs/performance.md, "Figures behind choices in the code"): the two are even at two speeds and
// the recursion gains from there on, so it is chosen from about three speeds' support on.
bool recursion_is_cheaper(const kane::System& s) {
  constexpr std::size_t kTapePerSpeed = 50, kRecursionPerSpeed = 40, kRecursionPerMember = 40, kRecursionPerBody = 40;
  std::size_t tape = 0;
  for (const auto& p : s.particles()) tape += s.points()[p.point].last_speed - s.points()[p.point].first_speed;
  for (const auto& b : s.bodies())
    tape += s.points()[b.point].last_speed - s.points()[b.point].first_speed + b.last_speed - b.first_speed;
  const kane::CompositeLayout& cl = s.composite();
  const std::size_t recursion = kRecursionPerSpeed * cl.order.size() + kRecursionPerMember * cl.members.size() +
                                kRecursionPerBody * s.bodies().size();
  return recursion < kTapePerSpeed * tape;
}

// The articulated-body pass against assembling Q and factoring it, calibrated on the chain
// (bench_dynamics; figures in docs/performance.md, "Figures behind choices in the code"): the
// unrolled LU of DenseLU's fixed sizes beats the pass, the two are even at N = 8, and Cholesky
// above DenseLU's sizes is slower than the pass.
bool articulated_is_cheaper(const kane::System& s) { return use_cholesky(Eigen::Index(s.nu())); }

}  // namespace

struct EquationsCompiler {
  static CompiledEquations run(const kane::System& system, const kane::Derivation& derivation,
                               const model::SimulateSpec& spec, const Formulation& formulation);
};

CompiledEquations compile_equations(const kane::System& system, const kane::Derivation& derivation,
                                    const model::SimulateSpec& spec, const Formulation& formulation) {
  return EquationsCompiler::run(system, derivation, spec, formulation);
}

CompiledEquations EquationsCompiler::run(const kane::System& system, const kane::Derivation& derivation,
                                         const model::SimulateSpec& spec, const Formulation& formulation) {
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
  const bool applies = recursion_applies(system, derivation);
  if (formulation.inertia == InertiaForces::recursion && !applies)
    throw Error("the recursive inertia forces need a tree of hinges none of whose mass moves in explicit time");
  eq.inertia_forces_ = formulation.inertia.value_or(applies && recursion_is_cheaper(system) ? InertiaForces::recursion
                                                                                            : InertiaForces::tape);
  const bool articulated_applies = eq.inertia_forces_ == InertiaForces::recursion && system.num_constraints() == 0;
  if (formulation.accelerations == Accelerations::articulated_body && !articulated_applies)
    throw Error("the articulated-body accelerations need the recursive inertia forces and a model with no constraint");
  eq.accelerations_ = formulation.accelerations.value_or(articulated_applies && articulated_is_cheaper(system)
                                                             ? Accelerations::articulated_body
                                                             : Accelerations::factorization);
  const bool tape_L = eq.inertia_forces_ == InertiaForces::tape;
  compile::Outputs dyn, jump;
  for (const auto& e : tape_L ? out.forces.F : out.forces.F_without_gravity) dyn.place(e);
  if (tape_L)
    for (const auto& e : out.forces.L) dyn.place(e);
  if (!tape_L)
    for (const auto& e : out.forces.g_N) dyn.place(e);
  for (std::size_t i = 0; i < der.C.size(); ++i) dyn.place(g_of(der.C[i], der.c[i]));
  for (const auto& c : spec.contacts)
    for (const auto& e : impulse::unit_normal(d, der, c.normal)) jump.place(e);
  eq.num_contacts_ = spec.contacts.size();
  for (const auto& c : spec.contacts) jump.place(c.restitution.value);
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
  compile::Outputs energy;
  energy.place(out.forces.V);
  eq.energy_tape_ = compile::TapeBuilder::from(inputs, &der.graph, energy);

  compile::Outputs roots;
  for (const auto& e : spec.events) roots.place(e.when.value);
  for (const auto& c : spec.contacts) roots.place(c.gap.value);
  eq.event_tape_ = compile::TapeBuilder::from(inputs, &der.graph, roots);
  eq.jump_tape_ =
      std::make_shared<const compile::Tape>(compile::TapeBuilder::from(kane::tape_inputs(d), &der.graph, jump));
  return out;
}

}  // namespace kanedyn::dynamics
