// The symbolic side of a compiled model, kept for printing the equations (`kanedyn equations`):
// the derivation of the kinematics and, when the equations of motion were compiled, the
// generalized forces with the derivation they extend.
#pragma once

#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/kane/derivation.hpp"

#include <optional>

namespace kanedyn {

struct SymbolicModel {
  kane::Derivation derivation;
  struct Dynamics {
    kane::Derivation derivation;  // `derivation` extended with the forces and switchable rows
    dynamics::GeneralizedForces forces;
  };
  std::optional<Dynamics> dynamics;
};

}  // namespace kanedyn
