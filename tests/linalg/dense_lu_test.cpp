// DenseLU (fixed-size for n <= 6, dynamic above) against Eigen's dynamic PartialPivLU on random
// nonsymmetric matrices of every size the dispatch distinguishes: the same factorization, so the
// solutions agree to round-off; and the singularity test sees an exactly singular matrix.
#include "kanedyn/linalg.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

// A zero leading diagonal and rows in reverse order of magnitude: every column must swap rows,
// which Random + 2 I never makes the unrolled LU do. A permutation of a well-scaled system:
// residual 1e-13 as above, and the same pivots as Eigen's.
TEST(DenseLU, RowSwapsMatchEigensPivoting) {
  std::srand(5);
  for (Eigen::Index n = 2; n <= 7; ++n) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n) * 0.1;
    for (Eigen::Index i = 0; i < n; ++i) A(n - 1 - i, i) = 2.0 + static_cast<double>(i);  // anti-diagonal
    A(0, 0) = 0.0;
    const Eigen::VectorXd b = Eigen::VectorXd::Random(n);
    DenseLU lu(n);
    lu.compute(A);
    Eigen::VectorXd x(n);
    lu.solve(b, x);
    EXPECT_LT((A * x - b).cwiseAbs().maxCoeff(), 1e-13) << n;
    EXPECT_NEAR(lu.pivot_ratio(), pivot_ratio(Eigen::PartialPivLU<Eigen::MatrixXd>(A)), 1e-15) << n;
  }
}

// A NaN anywhere must read as singular (the pivot ratio is the singularity test of every solve).
TEST(DenseLU, NonFiniteEntriesReadAsSingular) {
  for (Eigen::Index n : {1, 3, 6, 8}) {
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n);
    A(n - 1, n - 1) = std::nan("");
    DenseLU lu(n);
    lu.compute(A);
    EXPECT_EQ(lu.pivot_ratio(), 0.0) << n;
    DenseCholesky llt(n);
    llt.compute(A);
    EXPECT_EQ(llt.pivot_ratio(), 0.0) << n;
  }
}

// DenseCholesky on SPD matrices against the LU's solution, its pivot ratio (min L_ii / max L_ii)^2
// of a diagonal matrix exactly, and 0 for a matrix that is not positive definite.
TEST(DenseCholesky, SolvesSymmetricPositiveDefiniteSystemsAndRefusesOthers) {
  std::srand(7);
  for (Eigen::Index n : {7, 12, 32}) {
    const Eigen::MatrixXd R = Eigen::MatrixXd::Random(n, n);
    const Eigen::MatrixXd A = R * R.transpose() + static_cast<double>(n) * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, 2);
    DenseCholesky llt(n);
    llt.compute(A);
    Eigen::MatrixXd X(n, 2);
    llt.solve_columns(B, X);
    // Condition under 1e2 (eigenvalues between n and about 2n + n^2/3): 1e-12 on the residual.
    EXPECT_LT((A * X - B).cwiseAbs().maxCoeff(), 1e-12) << n;
    EXPECT_GT(llt.pivot_ratio(), kSingularPivotRatio) << n;
  }
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(8, 8);
  D.diagonal() << 4, 1, 9, 16, 2, 3, 5, 6;
  DenseCholesky diagonal(8);
  diagonal.compute(D);
  EXPECT_NEAR(diagonal.pivot_ratio(), 1.0 / 16.0, 1e-15);  // (1 / 4)^2
  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(8, 8);
  indefinite(3, 3) = -1.0;
  DenseCholesky refused(8);
  refused.compute(indefinite);
  EXPECT_EQ(refused.pivot_ratio(), 0.0);
}

}  // namespace
}  // namespace kanedyn
