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

// The state's values written as expressions in the model file (y3: L1*sin(q1), System::
// state_targets()) evaluated again at `state`, in the file's order, each but those named in
// `given` (the values a caller set itself): a state made after loading with other values of the
// coordinates and parameters they use follows them, as the file's state follows --set.
void follow_state_expressions(const System& system, KinematicsWorkspace& ws, State& state,
                              const std::vector<std::string>& given);

// Throws kanedyn::Error located at the frame when a quaternion rotation written with coordinates
// (System::quaternions()) is not of unit norm within 1e-9 at `state` — the check prepare_state
// makes of the file's state, for states made elsewhere (Python, a sweep, a batch).
void require_unit_quaternions(const System& system, const State& state);

// Below this pivot ratio of a block of W (q' = W u + X) the speeds no longer determine the
// coordinate rates to working accuracy: quantities through W lose about eps / ratio of their
// relative accuracy (a body-123 sequence 1e-7 from gimbal lock: ratio 1e-7, errors 2e-9 in the
// mass matrix; at the lock 6e-17 and 13 % in an impulse), so 1e-8 keeps them to ~1e-8.
constexpr double kKinematicalPivotRatio = 1e-8;

// Throws kanedyn::Error located at the speeds when a block of W (System::kinematical_blocks) is
// singular at the state evaluated into ws.kin (evaluate_kinematics): it names the coordinates and
// speeds, the pivot ratio and what to do (a rotation sequence's middle angle at ±pi/2 or 0, pi).
void require_regular_kinematics(const System& system, KinematicsWorkspace& ws, const State& state);

// A state made anywhere (the file, Python, a program) made ready for a solve, with the checks the
// file's state gets: the coordinates `solve` (indices into q) found by Newton from their values in
// state.q, the holonomic constraints checked (relative residual 1e-9), quaternions of unit norm,
// masses and inertias physical at its parameters, then the dependent speeds completed from the
// independent ones. Throws kanedyn::Error located at the model's `state:` (or constraints:).
void complete_state(const System& system, KinematicsWorkspace& ws, State& state, const std::vector<std::size_t>& solve);

// Only the last step: the dependent speeds completed at state's configuration, which need not
// satisfy the holonomic constraints (a mass matrix asked for at any q). Throws kanedyn::Error when
// the constraints are singular in the dependent speeds there.
void complete_speeds(const System& system, KinematicsWorkspace& ws, State& state);

// Throws kanedyn::Error when the holonomic constraints do not hold at state (relative residual
// above 1e-9: "state violates holonomic constraint 'loop' (residual ...)"), located at `state:`.
void require_holonomic(const System& system, KinematicsWorkspace& ws, const State& state);

// The state described by the model file: coordinates (with `solve:` found by Newton), time,
// parameters, independent speeds and the dependent speeds that follow. Throws kanedyn::Error with
// the state's location when the constraints are violated or cannot be solved.
State prepare_state(const System& system, KinematicsWorkspace& ws);

}  // namespace kanedyn::kane
