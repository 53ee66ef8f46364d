// The integrators behind make_integrator (one per file); private to src/integrate.
#pragma once

#include "kanedyn/integrate/integrator.hpp"

namespace kanedyn::integrate {

// Method::rk4.
std::unique_ptr<Integrator> make_rk4(const Settings& settings, std::size_t n, Function rhs, RootFunctions roots);
// Method::bdf and Method::adams.
std::unique_ptr<Integrator> make_cvode(const Settings& settings, std::size_t n, Function rhs, RootFunctions roots);
// Method::erk.
std::unique_ptr<Integrator> make_erk(const Settings& settings, std::size_t n, Function rhs, RootFunctions roots);

}  // namespace kanedyn::integrate
