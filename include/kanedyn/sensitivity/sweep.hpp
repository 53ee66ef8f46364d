// Stage: sweep. The impulse problem on a grid of one state variable (an independent coordinate, a
// parameter or a speed before): a batch (sensitivity/batch.hpp) over the grid, each chunk's first
// point reached from the model's state by continuation in steps of a few grid steps.
#pragma once

#include "kanedyn/sensitivity/batch.hpp"

#include <string>

namespace kanedyn::sensitivity {

struct Range {
  std::string name;
  double from = 0, to = 0;
  std::size_t count = 0;  // grid points (0 when the text gave only bounds)
};

// "NAME=FROM:TO:COUNT" (with_count) or "NAME=FROM:TO"; option names the source in messages.
Range parse_range(const std::string& text, const std::string& option, bool with_count);

// The variable a sweep or an optimization may move: an independent coordinate, a parameter or an
// independent speed before. Throws kanedyn::Error naming what `name` is instead (a solved
// coordinate, a restitution, unknown: with the nearest name) and what is expected.
const Variable& state_variable(const kane::System& system, const Tangents& tangents,
                               const std::vector<Variable>& variables, const std::string& name,
                               const std::string& option);

struct SweepResult {
  Variable variable;
  Eigen::VectorXd values;                          // n grid values
  Eigen::MatrixXd q, u_before, u_after, impulses;  // n x nq, n x nu, n x nu, n x k
  Eigen::MatrixXd constraint_impulses;             // n x (activated constraints)
  Eigen::MatrixXd energy;                          // n x 2: before, after
  Eigen::MatrixXd d_u_after, d_impulses;           // n x nu, n x k, along the variable (with derivatives)
  std::vector<BatchWarning> warnings;              // the solves' warnings, by grid point
};

SweepResult sweep(const kane::System& system, const impulse::Problem& problem, const Tangents& tangents,
                  const kane::State& state, const Variable& variable, const Range& range, std::size_t threads,
                  bool derivatives);

}  // namespace kanedyn::sensitivity
