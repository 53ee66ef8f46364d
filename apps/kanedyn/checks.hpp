// Checks of what the command line changes after the model file was read: results that are not
// finite (a --set or --vary value so large that the solve overflows) and parameter values of
// --vary / --over that make a mass or inertia unphysical. Each is an error naming the value,
// never numbers printed as inf, nan or JSON null.
#pragma once

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/sensitivity/jacobians.hpp"

#include <string>
#include <vector>

namespace kanedyn::app {

// Throws kanedyn::Error if a speed after the instant, an impulse or an energy of r is not finite.
// `where` says at which input the solve ran (empty for the model's state, or "at u4 = 1e308"),
// `sets` are the --set assignments, repeated in the message.
void require_finite(const kane::System& system, const impulse::Problem& problem, const impulse::Result& r,
                    const std::string& where, const std::vector<std::string>& sets);

// The same for a matrix of derived values (Jacobians), named row by row and column by column.
void require_finite(const Eigen::MatrixXd& values, const std::string& what, const std::vector<std::string>& rows,
                    const std::vector<std::string>& columns, const std::vector<std::string>& sets);

// For a parameter variable: every mass and inertia at each of `values` (the other parameters at
// `parameters`), else an error "OPTION NAME = VALUE: mass of body 'B' must be positive, ...".
// Nothing for other kinds of variable.
void require_physical(const kane::System& system, const Eigen::VectorXd& parameters,
                      const sensitivity::Variable& variable, const Eigen::VectorXd& values, const std::string& option);

// A warning on stderr when the model has speeds but its state: gives none (all start at 0).
void warn_missing_speeds(const model::Description& d);

}  // namespace kanedyn::app
