// Small dense linear-algebra helpers shared by the stages.
#pragma once

#include "kanedyn/error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>

namespace kanedyn {

// min |U_ii| / max |U_ii| of a partial-pivoting LU: a cheap singularity test that allocates
// nothing (Eigen's rcond() estimate allocates and costs several solves). 1 for an empty matrix.
inline double pivot_ratio(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  const auto d = lu.matrixLU().diagonal().cwiseAbs();
  if (d.size() == 0) return 1.0;
  if (!d.allFinite()) return 0.0;  // minCoeff and maxCoeff would pass over a NaN
  const double hi = d.maxCoeff();
  return hi > 0 ? d.minCoeff() / hi : 0.0;
}

// Below this pivot ratio a factorized system is treated as singular: a physically posed one sits
// many orders above, an exact dependence at round-off (1e-16) below.
constexpr double kSingularPivotRatio = 1e-12;

// LU with partial pivoting of an N x N matrix, N fixed at compile time: every loop has a
// compile-time bound, so the compiler unrolls the factorization and the triangular solves into
// straight-line code. Eigen's fixed-size PartialPivLU runs its general unblocked loops with
// run-time bounds (about 400 instructions for 4 x 4, where this takes about a third). The same
// algorithm as Eigen's (largest pivot in the column, the first on a tie; a zero pivot is left
// undivided), so the two agree to round-off (tests/linalg/dense_lu_test.cpp).
template <int N>
class UnrolledLU {
 public:
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& A) {
    KANEDYN_THROW_UNLESS(A.rows() == N && A.cols() == N, "UnrolledLU<", N, "> of a ", A.rows(), " x ", A.cols(),
                         " matrix");
    for (int c = 0; c < N; ++c)
      for (int r = 0; r < N; ++r) lu_[c * N + r] = A(r, c);
    for (int i = 0; i < N; ++i) perm_[i] = i;
    for (int k = 0; k < N; ++k) {
      int p = k;
      double best = std::abs(lu_[k * N + k]);
      for (int r = k + 1; r < N; ++r)
        if (std::abs(lu_[k * N + r]) > best) best = std::abs(lu_[k * N + r]), p = r;
      if (p != k) {
        for (int c = 0; c < N; ++c) std::swap(lu_[c * N + k], lu_[c * N + p]);
        std::swap(perm_[k], perm_[p]);
      }
      const double pivot = lu_[k * N + k];
      if (pivot != 0.0)
        for (int r = k + 1; r < N; ++r) lu_[k * N + r] /= pivot;
      for (int c = k + 1; c < N; ++c)
        for (int r = k + 1; r < N; ++r) lu_[c * N + r] -= lu_[k * N + r] * lu_[c * N + k];
    }
  }
  // 0 (singular) when a pivot is not finite: min and max would pass over a NaN.
  double pivot_ratio() const {
    double lo = std::abs(lu_[0]), hi = lo;
    for (int i = 0; i < N; ++i) {
      const double d = std::abs(lu_[i * N + i]);
      if (!std::isfinite(d)) return 0.0;
      lo = std::min(lo, d), hi = std::max(hi, d);
    }
    return hi > 0 ? lo / hi : 0.0;
  }
  // P A = L U: L y = P b, then U x = y. b and x may alias.
  void solve(const double* b, double* x) const {
    double y[N];
    for (int i = 0; i < N; ++i) y[i] = b[perm_[i]];
    for (int i = 1; i < N; ++i)
      for (int j = 0; j < i; ++j) y[i] -= lu_[j * N + i] * y[j];
    for (int i = N - 1; i >= 0; --i) {
      for (int j = i + 1; j < N; ++j) y[i] -= lu_[j * N + i] * y[j];
      y[i] /= lu_[i * N + i];
    }
    for (int i = 0; i < N; ++i) x[i] = y[i];
  }
  // A^T x = b is U^T L^T (P x) = b: U^T w = b, L^T z = w, x = P^T z. b and x may alias.
  void solve_transpose(const double* b, double* x) const {
    double z[N];
    for (int i = 0; i < N; ++i) {
      z[i] = b[i];
      for (int j = 0; j < i; ++j) z[i] -= lu_[i * N + j] * z[j];
      z[i] /= lu_[i * N + i];
    }
    for (int i = N - 2; i >= 0; --i)
      for (int j = i + 1; j < N; ++j) z[i] -= lu_[i * N + j] * z[j];
    double out[N];
    for (int i = 0; i < N; ++i) out[perm_[i]] = z[i];
    for (int i = 0; i < N; ++i) x[i] = out[i];
  }

 private:
  double lu_[N * N] = {};  // column-major: L below the diagonal (unit diagonal implied), U on and above
  int perm_[N] = {};       // row i of P A is row perm_[i] of A
};

// LU with partial pivoting of an n x n matrix whose n is fixed when the workspace is made (a
// model's sizes do not change between evaluations). For n <= kMaxFixedLU it is UnrolledLU<n>,
// chosen once at construction: no blocking and no size logic per call, which is most of the cost
// of Eigen's LU on the 1x1 to 6x6 systems of small mechanisms. Above, Eigen's dynamic one.
class DenseLU {
 public:
  static constexpr int kMaxFixedLU = 6;
  explicit DenseLU(Eigen::Index n = 0);

  Eigen::Index size() const { return n_; }
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& A);
  double pivot_ratio() const;  // as kanedyn::pivot_ratio; 1 for n = 0

  // x = A^-1 b and x = A^-T b for one right-hand side; nothing is allocated. x must not alias b.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const;
  void solve_transpose(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const;
  // Column by column (vector solves; Eigen's blocked multi-column solve allocates panels).
  void solve_columns(const Eigen::Ref<const Eigen::MatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> x) const;

 private:
  using Dynamic = Eigen::PartialPivLU<Eigen::MatrixXd>;
  Eigen::Index n_ = 0;
  std::variant<UnrolledLU<1>, UnrolledLU<2>, UnrolledLU<3>, UnrolledLU<4>, UnrolledLU<5>, UnrolledLU<6>, Dynamic> lu_;
  mutable Eigen::VectorXd scratch_;  // n: solve_transpose's intermediate (one thread per workspace)
};

// Cholesky (LL^T) of an n x n symmetric positive definite matrix whose n is fixed when the
// workspace is made: half the arithmetic of the LU and no pivot search. Used for the mass matrix
// when nothing else enters the system (an unconstrained right-hand side, the impulse solve
// without dependent speeds, the minimal form's N^T Q N) above DenseLU's fixed sizes, where the
// unrolled LU is faster still (use_cholesky).
class DenseCholesky {
 public:
  // Factorizes the identity once, so that the LLT's status is set before the workspace holding it
  // is copied (Eigen's LLT(size) leaves it uninitialized: UBSan's invalid enum load).
  explicit DenseCholesky(Eigen::Index n = 0) : n_(n), llt_(Eigen::MatrixXd::Identity(n, n)) {}

  Eigen::Index size() const { return n_; }
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& A);  // reads the lower triangle
  // (min L_ii / max L_ii)^2, the scale of the LU's pivot ratio on the same matrix (its pivots are
  // the squares of L's diagonal, up to the row scaling); 0 when A is not positive definite.
  double pivot_ratio() const;

  // As DenseLU's: nothing is allocated; x must not alias b.
  void solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const;
  void solve_columns(const Eigen::Ref<const Eigen::MatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> x) const;

 private:
  Eigen::Index n_ = 0;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

// Whether an n x n system known to be symmetric positive definite is solved by DenseCholesky:
// above DenseLU's fixed sizes (bench_dynamics BM_ChainRhs, bench_impulse BM_ChainSolve).
inline bool use_cholesky(Eigen::Index n) { return n > DenseLU::kMaxFixedLU; }

}  // namespace kanedyn
