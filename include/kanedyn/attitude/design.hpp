// Gain design for the velocity-free PIs (laws 4 and 5, docs/attitude.md "Gain design"): the
// largest integral gain the Routh–Hurwitz condition of the linearized loop allows at a given
// inertia (closed form, and eigenvalue bisection as an independent check).
#pragma once

#include "kanedyn/attitude/controllers.hpp"

namespace kanedyn::attitude {

// ki_max = (a/4)[-B + √(B² + 8 b kd kp)], B = 4 a² λ - b kd + 2 kp: the ki at which J_max = λ.
double ki_max_closed_form(double kp, double kd, double a, double b, double lambda);
// The same found by bisection (relative width 1e-12) on ki ∈ (0, a b kd / 2) on the sign of the
// spectral abscissa of the analytic Jacobian for J = λ I.
double ki_max_bisection(double kp, double kd, double a, double b, double lambda);

}  // namespace kanedyn::attitude
