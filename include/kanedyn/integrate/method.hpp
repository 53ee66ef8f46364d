// The integration methods of kanedyn/integrate, on their own so that descriptions (model files,
// scenarios) can name one without the integrator's interface.
#pragma once

namespace kanedyn::integrate {

// bdf, adams: SUNDIALS CVODE (variable step, error control); erk: SUNDIALS ARKODE's explicit
// Runge–Kutta (Dormand–Prince 5(4), variable step, error control); rk4: fixed-step classical RK4.
// Appended, never reordered: reports index names by the value.
enum class Method { bdf, adams, rk4, erk };

}  // namespace kanedyn::integrate
