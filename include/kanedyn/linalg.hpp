// Small dense linear-algebra helpers shared by the stages.
#pragma once

#include <Eigen/Dense>

namespace kanedyn {

// min |U_ii| / max |U_ii| of a partial-pivoting LU: a cheap singularity test that allocates
// nothing (Eigen's rcond() estimate allocates and costs several solves). 1 for an empty matrix.
inline double pivot_ratio(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  const auto d = lu.matrixLU().diagonal().cwiseAbs();
  if (d.size() == 0) return 1.0;
  const double hi = d.maxCoeff();
  return hi > 0 ? d.minCoeff() / hi : 0.0;
}

// Below this pivot ratio a factorized system is treated as singular: a physically posed one sits
// many orders above, an exact dependence at round-off (1e-16) below.
constexpr double kSingularPivotRatio = 1e-12;

}  // namespace kanedyn
