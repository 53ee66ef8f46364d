// Stage: constraint drift. The nonminimal equations hold the constraints at acceleration level
// only, so an integrator's error lets q and u leave the constraint manifold. After a step the
// hybrid stage measures the residual and, above the integrator's absolute tolerance, projects:
// q by Gauss-Newton with minimum-norm corrections onto f(q, t) = 0 (every holonomic row in force),
// then u onto C u + c = 0 by recomputing the dependent speeds, u_D = A u_I + B.
#pragma once

#include "kanedyn/dynamics/equations_of_motion.hpp"

namespace kanedyn::dynamics {

struct Residual {
  double position = 0;  // max |f(q, t)| over the holonomic rows in force
  double velocity = 0;  // max |C u + c| over all rows in force
  double max() const { return std::max(position, velocity); }
};

// At y = [q; u], time t, under ws.mode.
Residual constraint_residual(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y);

// Projects y in place; returns the residual after. Throws kanedyn::Error if Gauss-Newton fails.
Residual project(const Equations& eq, DynamicsWorkspace& ws, double t, Eigen::VectorXd& y);

}  // namespace kanedyn::dynamics
