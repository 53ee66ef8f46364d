#include "kanedyn/linearize/compile_linearization.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/symbolic/vec3.hpp"

namespace kanedyn::linearize {

using GiNaC::ex;
using namespace symbolic::vec3;

struct LinearizationCompiler {
  static Linearization run(const kane::System& s, const kane::Derivation& derivation,
                           const dynamics::GeneralizedForces& forces);
};

Linearization compile_linearization(const kane::System& system, const kane::Derivation& derivation,
                                    const dynamics::GeneralizedForces& forces) {
  return LinearizationCompiler::run(system, derivation, forces);
}

namespace {
// sum_r field.partial[r] a_r: the part of an acceleration proportional to u'.
Vec3 along_speeds(const kane::LinearInSpeeds& field, const std::vector<GiNaC::symbol>& a) {
  Vec3 v = zero3();
  for (std::size_t r = 0; r < a.size(); ++r) v = add(v, scale(field.partial[r], a[r]));
  return v;
}
}  // namespace

Linearization LinearizationCompiler::run(const kane::System& s, const kane::Derivation& derivation,
                                         const dynamics::GeneralizedForces& forces) {
  const model::Description& d = s.description();
  kane::Derivation der = derivation;  // derivatives become new intermediates of this copy
  symbolic::Graph& g = der.graph;
  const std::size_t nq = s.nq(), nu = s.nu(), m = s.num_constraints();
  std::vector<GiNaC::symbol> a, mu;
  for (std::size_t r = 0; r < nu; ++r) a.emplace_back("a_" + d.speed_names[r]);
  for (std::size_t i = 0; i < m; ++i) mu.emplace_back("mu_" + std::to_string(i));

  // (Q a)_r = sum over particles and bodies of m v_r . (sum_s v_s a_s) + w_r . I (sum_s w_s a_s).
  std::vector<ex> Qa(nu, 0);
  auto translation = [&](const std::string& point, const ex& mass) {
    const kane::LinearInSpeeds& v = der.points[static_cast<std::size_t>(d.point_index(point))].v_NP_N;
    Vec3 acc = along_speeds(v, a);
    for (auto& e : acc) e = g.name(e, "Qa");
    for (std::size_t r = 0; r < nu; ++r) Qa[r] += mass * dot(v.partial[r], acc);
  };
  for (const auto& p : d.particles) translation(p.point, p.mass.value);
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const model::Body& body = d.bodies[b];
    translation(body.mass_center, body.mass.value);
    const kane::LinearInSpeeds& w = der.bodies[b].w_NB_B;
    Vec3 alpha = along_speeds(w, a);
    for (auto& e : alpha) e = g.name(e, "Qa");
    const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
    const Vec3 Ia{I[0].value * alpha[0] + I[3].value * alpha[1] + I[5].value * alpha[2],
                  I[3].value * alpha[0] + I[1].value * alpha[1] + I[4].value * alpha[2],
                  I[5].value * alpha[0] + I[4].value * alpha[1] + I[2].value * alpha[2]};
    for (std::size_t r = 0; r < nu; ++r) Qa[r] += dot(w.partial[r], Ia);
  }

  dynamics::TimeDerivative D(d, der);
  compile::Outputs values;
  for (const auto& f : der.holonomic) values.place(f);
  Linearization out;
  out.R_row_ = values.size();
  for (std::size_t r = 0; r < nu; ++r) {
    ex e = forces.F[r] - forces.L[r] - Qa[r];
    for (std::size_t i = 0; i < m; ++i) e += der.C[i][r] * mu[i];
    values.place(e);
  }
  std::vector<ex> Cu(m);
  for (std::size_t i = 0; i < m; ++i) {
    ex row = der.c[i];
    for (std::size_t r = 0; r < nu; ++r) row += der.C[i][r] * d.speeds[r];
    Cu[i] = g.name(row, "Cu");
  }
  out.G_row_ = values.size();
  for (std::size_t i = 0; i < m; ++i) {
    ex e = D(Cu[i]);
    for (std::size_t r = 0; r < nu; ++r) e += der.C[i][r] * a[r];
    values.place(e);
  }
  out.V_row_ = values.size();
  for (std::size_t i = 0; i < m; ++i) values.place(Cu[i]);
  out.K_row_ = values.size();
  for (std::size_t j = 0; j < nq; ++j) {
    ex e = der.X[j];
    for (std::size_t r = 0; r < nu; ++r) e += der.W[j][r] * d.speeds[r];
    values.place(e);
  }
  out.rows_ = values.size();

  std::vector<GiNaC::symbol> inputs = kane::tape_inputs(d);
  std::vector<GiNaC::symbol> bases(d.coordinates.begin(), d.coordinates.end());
  bases.insert(bases.end(), d.speeds.begin(), d.speeds.end());
  bases.insert(bases.end(), d.parameters.begin(), d.parameters.end());
  out.bases_ = bases.size();
  inputs.insert(inputs.end(), d.speeds.begin(), d.speeds.end());
  inputs.insert(inputs.end(), a.begin(), a.end());
  inputs.insert(inputs.end(), mu.begin(), mu.end());
  compile::Outputs derivatives;
  for (const auto& x : bases)
    for (const auto& e : values.values) derivatives.place(g.diff(e, x));
  out.tape_ = compile::TapeBuilder::from(inputs, &g, derivatives);
  return out;
}

}  // namespace kanedyn::linearize
