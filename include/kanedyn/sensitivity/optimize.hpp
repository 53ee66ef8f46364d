// Stage: optimize. Minimizes or maximizes an Objective over bounded state variables (independent
// coordinates, parameters, independent speeds before) with a gradient-based NLopt method fed the
// analytic gradient (Jacobians and the objective's symbolic derivative). Each evaluation moves the
// state from the previous iterate (Newton on the solved coordinates), so the optimizer walks on
// the state's assembly branch. A local method: it finds the optimum nearest its start.
#pragma once

#include "kanedyn/sensitivity/objective.hpp"

#include <string>
#include <vector>

namespace kanedyn::sensitivity {

struct Bound {
  Variable variable;
  double lower = 0, upper = 0;
};

struct OptimizeOptions {
  bool maximize = false;
  std::string algorithm = "slsqp";  // slsqp (LD_SLSQP) or mma (LD_MMA)
  double x_tolerance = 1e-12;       // on the variables: relative, and absolute times the bound width
  int max_evaluations = 500;
};

struct OptimizeResult {
  std::vector<double> x;  // per bound, the optimum
  double objective = 0;
  Eigen::VectorXd gradient;  // d objective / d variable at the optimum
  double gradient_norm = 0;
  double projected_gradient_norm = 0;  // without the components held by an active bound
  int evaluations = 0;
  std::string status;                 // NLopt's reason for stopping
  kane::State state;                  // at the optimum
  std::vector<std::string> warnings;  // the impulse solve's at the optimum (a pulling impulse, ...)
};

// Starts from `state` (values clamped into the bounds). Throws kanedyn::Error for an unknown
// algorithm, empty bounds, or when the problem cannot be solved at an iterate.
OptimizeResult optimize(const kane::System& system, const impulse::Problem& problem, const Tangents& tangents,
                        const kane::State& state, const Objective& objective, const std::vector<Bound>& bounds,
                        const OptimizeOptions& options);

}  // namespace kanedyn::sensitivity
