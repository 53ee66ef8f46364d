// Stage: moving an impulse problem's state to new values of its variables while staying on the
// constraint manifold: the solved coordinates follow the holonomic constraints (Newton from their
// current values, i.e. from the previous point of a sweep or an optimizer's last iterate) and the
// dependent speeds before follow the constraints in force before the instant.
#pragma once

#include "kanedyn/sensitivity/jacobians.hpp"

#include <span>

namespace kanedyn::sensitivity {

// Sets each of `variables` (speeds before, coordinates, parameters) to the matching value, then
// restores the constraints. Throws kanedyn::Error if Newton fails there, or for a variable that is
// not part of the state (a restitution or an applied impulse belongs to the problem). A jump
// Newton cannot make from the current solution is split in halves (continuation, up to 2^10).
void move_state(const kane::System& system, SensitivityWorkspace& ws, kane::State& state, const Tangents& tangents,
                std::span<const Variable> variables, std::span<const double> values);

}  // namespace kanedyn::sensitivity
