#include "kanedyn/impulse/compile_problem.hpp"

#include "kanedyn/kane/compile_system.hpp"

#include <algorithm>

namespace kanedyn::impulse {

kane::Vec3 unit_normal(const model::Description& d, const kane::Derivation& der, const model::Vector& normal) {
  kane::Vec3 n = kane::to_inertial(d, der, normal);
  // Normalized symbolically so a normal written in a moving frame stays unit.
  const GiNaC::ex norm = GiNaC::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (auto& e : n) e = e / norm;
  return n;
}

CompiledProblem compile_problem(const kane::System& system, const kane::Derivation& derivation,
                                const model::ImpulseSpec& spec) {
  const model::Description& d = system.description();
  kane::Derivation der = derivation;  // activated constraints add intermediates
  compile::Outputs out;
  auto place3 = [&](const kane::Vec3& v) {
    const std::size_t at = out.size();
    for (const auto& e : v) out.place(e);
    return at;
  };

  Problem::Parts parts;
  parts.method = spec.method;
  for (const auto& im : spec.impacts) {
    ImpactPair pair;
    pair.name = im.name;
    pair.point_a = static_cast<std::size_t>(d.point_index(im.point_a));
    pair.point_b = static_cast<std::size_t>(d.point_index(im.point_b));
    pair.normal = place3(unit_normal(d, der, im.normal));
    pair.law.restitution = out.size();
    out.place(im.restitution.value);
    parts.impacts.push_back(pair);
  }
  for (const auto& a : spec.applied) {
    Applied applied;
    applied.angular = !a.body.empty();
    applied.index = static_cast<std::size_t>(applied.angular ? d.body_index(a.body) : d.point_index(a.point));
    applied.label = applied.angular ? "angular impulse on " + a.body : "impulse on " + a.point;
    applied.value = place3(kane::to_inertial(d, der, a.value));
    parts.applied.push_back(applied);
  }

  const kane::ConstraintRows rows = kane::constraint_rows(d, der, spec.activate);
  const std::size_t ma = rows.C.size(), nu = system.nu();
  CompiledProblem result{Problem(Problem::Parts{}), {}, {}, 0, 0, 0};
  result.C_offset = out.size();
  for (std::size_t r = 0; r < nu; ++r)
    for (std::size_t i = 0; i < ma; ++i) out.place(rows.C[i][r]);
  result.c_offset = out.size();
  for (const auto& e : rows.c) out.place(e);
  result.f_offset = out.size();
  for (const auto& h : spec.activate.holonomic) out.place(kane::holonomic_function(d, der, h));
  for (std::size_t i = 0; i < ma; ++i) {
    ActivatedRow row;
    row.name = rows.names[i];
    row.C = result.C_offset + i;
    row.stride = ma;
    row.c = result.c_offset + i;
    // constraint_rows puts the holonomic rows first.
    if (i < spec.activate.holonomic.size()) row.f = result.f_offset + i;
    parts.activated.push_back(row);
  }
  parts.tape = std::make_shared<const compile::Tape>(compile::TapeBuilder::from(kane::tape_inputs(d), &der.graph, out));

  parts.after = system.partition();
  for (const auto& name : spec.activate.dependent)
    parts.after.dependent.push_back(static_cast<std::size_t>(d.speed_index(name)));
  parts.after.independent = kane::independent_speeds(parts.after.dependent, nu);
  parts.after.row_names.insert(parts.after.row_names.end(), rows.names.begin(), rows.names.end());
  result.problem = Problem(std::move(parts));
  result.outputs = std::move(out);
  result.derivation = std::move(der);
  return result;
}

}  // namespace kanedyn::impulse
