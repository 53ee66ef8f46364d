#include "kanedyn/linalg.hpp"

namespace kanedyn {

namespace {
template <int N>
using FixedLU = Eigen::PartialPivLU<Eigen::Matrix<double, N, N>>;

// The right-hand side as the factorization's own vector type: fixed-size triangular solves on a
// dynamic vector take Eigen's general path, which allocates.
template <class LU>
using VectorOf = Eigen::Matrix<double, LU::MatrixType::RowsAtCompileTime, 1>;
}  // namespace

DenseLU::DenseLU(Eigen::Index n) : n_(n), lu_(Dynamic(n)), scratch_(Eigen::VectorXd::Zero(n)) {
  switch (n) {
    case 1:
      lu_.emplace<FixedLU<1>>();
      break;
    case 2:
      lu_.emplace<FixedLU<2>>();
      break;
    case 3:
      lu_.emplace<FixedLU<3>>();
      break;
    case 4:
      lu_.emplace<FixedLU<4>>();
      break;
    case 5:
      lu_.emplace<FixedLU<5>>();
      break;
    case 6:
      lu_.emplace<FixedLU<6>>();
      break;
    default:
      break;
  }
}

void DenseLU::compute(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (n_ == 0) return;
  std::visit([&](auto& lu) { lu.compute(A); }, lu_);
}

double DenseLU::pivot_ratio() const {
  if (n_ == 0) return 1.0;
  return std::visit(
      [](const auto& lu) {
        const auto d = lu.matrixLU().diagonal().cwiseAbs();
        const double hi = d.maxCoeff();
        return hi > 0 ? d.minCoeff() / hi : 0.0;
      },
      lu_);
}

void DenseLU::solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  if (n_ == 0) return;
  std::visit(
      [&](const auto& lu) {
        using LU = std::decay_t<decltype(lu)>;
        if constexpr (LU::MatrixType::RowsAtCompileTime == Eigen::Dynamic) {
          x.noalias() = lu.solve(b);
        } else {
          const VectorOf<LU> y = b;
          const VectorOf<LU> z = lu.solve(y);
          x = z;
        }
      },
      lu_);
}

void DenseLU::solve_transpose(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  if (n_ == 0) return;
  // P A = L U, so A^T x = b is U^T L^T (P x) = b: two triangular solves in place, then P^T. By
  // hand: Eigen's transposed solve permutes in place, which allocates a mask for dynamic sizes.
  std::visit(
      [&](const auto& lu) {
        using LU = std::decay_t<decltype(lu)>;
        auto run = [&](auto& y) {
          const auto& LUm = lu.matrixLU();
          LUm.template triangularView<Eigen::Upper>().transpose().solveInPlace(y);
          LUm.template triangularView<Eigen::UnitLower>().transpose().solveInPlace(y);
          const auto& perm = lu.permutationP().indices();
          for (Eigen::Index i = 0; i < n_; ++i) x[i] = y[perm[i]];
        };
        if constexpr (LU::MatrixType::RowsAtCompileTime == Eigen::Dynamic) {
          scratch_ = b;
          run(scratch_);
        } else {
          VectorOf<LU> y = b;
          run(y);
        }
      },
      lu_);
}

void DenseLU::solve_columns(const Eigen::Ref<const Eigen::MatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> x) const {
  for (Eigen::Index j = 0; j < b.cols(); ++j) solve(b.col(j), x.col(j));
}

void DenseCholesky::compute(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  if (size() == 0) return;
  llt_.compute(A);
}

double DenseCholesky::pivot_ratio() const {
  if (size() == 0) return 1.0;
  if (llt_.info() != Eigen::Success) return 0.0;
  const auto d = llt_.matrixLLT().diagonal().cwiseAbs();
  const double hi = d.maxCoeff();
  if (!(hi > 0)) return 0.0;
  const double r = d.minCoeff() / hi;
  return r * r;
}

void DenseCholesky::solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  if (size() == 0) return;
  x = b;
  llt_.solveInPlace(x);
}

void DenseCholesky::solve_columns(const Eigen::Ref<const Eigen::MatrixXd>& b, Eigen::Ref<Eigen::MatrixXd> x) const {
  for (Eigen::Index j = 0; j < b.cols(); ++j) solve(b.col(j), x.col(j));
}

}  // namespace kanedyn
