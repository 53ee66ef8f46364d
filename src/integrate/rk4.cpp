// Method::rk4 behind make_integrator: the RK4 of integrate/rk4.hpp on a state of any size with a
// type-erased right-hand side.
#include "stages.hpp"

#include "kanedyn/integrate/rk4.hpp"

namespace kanedyn::integrate {

std::unique_ptr<Integrator> make_rk4(const Settings& s, std::size_t n, Function rhs, RootFunctions roots) {
  return std::make_unique<Rk4<Eigen::Dynamic, Function>>(s, n, std::move(rhs), std::move(roots));
}

}  // namespace kanedyn::integrate
