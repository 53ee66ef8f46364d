#include "kanedyn/sensitivity/tangents.hpp"

#include "kanedyn/kane/derivation.hpp"

namespace kanedyn::sensitivity {

namespace {
// The configuration-dependent outputs of the System's kinematic tape from C_offset() on, in the
// System's order (system.cpp), so that System offsets index this list after a shift.
void system_outputs(const kane::System& s, const kane::Derivation& der, std::vector<GiNaC::ex>& out) {
  const model::Description& d = s.description();
  for (std::size_t r = 0; r < s.nu(); ++r)
    for (std::size_t i = 0; i < s.num_constraints(); ++i) out.push_back(der.C[i][r]);
  for (std::size_t i = 0; i < s.num_constraints(); ++i) out.push_back(der.c[i]);
  auto field = [&](const kane::LinearInSpeeds& f) {
    for (std::size_t r = 0; r < s.nu(); ++r)
      for (int i = 0; i < 3; ++i) out.push_back(f.partial[r][i]);
    for (int i = 0; i < 3; ++i) out.push_back(f.remainder[i]);
  };
  for (const auto& p : der.points) field(p.v_NP_N);
  for (const auto& p : d.particles) out.push_back(p.mass.value);
  for (std::size_t k = 0; k < d.bodies.size(); ++k) {
    const model::Body& body = d.bodies[k];
    field(der.bodies[k].w_NB_B);
    const auto& R = der.frames[d.frame_index(body.frame)].R_NF;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) out.push_back(R[3 * i + j]);
    out.push_back(body.mass.value);
    const auto& I = body.inertia;
    for (const auto* e : {&I[0], &I[3], &I[5], &I[3], &I[1], &I[4], &I[5], &I[4], &I[2]}) out.push_back(e->value);
  }
}

// The Problem tape's outputs before its activated holonomic residuals, in Problem's order (problem.cpp).
void problem_outputs(const kane::System& s, kane::Derivation& der, const model::ImpulseSpec& spec,
                     std::vector<GiNaC::ex>& out) {
  const model::Description& d = s.description();
  for (const auto& im : spec.impacts) {
    kane::Vec3 n = kane::to_inertial(d, der, im.normal);
    const GiNaC::ex norm = GiNaC::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (const auto& e : n) out.push_back(e / norm);
  }
  for (const auto& a : spec.applied)
    for (const auto& e : kane::to_inertial(d, der, a.value)) out.push_back(e);
  const kane::ConstraintRows rows = kane::constraint_rows(d, der, spec.activate);
  for (std::size_t r = 0; r < s.nu(); ++r)
    for (std::size_t i = 0; i < rows.C.size(); ++i) out.push_back(rows.C[i][r]);
  for (const auto& e : rows.c) out.push_back(e);
}
}  // namespace

Tangents::Tangents(const kane::System& s, const model::ImpulseSpec& spec, std::vector<std::size_t> solved)
    : solved_(std::move(solved)) {
  KANEDYN_THROW_UNLESS(solved_.size() == s.num_holonomic(), solved_.size(), " solved coordinates for ",
                       s.num_holonomic(), " holonomic constraints");
  // A private copy of the derivation: derivatives become new intermediates of its graph.
  kane::Derivation der = s.derivation();
  std::vector<GiNaC::ex> values;
  system_outputs(s, der, values);
  KANEDYN_THROW_UNLESS(values.size() + s.C_offset() == s.kinematic_size(), "kinematic layout ", values.size(), " + ",
                       s.C_offset(), " != ", s.kinematic_size());
  kinematic_shift_ = s.C_offset();
  problem_at_ = values.size();
  problem_outputs(s, der, spec, values);
  holonomic_at_ = values.size();
  for (const auto& f : der.holonomic) values.push_back(f);
  rows_ = values.size();

  const std::vector<GiNaC::symbol> inputs = s.tape_inputs();
  std::vector<GiNaC::symbol> bases(inputs.begin(), inputs.begin() + static_cast<std::ptrdiff_t>(s.nq()));
  bases.insert(bases.end(), inputs.begin() + static_cast<std::ptrdiff_t>(s.nq()) + 1, inputs.end());
  num_bases_ = bases.size();
  compile::TapeBuilder b(inputs, &der.graph);
  for (const auto& x : bases)
    for (const auto& e : values) b.add_output(der.graph.diff(e, x));
  tape_ = std::move(b).build();
}

}  // namespace kanedyn::sensitivity
