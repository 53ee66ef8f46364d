#include "kanedyn/io/view_poses.hpp"

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/kane/compile_system.hpp"

namespace kanedyn::io {

namespace {
bool is_zero(const kane::Vec3& v) { return v[0].is_zero() && v[1].is_zero() && v[2].is_zero(); }
}  // namespace

ViewPoses compile_view_poses(const CompiledModel& model) {
  const model::Description& d = model.description();
  const kane::Derivation& der = model.symbolic().derivation;
  ViewPoses poses;
  compile::Outputs out;
  for (const auto& p : der.points) {
    for (const auto& c : p.p_NoP_N) out.place(c);
    bool fixed = is_zero(p.v_NP_N.remainder);
    for (const auto& partial : p.v_NP_N.partial) fixed = fixed && is_zero(partial);
    poses.fixed.push_back(fixed);
  }
  if (d.simulate)
    for (const auto& contact : d.simulate->contacts) {
      poses.contact_gap.push_back(out.place(contact.gap.value));
      const kane::Vec3 n = kane::to_inertial(d, der, contact.normal);
      poses.contact_normal.push_back(out.place(n[0]));
      out.place(n[1]);
      out.place(n[2]);
    }
  poses.tape = compile::TapeBuilder::from(kane::tape_inputs(d), &der.graph, out);
  return poses;
}

void evaluate_view_poses(const ViewPoses& poses, const kane::KinematicsWorkspace& ws, std::vector<double>& slots,
                         std::vector<double>& out) {
  out.resize(poses.tape.num_outputs());
  poses.tape.evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, slots, out);
}

}  // namespace kanedyn::io
