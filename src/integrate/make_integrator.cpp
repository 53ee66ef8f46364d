#include "stages.hpp"

#include "kanedyn/error.hpp"

#include <utility>

namespace kanedyn::integrate {

std::unique_ptr<Integrator> make_integrator(const Settings& s, std::size_t n, Function rhs, RootFunctions roots) {
  switch (s.method) {
    case Method::rk4:
      return make_rk4(s, n, std::move(rhs), std::move(roots));
    case Method::erk:
      if (s.post_step) throw Error("integrator method erk cannot apply a post-step projection; use bdf or rk4");
      return make_erk(s, n, std::move(rhs), std::move(roots));
    case Method::adams:
      if (s.post_step)
        throw Error(
            "integrator method adams cannot apply a post-step projection (CVODE projects only with bdf); use bdf or rk4");
      [[fallthrough]];
    case Method::bdf:
      return make_cvode(s, n, std::move(rhs), std::move(roots));
  }
  throw Error("unknown integrator method");
}

}  // namespace kanedyn::integrate
