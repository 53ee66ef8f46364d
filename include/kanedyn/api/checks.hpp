// Checks of results and of values that bypass the model file's reader: a result that is not finite
// (a --set, --vary or caller's value so large that the solve overflows) and parameter values of a
// sweep or an optimization that make a mass or inertia unphysical. Each throws kanedyn::Error
// naming the value, so no caller (the command line, Python, a program) gets inf or NaN as a result.
// The tasks in api/tasks.hpp call them; a caller of the stage functions calls them itself.
#pragma once

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/sensitivity/jacobians.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <string>
#include <vector>

namespace kanedyn {

// Throws kanedyn::Error if a speed after the instant, an impulse or an energy of r is not finite.
// `where` says at which input the solve ran (empty for the given state, or "at --vary u4 = 1e308").
void require_finite(const kane::System& system, const impulse::Problem& problem, const impulse::Result& r,
                    const std::string& where = "");

// The same for every grid point of a sweep ("at OPTION NAME = VALUE" in the message).
void require_finite(const kane::System& system, const impulse::Problem& problem, const sensitivity::SweepResult& r,
                    const std::string& option);

// The same for the result and the derivatives of a Jacobian evaluation (named row by row and
// column by column, the columns being `variables`).
void require_finite(const kane::System& system, const impulse::Problem& problem, const sensitivity::Jacobians& J,
                    const std::vector<sensitivity::Variable>& variables);

// For a parameter variable: every mass and inertia at each of `values` (the other parameters at
// `parameters`), else an error "OPTION NAME = VALUE: mass of body 'B' must be positive, ...".
// Nothing for other kinds of variable.
void require_physical(const kane::System& system, const Eigen::VectorXd& parameters,
                      const sensitivity::Variable& variable, const Eigen::VectorXd& values, const std::string& option);

}  // namespace kanedyn
