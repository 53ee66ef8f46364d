// The check of a range of values before a study moves over it: the parameter values of a sweep or
// an optimization's bounds that make a mass or inertia unphysical, refused before any solve (each
// solve checks its own state too: impulse::solve). A result that is not finite is refused by the
// stage that computes it (impulse::solve, sensitivity::jacobians).
#pragma once

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/sensitivity/jacobians.hpp"

#include <optional>
#include <string>

namespace kanedyn {

// For a parameter variable: every mass and inertia at each of `values` (the other parameters at
// `parameters`), else an error "OPTION NAME = VALUE: mass of body 'B' must be positive, ...".
// Nothing for other kinds of variable.
void require_physical(const kane::System& system, const Eigen::VectorXd& parameters,
                      const sensitivity::Variable& variable, const Eigen::VectorXd& values, const std::string& option);

// When the model has speeds but its `state:` gives none (all start at 0): the warning that says so,
// located at the section, with what to write instead.
std::optional<std::string> missing_speeds_warning(const CompiledModel& model);

}  // namespace kanedyn
