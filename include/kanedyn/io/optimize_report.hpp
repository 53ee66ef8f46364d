// Output of `kanedyn optimize`: the optimum as JSON or text, and the plot of the objective along
// each search variable.
#pragma once

#include "kanedyn/sensitivity/optimize.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>
#include <vector>

namespace kanedyn::io {

// {objective: {expression, sense, value}, optimum: {VARIABLE: x}, gradient: {VARIABLE: g},
//  gradient_norm, projected_gradient_norm, evaluations, status}
nlohmann::json optimize_json(const sensitivity::Objective& objective, const std::vector<sensitivity::Bound>& bounds,
                             const sensitivity::OptimizeOptions& options, const sensitivity::OptimizeResult& r);
void print_optimize(std::ostream& os, const sensitivity::Objective& objective,
                    const std::vector<sensitivity::Bound>& bounds, const sensitivity::OptimizeOptions& options,
                    const sensitivity::OptimizeResult& r);

// One panel per search variable: the objective on `points` grid points across its bounds, the
// other variables at the optimum (a sweep from r.state), and the optimum as a vertical line.
void plot_optimize(const std::string& output, const kane::System& system, const impulse::Problem& problem,
                   const sensitivity::Tangents& tangents, const sensitivity::Objective& objective,
                   const std::vector<sensitivity::Bound>& bounds, const sensitivity::OptimizeOptions& options,
                   const sensitivity::OptimizeResult& r, std::size_t points);

}  // namespace kanedyn::io
