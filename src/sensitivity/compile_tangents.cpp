#include "kanedyn/sensitivity/compile_tangents.hpp"

namespace kanedyn::sensitivity {

struct TangentsCompiler {
  static Tangents run(const kane::CompiledSystem& cs, const impulse::CompiledProblem& cp,
                      std::vector<std::size_t> solved);
};

Tangents compile_tangents(const kane::CompiledSystem& system, const impulse::CompiledProblem& problem,
                          std::vector<std::size_t> solved) {
  return TangentsCompiler::run(system, problem, std::move(solved));
}

Tangents TangentsCompiler::run(const kane::CompiledSystem& cs, const impulse::CompiledProblem& cp,
                               std::vector<std::size_t> solved) {
  const kane::System& s = cs.system;
  KANEDYN_THROW_UNLESS(solved.size() == s.num_holonomic(), solved.size(), " solved coordinates for ", s.num_holonomic(),
                       " holonomic constraints");
  Tangents t;
  t.solved_ = std::move(solved);
  // Rows: the kinematic outputs from C on, the problem's outputs before its holonomic residuals,
  // the holonomic constraints.
  const auto& kin = cs.kinematic.values;
  std::vector<GiNaC::ex> values(kin.begin() + static_cast<std::ptrdiff_t>(s.C_offset()), kin.end());
  t.kinematic_shift_ = s.C_offset();
  t.problem_at_ = values.size();
  const auto& prob = cp.outputs.values;
  values.insert(values.end(), prob.begin(), prob.begin() + static_cast<std::ptrdiff_t>(cp.f_offset));
  t.holonomic_at_ = values.size();
  for (std::size_t i = 0; i < s.num_holonomic(); ++i) values.push_back(cs.holonomic.values[i]);
  t.rows_ = values.size();

  // A private copy of the derivation: derivatives become new intermediates of its graph.
  kane::Derivation der = cp.derivation;
  const std::vector<GiNaC::symbol> inputs = kane::tape_inputs(s.description());
  std::vector<GiNaC::symbol> bases(inputs.begin(), inputs.begin() + static_cast<std::ptrdiff_t>(s.nq()));
  bases.insert(bases.end(), inputs.begin() + static_cast<std::ptrdiff_t>(s.nq()) + 1, inputs.end());
  t.num_bases_ = bases.size();
  compile::Outputs derivatives;
  for (const auto& x : bases)
    for (const auto& e : values) derivatives.place(der.graph.diff(e, x));
  t.tape_ = compile::TapeBuilder::from(inputs, &der.graph, derivatives);
  return t;
}

}  // namespace kanedyn::sensitivity
