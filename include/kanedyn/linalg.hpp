// Small dense linear-algebra helpers shared by the stages.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <variant>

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

// LU with partial pivoting of an n x n matrix whose n is fixed when the workspace is made (a
// model's sizes do not change between evaluations). For n <= kMaxFixedLU it is Eigen's
// fixed-size factorization, chosen once at construction: loops of compile-time length that the
// compiler unrolls, no blocking and no size logic per call, which is most of the cost of Eigen's
// dynamic LU on the 1x1 to 6x6 systems of small mechanisms. Above, Eigen's dynamic one.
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
  template <int N>
  using Fixed = Eigen::PartialPivLU<Eigen::Matrix<double, N, N>>;
  using Dynamic = Eigen::PartialPivLU<Eigen::MatrixXd>;
  Eigen::Index n_ = 0;
  std::variant<Fixed<1>, Fixed<2>, Fixed<3>, Fixed<4>, Fixed<5>, Fixed<6>, Dynamic> lu_;
  mutable Eigen::VectorXd scratch_;  // n: solve_transpose's intermediate (one thread per workspace)
};

// Cholesky (LL^T) of an n x n symmetric positive definite matrix whose n is fixed when the
// workspace is made: half the arithmetic of the LU and no pivot search. Used for the mass matrix
// when nothing else enters the system (an unconstrained right-hand side, the impulse solve
// without dependent speeds, the minimal form's N^T Q N) above DenseLU's fixed sizes, where the
// unrolled LU is faster still (use_cholesky).
class DenseCholesky {
 public:
  explicit DenseCholesky(Eigen::Index n = 0) : n_(n), llt_(n) {}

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
