#include "kanedyn/sensitivity/objective.hpp"
#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/symbolic/graph.hpp"
#include "kanedyn/symbolic/guard.hpp"
#include "kanedyn/symbolic/parse.hpp"

namespace kanedyn::sensitivity {

namespace {
constexpr const char* kEnergies[3] = {"KE_before", "KE_after", "energy_lost"};
}

Objective::Objective(const kane::System& s, const impulse::Problem& p, const std::string& text,
                     const std::string& where)
    : text_(text) {
  const model::Description& d = s.description();
  symbolic::SymbolTable table;
  std::vector<GiNaC::symbol> inputs;
  std::string allowed;
  auto add = [&](const std::string& name, symbolic::Kind kind) {
    GiNaC::symbol x(name);
    try {
      table.add(name, x, kind, static_cast<int>(inputs.size()));
    } catch (const Error& e) {
      throw Error(where + ": the objective's symbol '" + name + "' is ambiguous (" + e.message() + ")");
    }
    inputs.push_back(x);
    allowed += (allowed.empty() ? "" : ", ") + name;
  };
  for (const auto& name : d.speed_names) add(name, symbolic::Kind::speed);
  for (const auto& im : p.impacts()) add(im.name, symbolic::Kind::parameter);
  for (const char* name : kEnergies) add(name, symbolic::Kind::parameter);

  symbolic::ParseContext ctx;
  ctx.symbols = &table;
  ctx.where = Location{where, 0, 0};
  ctx.what = "objective";
  GiNaC::ex e;
  try {
    e = symbolic::parse(text, ctx);
  } catch (const Error& err) {
    throw Error(err.where(),
                err.message() + " (an objective may use the exit speeds, impulses and energies: " + allowed + ")");
  }
  tape_ = symbolic::guarded(ctx.where, "objective '" + text + "'", [&] {
    compile::TapeBuilder b(inputs, nullptr);
    b.add_output(e);
    for (const auto& x : inputs) b.add_output(symbolic::real_derivative(e, x));
    return std::move(b).build();
  });
}

ObjectiveScratch::ObjectiveScratch(const Objective& o)
    : slots(o.tape().make_slots()),
      inputs(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(o.num_inputs()))),
      outputs(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(o.tape().num_outputs()))) {}

namespace {
void evaluate(const Objective& o, ObjectiveScratch& sc, const Eigen::Ref<const Eigen::VectorXd>& u,
              const Eigen::Ref<const Eigen::VectorXd>& lambda, double before, double after) {
  const Eigen::Index nu = u.size(), k = lambda.size();
  sc.inputs.head(nu) = u;
  sc.inputs.segment(nu, k) = lambda;
  sc.inputs[nu + k] = before;
  sc.inputs[nu + k + 1] = after;
  sc.inputs[nu + k + 2] = before - after;
  o.tape().evaluate({sc.inputs.data(), static_cast<std::size_t>(sc.inputs.size())}, sc.slots,
                    {sc.outputs.data(), static_cast<std::size_t>(sc.outputs.size())});
}
}  // namespace

double objective_value(const Objective& o, ObjectiveScratch& sc, const Eigen::Ref<const Eigen::VectorXd>& u,
                       const Eigen::Ref<const Eigen::VectorXd>& lambda, double before, double after) {
  evaluate(o, sc, u, lambda, before, after);
  return sc.outputs[0];
}

double objective_gradient(const Objective& o, ObjectiveScratch& sc, const Jacobians& J, Eigen::Ref<Eigen::VectorXd> g) {
  const impulse::Result& r = J.result;
  evaluate(o, sc, r.u_after, r.impulses, r.kinetic_energy_before, r.kinetic_energy_after);
  const Eigen::Index nu = J.d_speeds_after.rows(), k = J.d_impulses.rows();
  const auto dphi = sc.outputs.tail(sc.outputs.size() - 1);
  g.noalias() = J.d_speeds_after.transpose() * dphi.head(nu);
  if (k > 0) g.noalias() += J.d_impulses.transpose() * dphi.segment(nu, k);
  g += dphi[nu + k] * J.d_kinetic_energy_before.transpose();
  g += dphi[nu + k + 1] * J.d_kinetic_energy_after.transpose();
  g += dphi[nu + k + 2] * (J.d_kinetic_energy_before - J.d_kinetic_energy_after).transpose();
  return sc.outputs[0];
}

}  // namespace kanedyn::sensitivity
