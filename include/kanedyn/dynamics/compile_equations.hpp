// Stage: compile the equations of motion. Loads and the `simulate:` section against a System and
// its Derivation into the numeric dynamics::Equations (dynamics, event and jump tapes; layouts
// written here once). The generalized forces are returned in symbolic form too, for printing.
#pragma once

#include "kanedyn/dynamics/equations.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"

namespace kanedyn::dynamics {

struct CompiledEquations {
  Equations equations;
  kane::Derivation derivation;  // the system's, extended with the forces and switchable rows
  GeneralizedForces forces;
};

// system must outlive the result's Equations.
CompiledEquations compile_equations(const kane::System& system, const kane::Derivation& derivation,
                                    const model::SimulateSpec& spec);

}  // namespace kanedyn::dynamics
