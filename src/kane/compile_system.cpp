#include "kanedyn/kane/compile_system.hpp"

#include <algorithm>

namespace kanedyn::kane {

std::vector<GiNaC::symbol> tape_inputs(const model::Description& d) {
  std::vector<GiNaC::symbol> in(d.coordinates.begin(), d.coordinates.end());
  in.push_back(d.time);
  in.insert(in.end(), d.parameters.begin(), d.parameters.end());
  return in;
}

namespace {
// Columns [first, last) outside which every partial of the field is structurally zero.
std::pair<std::size_t, std::size_t> speed_support(const std::vector<Vec3>& partial) {
  std::size_t first = partial.size(), last = 0;
  for (std::size_t r = 0; r < partial.size(); ++r)
    if (!partial[r][0].is_zero() || !partial[r][1].is_zero() || !partial[r][2].is_zero()) {
      first = std::min(first, r);
      last = r + 1;
    }
  if (first > last) first = last = 0;
  return {first, last};
}
}  // namespace

struct SystemCompiler {
  static CompiledSystem run(std::shared_ptr<const model::Description> description, const Derivation& der);
};

CompiledSystem compile_system(std::shared_ptr<const model::Description> description, const Derivation& derivation) {
  return SystemCompiler::run(std::move(description), derivation);
}

CompiledSystem SystemCompiler::run(std::shared_ptr<const model::Description> description, const Derivation& der) {
  CompiledSystem out;
  System& sys = out.system;
  sys.description_ = description;
  const model::Description& d = *description;
  sys.default_parameters_ = d.parameter_values;
  sys.nq_ = der.nq;
  sys.nu_ = der.nu;
  sys.num_holonomic_ = der.holonomic.size();
  sys.num_constraints_ = der.C.size();

  for (const auto& name : d.constraints.dependent)
    sys.partition_.dependent.push_back(static_cast<std::size_t>(d.speed_index(name)));
  for (std::size_t r = 0; r < sys.nu_; ++r)
    if (std::find(sys.partition_.dependent.begin(), sys.partition_.dependent.end(), r) ==
        sys.partition_.dependent.end())
      sys.partition_.independent.push_back(r);
  sys.partition_.row_names = der.constraint_names;

  for (const auto& f : der.holonomic) out.holonomic.place(f);
  for (std::size_t j = 0; j < sys.nq_; ++j)
    for (std::size_t i = 0; i < sys.num_holonomic_; ++i) out.holonomic.place(der.holonomic_jacobian[i][j]);
  sys.holonomic_tape_ = compile::TapeBuilder::from(tape_inputs(d), &der.graph, out.holonomic);

  auto place = [&](const GiNaC::ex& e) { return out.kinematic.place(e); };
  const auto next_offset = [&] { return out.kinematic.size(); };
  for (std::size_t r = 0; r < sys.nu_; ++r)
    for (std::size_t j = 0; j < sys.nq_; ++j) place(der.W[j][r]);
  for (std::size_t j = 0; j < sys.nq_; ++j) place(der.X[j]);
  for (std::size_t r = 0; r < sys.nu_; ++r)
    for (std::size_t i = 0; i < sys.num_constraints_; ++i) place(der.C[i][r]);
  for (std::size_t i = 0; i < sys.num_constraints_; ++i) place(der.c[i]);
  auto place_field = [&](const LinearInSpeeds& f, std::size_t& partial_at, std::size_t& remainder_at) {
    partial_at = next_offset();
    for (std::size_t r = 0; r < sys.nu_; ++r)
      for (int i = 0; i < 3; ++i) place(f.partial[r][i]);
    remainder_at = next_offset();
    for (int i = 0; i < 3; ++i) place(f.remainder[i]);
  };
  sys.points_.resize(d.points.size());
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    place_field(der.points[k].v_NP_N, sys.points_[k].J, sys.points_[k].v_t);
    std::tie(sys.points_[k].first_speed, sys.points_[k].last_speed) = speed_support(der.points[k].v_NP_N.partial);
  }
  for (const auto& p : d.particles) {
    ParticleLayout pl;
    pl.point = static_cast<std::size_t>(d.point_index(p.point));
    pl.mass = place(p.mass.value);
    sys.particles_.push_back(pl);
  }
  for (std::size_t k = 0; k < d.bodies.size(); ++k) {
    const model::Body& body = d.bodies[k];
    BodyLayout bl;
    bl.point = static_cast<std::size_t>(d.point_index(body.mass_center));
    place_field(der.bodies[k].w_NB_B, bl.Wb, bl.w_t);
    const auto& R = der.frames[d.frame_index(body.frame)].R_NF;
    bl.R_NB = next_offset();
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) place(R[3 * i + j]);
    bl.mass = place(body.mass.value);
    bl.inertia = next_offset();
    const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
    const GiNaC::ex M[9] = {I[0].value, I[3].value, I[5].value, I[3].value, I[1].value,
                            I[4].value, I[5].value, I[4].value, I[2].value};
    for (const auto& e : M) place(e);
    std::tie(bl.first_speed, bl.last_speed) = speed_support(der.bodies[k].w_NB_B.partial);
    sys.bodies_.push_back(bl);
  }
  sys.kinematic_size_ = out.kinematic.size();
  sys.kinematic_tape_ = compile::TapeBuilder::from(tape_inputs(d), &der.graph, out.kinematic);
  return out;
}

}  // namespace kanedyn::kane
