// Reports of an impulse solve: a readable table and the JSON of docs/model-format.md.
#pragma once

#include "kanedyn/impulse/solve.hpp"

#include <nlohmann/json.hpp>

#include <ostream>

namespace kanedyn::io {

nlohmann::json impulse_json(const kane::System& system, const kane::State& state, const impulse::Problem& problem,
                            const impulse::Result& result);
void print_impulse_table(std::ostream& os, const kane::System& system, const kane::State& state,
                         const impulse::Problem& problem, const impulse::Result& result);

// 2-norm condition number (largest over smallest singular value).
double condition_number(const Eigen::MatrixXd& M);

}  // namespace kanedyn::io
