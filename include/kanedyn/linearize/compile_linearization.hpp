// Stage: compile the linearization tangents. The pieces of linearization.hpp are built from the
// derivation the equations of motion were compiled from (its generalized forces F, L and
// constraint rows) and differentiated symbolically with Graph::diff, through the named
// intermediates; no finite differences.
#pragma once

#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/linearize/linearization.hpp"

namespace kanedyn::linearize {

// derivation: the one dynamics::compile_equations returned (it defines F and L).
Linearization compile_linearization(const kane::System& system, const kane::Derivation& derivation,
                                    const dynamics::GeneralizedForces& forces);

}  // namespace kanedyn::linearize
