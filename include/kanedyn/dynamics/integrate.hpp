// Stage: time integration of y' = f(t, y) with root finding. SUNDIALS CVODE (BDF with a dense
// Newton solver, Adams with fixed-point iteration; variable step, error control from rtol/atol,
// roots located by CVODE's own root finder) and a fixed-step classical RK4 whose roots are
// located by bisection on re-taken partial steps. Independent of mechanics: the hybrid stage
// hands in the right-hand side and the root functions.
#pragma once

#include "kanedyn/model/description.hpp"

#include <Eigen/Dense>

#include <functional>
#include <memory>
#include <vector>

namespace kanedyn::dynamics {

using Function = std::function<void(double t, const double* y, double* out)>;

struct IntegratorSettings {
  model::IntegratorMethod method = model::IntegratorMethod::bdf;
  double rtol = 1e-8, atol = 1e-10;
  double step = 0;      // rk4
  double t_end = 0;     // never integrate past it
  // bdf: projects y in place onto the constraints after every step (CVODE's projection); empty
  // for none. The other methods leave it to the caller between calls to advance().
  std::function<void(double t, double* y)> project;
};

struct RootFunctions {
  std::size_t count = 0;
  std::vector<int> direction;  // per root: +1 rising only, -1 falling only, 0 both
  Function evaluate;           // g(t, y), count values
};

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Starts (again) from (t, y): after a jump of the state or a change of the equations.
  virtual void reset(double t, const Eigen::VectorXd& y) = 0;
  // Integrates towards t_stop and stops early at the first root crossing. Returns the time
  // reached, y the state there (just past the crossing); roots[i] = +1 / -1 for a root that rose
  // / fell, else 0.
  virtual double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) = 0;
  long steps = 0;
};

// Throws kanedyn::Error for a method this build cannot provide (CVODE missing).
std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& settings, std::size_t n, Function rhs,
                                            RootFunctions roots);

}  // namespace kanedyn::dynamics
