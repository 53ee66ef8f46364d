// The one time-integration layer of kanedyn: y' = f(t, y) with root finding, for `simulate` and
// the attitude module alike. SUNDIALS CVODE (BDF with a dense Newton solver, Adams with
// fixed-point iteration; variable step, error control from rtol/atol, roots located by CVODE's
// own root finder) and a fixed-step classical RK4 whose roots are located by bisection on
// re-taken partial steps. Independent of mechanics: callers hand in the right-hand side, the root
// functions and the hooks.
#pragma once

#include "kanedyn/integrate/method.hpp"

#include <Eigen/Dense>

#include <functional>
#include <memory>
#include <vector>

namespace kanedyn::integrate {

using Function = std::function<void(double t, const double* y, double* out)>;

// Modifies the accepted state of a step in place (renormalizing a quaternion, projecting onto
// constraints). rk4: after every step, including the partial step to a root. bdf: as CVODE's
// projection; err is then CVODE's local error estimate, to be projected the same way (it may be
// left as it is), and null otherwise. adams: not available (CVODE projects only with BDF).
using PostStep = std::function<void(double t, double* y, double* err)>;
// Sees every accepted internal step, (t, y) after the post-step hook: for metrics along the run.
// rk4 calls it right after evaluating the right-hand side at that same (t, y).
using Observer = std::function<void(double t, const double* y)>;

struct Settings {
  Method method = Method::bdf;
  double rtol = 1e-8, atol = 1e-10;  // bdf, adams
  double step = 0;                   // rk4
  double t_end = 0;                  // never integrate past it
  PostStep post_step;                // empty for none
  Observer observer;                 // empty for none
};

struct RootFunctions {
  std::size_t count = 0;
  std::vector<int> direction;  // per root: +1 rising only, -1 falling only, 0 both
  Function evaluate;           // g(t, y), count values
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts (again) from (t, y): after a jump of the state or any change of the right-hand side
  // (a mode, a held input). Between resets the right-hand side must be the same function: rk4
  // keeps the slope of its last accepted state for the next step.
  virtual void reset(double t, const Eigen::VectorXd& y) = 0;
  // Integrates towards t_stop and stops early at the first root crossing. Returns the time
  // reached, y the state there (just past the crossing); roots[i] = +1 / -1 for a root that rose
  // / fell, else 0.
  virtual double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) = 0;
  long steps = 0;  // accepted steps since construction
};

// Throws kanedyn::Error for settings the method cannot honour (rk4 without a positive step, a
// post-step hook with adams).
std::unique_ptr<Integrator> make_integrator(const Settings& settings, std::size_t n, Function rhs, RootFunctions roots);

}  // namespace kanedyn::integrate
