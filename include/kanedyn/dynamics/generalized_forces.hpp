// Stage: generalized forces, symbolically. From `loads:` the generalized active forces
// F_r = sum_P f_P . v_r^P + sum_B T_B . w_r^B (gravity, point forces, body torques, springs and
// dampers), and from the masses the generalized inertia forces F*_r = -(Q u')_r - L_r (Eq. 25 of
// the reference; L collects every term of -F* not proportional to u'). Every quantity is a named
// intermediate of the derivation's graph, so the tape compiler shares them.
#pragma once

#include "kanedyn/kane/derivation.hpp"
#include "kanedyn/model/description.hpp"

#include <vector>

namespace kanedyn::dynamics {

struct GeneralizedForces {
  std::vector<GiNaC::ex> F;  // nu: generalized active forces of the loads
  std::vector<GiNaC::ex> L;  // nu: F* = -Q u' - L
  GiNaC::ex V;               // potential energy of gravity and springs (0 without them)
  // For the recursive inertia forces of a hinge tree (recursive_forces.hpp), which take gravity's
  // part of F with them: F without it, and the gravitational acceleration (N components, zero
  // without gravity).
  std::vector<GiNaC::ex> F_without_gravity;
  kane::Vec3 g_N;
};

GeneralizedForces derive_generalized_forces(const model::Description& d, kane::Derivation& derivation);

// d/dt of an expression in q, u, t with u' held at zero: sum_j de/dq_j q_j' + de/dt, q' = W u + X
// (q' named once per derivation).
class TimeDerivative {
 public:
  TimeDerivative(const model::Description& d, kane::Derivation& derivation);
  GiNaC::ex operator()(const GiNaC::ex& e);
  const GiNaC::ex& qdot(std::size_t j) const { return qdot_[j]; }  // q'_j, named

 private:
  const model::Description& d_;
  kane::Derivation& der_;
  std::vector<GiNaC::ex> qdot_;
};

}  // namespace kanedyn::dynamics
