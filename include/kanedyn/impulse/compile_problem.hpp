// Stage: compile an impulse problem. The model's `impulse:` section (impacts, applied impulses,
// activated constraints) against a System and its Derivation into a numeric impulse::Problem.
// Tape layout, written here once: the unit normal of each impact (3), each applied impulse (3,
// N components), the activated rows' C (column-major, m_a x nu), their c, and the activated
// holonomic residuals f. The output list is returned so tangents differentiate the same list.
#pragma once

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/impulse/problem.hpp"
#include "kanedyn/kane/derivation.hpp"

namespace kanedyn::impulse {

struct CompiledProblem {
  Problem problem;
  compile::Outputs outputs;
  kane::Derivation derivation;  // the System's, extended with the intermediates `outputs` refer to
  std::size_t C_offset = 0, c_offset = 0, f_offset = 0;  // where the activated blocks start
};

// derivation: the System's; the problem's activated rows add intermediates to a copy of it.
CompiledProblem compile_problem(const kane::System& system, const kane::Derivation& derivation,
                                const model::ImpulseSpec& spec);

// The unit normal of a vector written in a (possibly moving) frame, as N components.
kane::Vec3 unit_normal(const model::Description& d, const kane::Derivation& derivation, const model::Vector& normal);

}  // namespace kanedyn::impulse
