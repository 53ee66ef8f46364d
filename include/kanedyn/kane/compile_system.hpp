// Stage: compile the kinematics. A Description and its Derivation into the numeric kane::System:
// the holonomic tape (f, df/dq) and the kinematic tape (W, X, C, c, partial velocities, masses,
// inertias, rotations). The output lists are returned too, so that tangent tapes differentiate
// exactly the quantities the System evaluates (each layout is written once, here).
#pragma once

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/kane/derivation.hpp"
#include "kanedyn/kane/system.hpp"

#include <memory>

namespace kanedyn::kane {

// The base symbols every configuration-dependent tape takes: [q (nq) | t | parameters].
std::vector<GiNaC::symbol> tape_inputs(const model::Description& d);

struct CompiledSystem {
  System system;
  compile::Outputs holonomic;  // the holonomic tape's outputs
  compile::Outputs kinematic;  // the kinematic tape's outputs, in System's layout
};

CompiledSystem compile_system(std::shared_ptr<const model::Description> description, const Derivation& derivation);

}  // namespace kanedyn::kane
