// Output of `kanedyn sensitivity`: the Jacobians of the impulse problem as JSON and as a table.
#pragma once

#include "kanedyn/sensitivity/jacobians.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <vector>

namespace kanedyn::io {

// {d_speeds_after: {SPEED: {VARIABLE: value}}, d_impulses: {IMPACT: {VARIABLE: value}},
//  d_kinetic_energy_before: {VARIABLE: value}, d_kinetic_energy_after: {...}}
nlohmann::json jacobians_json(const kane::System& system, const impulse::Problem& problem,
                              const std::vector<sensitivity::Variable>& variables, const sensitivity::Jacobians& J);

// Rows: exit speeds, impulses, KE after, KE lost; columns: the variables.
void print_jacobians(std::ostream& os, const kane::System& system, const impulse::Problem& problem,
                     const std::vector<sensitivity::Variable>& variables, const sensitivity::Jacobians& J);

}  // namespace kanedyn::io
