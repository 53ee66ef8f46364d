// DenseLU (fixed-size for n <= 6, dynamic above) against Eigen's dynamic PartialPivLU on random
// nonsymmetric matrices of every size the dispatch distinguishes: the same factorization, so the
// solutions agree to round-off; and the singularity test sees an exactly singular matrix.
#include "kanedyn/linalg.hpp"

#include <gtest/gtest.h>

namespace kanedyn {
namespace {

TEST(DenseLU, SolvesAndTransposedSolvesMatchEigensDynamicLU) {
  std::srand(3);
  for (Eigen::Index n = 1; n <= 9; ++n) {
    const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) + 2.0 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 3);
    DenseLU lu(n);
    lu.compute(A);
    const Eigen::PartialPivLU<Eigen::MatrixXd> ref(A);
    Eigen::MatrixXd X(n, 3);
    lu.solve_columns(B, X);
    Eigen::VectorXd xt(n);
    lu.solve_transpose(B.col(0), xt);
    // Residuals of a well-conditioned system (condition < 1e2 here): 1e-13.
    EXPECT_LT((A * X - B).cwiseAbs().maxCoeff(), 1e-13) << n;
    EXPECT_LT((A.transpose() * xt - B.col(0)).cwiseAbs().maxCoeff(), 1e-13) << n;
    EXPECT_LT((X - ref.solve(B)).cwiseAbs().maxCoeff(), 1e-13) << n;
    EXPECT_NEAR(lu.pivot_ratio(), pivot_ratio(ref), 1e-15) << n;
  }
}

TEST(DenseLU, ExactlySingularMatrixHasZeroPivotRatio) {
  for (Eigen::Index n : {2, 4, 8}) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
    A.col(n - 1) = A.col(0);  // two equal columns
    DenseLU lu(n);
    lu.compute(A);
    EXPECT_LT(lu.pivot_ratio(), kSingularPivotRatio) << n;
  }
  DenseLU empty(0);
  EXPECT_EQ(empty.pivot_ratio(), 1.0);
}

}  // namespace
}  // namespace kanedyn
