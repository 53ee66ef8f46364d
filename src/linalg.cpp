#include "kanedyn/linalg.hpp"

#include <type_traits>

namespace kanedyn {

DenseLU::DenseLU(Eigen::Index n) : n_(n), lu_(Dynamic(n)), scratch_(Eigen::VectorXd::Zero(n)) {
  switch (n) {
    case 1:
      lu_.emplace<UnrolledLU<1>>();
      break;
    case 2:
      lu_.emplace<UnrolledLU<2>>();
      break;
    case 3:
      lu_.emplace<UnrolledLU<3>>();
      break;
    case 4:
      lu_.emplace<UnrolledLU<4>>();
      break;
    case 5:
      lu_.emplace<UnrolledLU<5>>();
      break;
    case 6:
      lu_.emplace<UnrolledLU<6>>();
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
        if constexpr (std::is_same_v<std::decay_t<decltype(lu)>, Dynamic>) return kanedyn::pivot_ratio(lu);
        else return lu.pivot_ratio();
      },
      lu_);
}

void DenseLU::solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  if (n_ == 0) return;
  std::visit(
      [&](const auto& lu) {
        if constexpr (std::is_same_v<std::decay_t<decltype(lu)>, Dynamic>) x.noalias() = lu.solve(b);
        else lu.solve(b.data(), x.data());
      },
      lu_);
}

void DenseLU::solve_transpose(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  if (n_ == 0) return;
  std::visit(
      [&](const auto& lu) {
        if constexpr (std::is_same_v<std::decay_t<decltype(lu)>, Dynamic>) {
          // P A = L U, so A^T x = b is U^T L^T (P x) = b: two triangular solves in place, then
          // P^T. By hand: Eigen's transposed solve permutes in place, which allocates a mask.
          scratch_ = b;
          const auto& LUm = lu.matrixLU();
          LUm.template triangularView<Eigen::Upper>().transpose().solveInPlace(scratch_);
          LUm.template triangularView<Eigen::UnitLower>().transpose().solveInPlace(scratch_);
          const auto& perm = lu.permutationP().indices();
          for (Eigen::Index i = 0; i < n_; ++i) x[i] = scratch_[perm[i]];
        } else {
          lu.solve_transpose(b.data(), x.data());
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
  if (!d.allFinite()) return 0.0;  // LLT takes a NaN pivot; minCoeff and maxCoeff pass over it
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
