// Stage: the integrator a run uses when its model names none (`simulate: integrator:` without
// `method:`). Mechanical motion is mostly non-stiff: CVODE's Adams–Moulton (variable order up to
// 12, fixed-point iteration: no Jacobian, one or two right-hand sides per step) is then the
// cheapest method measured on the chains of bench_dynamics (docs/performance.md). Stiffness in a
// mechanical model comes from strong damping (a stiff undamped spring oscillates, and every method
// must resolve that): a damped mode that decays at rate sigma bounds the step of a non-stiff
// method by a few / sigma whatever the accuracy asked for. The model is taken as stiff, and BDF
// (with its Newton solver) chosen, when such a mode decays within a hundredth of the output
// interval: sigma * output > 100.
#pragma once

#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/integrate/method.hpp"

namespace kanedyn::dynamics {

// The fastest decay rate (1/s) of the linear damping at the configuration of y: the largest
// -Re(lambda) over the eigenvalues lambda of du'/du at u = 0 (central differences; at u = 0 the
// velocity-quadratic inertia terms drop out of du'/du, leaving the dampers' M^-1 dF/du with the
// constraints in force in ws.mode), or 0 if there is no damping. ws.state.parameters must be set.
double damping_rate(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y);

// bdf if damping_rate(...) * output > 100, else adams.
integrate::Method default_method(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y,
                                 double output);

}  // namespace kanedyn::dynamics
