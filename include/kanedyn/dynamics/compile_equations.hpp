// Stage: compile the equations of motion. Loads and the `simulate:` section against a System and
// its Derivation into the numeric dynamics::Equations (dynamics, event and jump tapes; layouts
// written here once). The generalized forces are returned in symbolic form too, for printing.
#pragma once

#include "kanedyn/dynamics/equations.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"

#include <optional>

namespace kanedyn::dynamics {

struct CompiledEquations {
  Equations equations;
  kane::Derivation derivation;  // the system's, extended with the forces and switchable rows
  GeneralizedForces forces;
};

// How L and u' are evaluated; unset, compile_equations chooses (for the tests and benchmarks that
// compare the ways in one run).
struct Formulation {
  std::optional<InertiaForces> inertia;
  std::optional<Accelerations> accelerations;
};

// system must outlive the result's Equations. By default the recursion is chosen where it applies
// (a hinge tree, System::composite(), none of whose mass moves in explicit time) and its estimated
// work is below the tape's, and with it the articulated-body pass where the model has no
// constraint and more speeds than DenseLU's fixed sizes (compile_equations.cpp). Throws
// kanedyn::Error when the recursion or the articulated-body pass is asked for where it does not
// apply.
CompiledEquations compile_equations(const kane::System& system, const kane::Derivation& derivation,
                                    const model::SimulateSpec& spec, const Formulation& formulation = {});

}  // namespace kanedyn::dynamics
