#include "kanedyn/model/validate.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <sstream>

namespace kanedyn::model {

std::string inertia_problem(const Eigen::Matrix3d& I) {
  // Entries typed or computed to ~9 significant digits agree within 1e-9 of the largest; an
  // asymmetric entry from a typo differs by far more.
  const double scale = I.cwiseAbs().maxCoeff();
  for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {2, 0}}) {
    const double a = I(i, j), c = I(j, i);
    if (std::abs(a - c) > 1e-9 * scale)
      return std::string(" is not symmetric: I") + "xyz"[i] + "xyz"[j] + " = " + std::to_string(a) + " but I" +
             "xyz"[j] + "xyz"[i] + " = " + std::to_string(c);
  }
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
  std::ostringstream os;
  if (!(l[0] > 0)) {
    os << " is not positive definite (principal moments " << l[0] << ", " << l[1] << ", " << l[2]
       << "); a central inertia matrix has positive principal moments";
    return os.str();
  }
  // Round-off of the eigen-solver (~1e-16 relative) must not reject a lamina (I3 = I1 + I2).
  if (l[2] > (l[0] + l[1]) * (1 + 1e-9)) {
    os << ": principal moments (" << l[0] << ", " << l[1] << ", " << l[2]
       << ") violate the triangle inequality (the largest may not exceed the sum of the other two); no mass distribution has them";
    return os.str();
  }
  return "";
}

std::string mass_problem(double m) { return m > 0 ? "" : " must be positive"; }

std::string restitution_problem(double e) { return e >= 0 && e <= 1 ? "" : ": restitution must lie in [0, 1]"; }

}  // namespace kanedyn::model
