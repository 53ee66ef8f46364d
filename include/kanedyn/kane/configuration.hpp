// Stage: configuration. Newton's method with a backtracking line search on the holonomic
// constraints f(q, t) = 0 for chosen coordinates, the others held fixed; and the preparation of a
// model file's `state:` (coordinates solved, constraints checked, dependent speeds completed).
#pragma once

#include "kanedyn/kane/system.hpp"

namespace kanedyn::kane {

struct NewtonOptions {
  double tolerance = 1e-13;  // on max |f|; also stops when the Newton step reaches round-off of q
  int max_iterations = 50;
};

struct NewtonReport {
  int iterations = 0;
  double residual = 0;  // max |f| at the solution
};

// Solves for the coordinates `solve` (indices into q, one per holonomic constraint) from their
// current values in state.q. Throws kanedyn::Error if Newton does not converge.
NewtonReport solve_configuration(const System& system, KinematicsWorkspace& ws, State& state,
                                 const std::vector<std::size_t>& solve, const NewtonOptions& options = {});

// max |f(q, t)| over the holonomic constraints, and which constraint attains it.
std::pair<double, std::size_t> holonomic_residual(const System& system, KinematicsWorkspace& ws, const State& state);

// The state described by the model file: coordinates (with `solve:` found by Newton), time,
// parameters, independent speeds and the dependent speeds that follow. Throws kanedyn::Error with
// the state's location when the constraints are violated or cannot be solved.
State prepare_state(const System& system, KinematicsWorkspace& ws);

}  // namespace kanedyn::kane
