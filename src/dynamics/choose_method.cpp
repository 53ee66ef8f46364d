#include "kanedyn/dynamics/choose_method.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>

namespace kanedyn::dynamics {

using Eigen::Index;

namespace {
// Steps of the central differences. The derivative is odd in h, so the velocity-quadratic terms
// cancel exactly and the error is O(h^2) from cubic terms only; h = 1e-5 leaves round-off at
// ~eps |u'| / h ~ 1e-11 relative.
constexpr double kStep = 1e-5;
// sigma * output above which the model is stiff (header).
constexpr double kStiffRatio = 100;
}  // namespace

double damping_rate(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y) {
  const Index nq = static_cast<Index>(eq.nq()), nu = static_cast<Index>(eq.nu());
  if (nu == 0) return 0;  // nothing moves: no damping (and Eigen has no eigenvalues of a 0 x 0 matrix)
  Eigen::VectorXd x = y, plus(nq + nu), minus(nq + nu);
  x.tail(nu).setZero();
  Eigen::MatrixXd J(nu, nu);
  for (Index j = 0; j < nu; ++j) {
    x[nq + j] = kStep;
    evaluate_rhs(eq, ws, t, x.data(), plus.data());
    x[nq + j] = -kStep;
    evaluate_rhs(eq, ws, t, x.data(), minus.data());
    x[nq + j] = 0;
    J.col(j) = (plus.tail(nu) - minus.tail(nu)) / (2 * kStep);
  }
  const Eigen::VectorXcd lambda = Eigen::EigenSolver<Eigen::MatrixXd>(J, false).eigenvalues();
  double sigma = 0;
  for (const auto& l : lambda) sigma = std::max(sigma, -l.real());
  return sigma;
}

integrate::Method default_method(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y,
                                 double output) {
  return damping_rate(eq, ws, t, y) * output > kStiffRatio ? integrate::Method::bdf : integrate::Method::adams;
}

}  // namespace kanedyn::dynamics
