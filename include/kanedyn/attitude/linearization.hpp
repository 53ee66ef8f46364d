// The closed loop linearized at rest (η = 1, ε = ω = 0, y = 0, ξ = 0, d = 0) in the minimal
// coordinates z = [ε, ω, x (filter laws), ξ (integral laws)]; η = √(1 - |ε|²) is dependent.
// At a constant-disturbance equilibrium of laws 2 and 4 the linearization is the same (ε* = 0).
#pragma once

#include "kanedyn/attitude/controllers.hpp"
#include "kanedyn/attitude/plant.hpp"

#include <complex>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::attitude {

// Names of z's components ("eps1", ..., "w1", ..., "x1", ..., "xi1", ...).
std::vector<std::string> linear_state_names(const Controller& law);

// The Jacobian derived by hand (docs/attitude.md, "Linearization").
Eigen::MatrixXd jacobian_analytic(const RigidBody& body, const Controller& law);
// Central differences of the nonlinear closed loop with step h in every coordinate of z.
Eigen::MatrixXd jacobian_numeric(const RigidBody& body, const Controller& law, double h = 1e-6);

struct Mode {
  std::complex<double> eigenvalue;
  double damping_ratio;  // -Re λ / |λ|
  double time_constant;  // -1 / Re λ, s (negative: a growing mode; infinite when Re λ = 0)
};
struct Linearization {
  Eigen::MatrixXd A;
  std::vector<Mode> modes;   // slowest (largest Re λ) first
  double spectral_abscissa;  // max Re λ
  bool stable() const { return spectral_abscissa < 0; }
};
Linearization linearize(const Eigen::MatrixXd& A);
inline Linearization linearize(const RigidBody& body, const Controller& law) {
  return linearize(jacobian_analytic(body, law));
}

// J_max found independently of the formula: the inertia is scaled, J(s) = s J_shape / λ_max(J_shape),
// and s is bisected (relative width 1e-12) on the sign of the spectral abscissa of the *numerically*
// linearized closed loop. Returns the largest principal moment at which stability is lost, or
// nullopt if the loop is stable from λ_max = 1e-3 to 1e6 kg m².
std::optional<double> inertia_bound_bisection(const Eigen::Matrix3d& J_shape, const Controller& law);

}  // namespace kanedyn::attitude
