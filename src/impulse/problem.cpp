#include "kanedyn/impulse/problem.hpp"

#include "kanedyn/kane/derivation.hpp"

namespace kanedyn::impulse {

Problem::Problem(const kane::System& system, const model::ImpulseSpec& spec) : method_(spec.method) {
  const model::Description& d = system.description();
  // A private copy: the problem adds intermediates (activated constraints) without touching the
  // shared, immutable System.
  kane::Derivation der = system.derivation();
  compile::TapeBuilder b(system.tape_inputs(), &der.graph);
  std::size_t next = 0;
  auto place3 = [&](const kane::Vec3& v) {
    const std::size_t at = next;
    for (const auto& e : v) b.add_output(e), ++next;
    return at;
  };

  for (const auto& im : spec.impacts) {
    Impact out;
    out.name = im.name;
    out.point_a = static_cast<std::size_t>(d.point_index(im.point_a));
    out.point_b = static_cast<std::size_t>(d.point_index(im.point_b));
    out.restitution = im.restitution;
    kane::Vec3 n = kane::to_inertial(d, der, im.normal);
    // Normalize symbolically so a normal written in a moving frame stays unit.
    GiNaC::ex norm = GiNaC::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (auto& e : n) e = e / norm;
    out.normal = place3(n);
    impacts_.push_back(out);
  }
  for (const auto& a : spec.applied) {
    Applied out;
    out.angular = !a.body.empty();
    out.index = static_cast<std::size_t>(out.angular ? d.body_index(a.body) : d.point_index(a.point));
    out.label = out.angular ? "angular impulse on " + a.body : "impulse on " + a.point;
    out.value = place3(kane::to_inertial(d, der, a.value));
    applied_.push_back(out);
  }

  kane::ConstraintRows rows = kane::constraint_rows(d, der, spec.activate);
  num_activated_ = rows.C.size();
  num_activated_holonomic_ = spec.activate.holonomic.size();
  C_offset_ = next;
  for (std::size_t r = 0; r < system.nu(); ++r)
    for (std::size_t i = 0; i < num_activated_; ++i) b.add_output(rows.C[i][r]), ++next;
  c_offset_ = next;
  for (const auto& e : rows.c) b.add_output(e), ++next;
  f_offset_ = next;
  for (const auto& h : spec.activate.holonomic) b.add_output(h.expr.value), ++next;
  tape_ = std::move(b).build();

  after_ = system.partition();
  for (const auto& name : spec.activate.dependent) after_.dependent.push_back(static_cast<std::size_t>(d.speed_index(name)));
  after_.independent.clear();
  for (std::size_t r = 0; r < system.nu(); ++r)
    if (std::find(after_.dependent.begin(), after_.dependent.end(), r) == after_.dependent.end())
      after_.independent.push_back(r);
  after_.row_names.insert(after_.row_names.end(), rows.names.begin(), rows.names.end());
}

}  // namespace kanedyn::impulse
