// Stage: batch. The impulse problem at many points of one or more state variables (independent
// coordinates, parameters, independent speeds before), on several threads: the one loop behind
// `kanedyn sweep`, `api::sweep` and Python's `Model.impulse_batch`. The points are cut into blocks
// by their number alone (at most 64, of at least 16 points), and the blocks into one contiguous
// chunk per thread (std::thread, a SensitivityWorkspace each); within a block a thread moves its
// copy of the state from point to point (move_state: the solved coordinates follow by Newton from
// the previous point, the dependent speeds follow, and so do the state's values written as
// expressions of what a point changes: kane::follow_state_expressions) and solves with every check
// of impulse::solve. The derivatives hold those values fixed (they are the tangents of the
// impulse problem at each point, not of the batch's path).
// A block's first point starts from the seed path: from the state by continuation through the
// first points of the blocks before it, in steps of at most `seed_step` (per variable), so that
// every block stays on the state's assembly branch. Every point thus ends the same sequence of
// solves whatever the number of threads: the results are the same, bit for bit.
#pragma once

#include "kanedyn/sensitivity/jacobians.hpp"

#include <functional>
#include <string>
#include <vector>

namespace kanedyn::sensitivity {

struct BatchOptions {
  std::size_t threads = 1;
  std::size_t min_points_per_thread = 1;  // fewer threads when the points are few
  bool derivatives = false;               // d/d variable along with each point (one variable only)
  // The largest continuation step along the seed path, one per variable (empty: every block's
  // first point is reached from the state in one step, halved by move_state where Newton needs it).
  std::vector<double> seed_step;
  // Asked on the calling thread between blocks of points and while it waits for the others; true
  // stops every thread and the result comes back with `cancelled` set (Ctrl-C from Python).
  std::function<bool()> cancel;
  std::string context = "batch";  // names the caller in messages: "sweep at point 3 (u4 = 1): ..."
};

struct BatchWarning {
  std::size_t point = 0;
  std::string message;  // impulse::Result::warnings of that point's solve
};

struct BatchResult {
  std::vector<Variable> variables;
  Eigen::MatrixXd values;                 // n x nv: the points asked for
  Eigen::MatrixXd q, u_before, u_after;   // n x nq, n x nu, n x nu
  Eigen::MatrixXd impulses;               // n x k
  Eigen::MatrixXd constraint_impulses;    // n x (activated constraints)
  Eigen::MatrixXd energy;                 // n x 2: kinetic energy before, after
  Eigen::MatrixXd d_u_after, d_impulses;  // n x nu, n x k (derivatives, one variable)
  std::vector<BatchWarning> warnings;     // in the order of the points
  bool cancelled = false;                 // stopped by BatchOptions::cancel: rows are partial
};

// Throws kanedyn::Error at the first point whose move or solve fails (whatever the threads), naming it:
// "CONTEXT at point i (NAME = VALUE, ...): what the stage said", located where the stage located it.
BatchResult batch(const kane::System& system, const impulse::Problem& problem, const Tangents& tangents,
                  const kane::State& state, const std::vector<Variable>& variables, const Eigen::MatrixXd& values,
                  const BatchOptions& options);

}  // namespace kanedyn::sensitivity
