// Stage: compile the tangents. The derivatives are taken symbolically with Graph::diff, through the
// named intermediates, of the very output lists the System's kinematic tape and the Problem's tape
// were compiled from (kinematics from C on, the problem's outputs before its activated holonomic
// residuals, the holonomic constraints), so their rows follow the same layout by construction.
#pragma once

#include "kanedyn/impulse/compile_problem.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/sensitivity/tangents.hpp"

namespace kanedyn::sensitivity {

// solved: one coordinate per holonomic constraint, which the constraints determine. The problem's
// derivation (a superset of the system's) defines every intermediate both output lists use.
Tangents compile_tangents(const kane::CompiledSystem& system, const impulse::CompiledProblem& problem,
                          std::vector<std::size_t> solved);

}  // namespace kanedyn::sensitivity
