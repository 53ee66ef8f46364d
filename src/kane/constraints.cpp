#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kanedyn::kane {

namespace {
std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}
}  // namespace

std::string diagnose_singular_constraints(const Eigen::Ref<const Eigen::MatrixXd>& C, const ConstraintPartition& p,
                                          const std::vector<std::string>& speed_names,
                                          const Eigen::Ref<const Eigen::VectorXd>& c) {
  const Eigen::Index m = C.rows();
  // Rank-revealing QR of C^T: pivoted columns are independent constraint rows.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(C.transpose());
  qr.setThreshold(1e-10);
  const Eigen::Index rank = qr.rank();
  std::ostringstream os;
  if (rank < m && c.size() == m) {
    // Dependent rows may still disagree (u2 = 0 from a lock, u2 = 1 from a drive): then no speeds
    // satisfy them all, and "remove the duplicate" would be wrong advice. The least-squares
    // solution of C u = -c leaves a residual on exactly the rows that contradict each other;
    // 1e-8 of the rows' scale is far above the QR's rounding (1e-16 times the condition number
    // that the rank threshold 1e-10 allows).
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> rows(C);
    rows.setThreshold(1e-10);
    const Eigen::VectorXd residual = C * rows.solve(-c) + c;
    const double scale = std::max(1.0, c.cwiseAbs().maxCoeff());
    std::vector<std::string> conflicting;
    for (Eigen::Index i = 0; i < m; ++i)
      if (std::abs(residual[i]) > 1e-8 * scale) conflicting.push_back(p.row_names[static_cast<std::size_t>(i)]);
    if (!conflicting.empty()) {
      os << "the constraints are inconsistent at this configuration: " << join(conflicting)
         << (conflicting.size() > 1 ? " contradict each other" : " contradicts the others")
         << " (their rows of the constraint matrix are dependent, rank " << rank << " for " << m
         << " constraints, but their values differ), so no motion satisfies all of them; remove one or "
            "make them agree";
      return os.str();
    }
  }
  if (rank < m) {
    std::vector<std::string> redundant;
    for (Eigen::Index k = rank; k < m; ++k) redundant.push_back(p.row_names[qr.colsPermutation().indices()[k]]);
    os << "the constraints are redundant at this configuration: " << join(redundant)
       << (redundant.size() > 1 ? " depend" : " depends") << " on the others (rank of the constraint matrix is " << rank
       << " for " << m << " constraints); remove " << (redundant.size() > 1 ? "them" : "it") << " or the duplicate";
    return os.str();
  }
  // Full row rank, so some choice of m speeds works: the pivot columns of a QR of C.
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> cols(C);
  std::vector<std::string> chosen, suggestion;
  for (std::size_t d : p.dependent) chosen.push_back(speed_names[d]);
  for (Eigen::Index k = 0; k < m; ++k) suggestion.push_back(speed_names[cols.colsPermutation().indices()[k]]);
  os << "the constraints cannot be solved for the dependent speeds [" << join(chosen)
     << "] at this configuration (their columns of the constraint matrix are singular); a choice that works here is ["
     << join(suggestion) << "]";
  return os.str();
}

void partition_constraints(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& c,
                           const ConstraintPartition& p, const std::vector<std::string>& speed_names,
                           PartitionScratch& s) {
  const Eigen::Index m = C.rows();
  if (m == 0) return;
  for (Eigen::Index i = 0; i < m; ++i) s.C_D.col(i) = C.col(static_cast<Eigen::Index>(p.dependent[i]));
  for (std::size_t k = 0; k < p.independent.size(); ++k)
    s.C_I.col(static_cast<Eigen::Index>(k)) = C.col(static_cast<Eigen::Index>(p.independent[k]));
  s.lu.compute(s.C_D);
  if (!(s.lu.pivot_ratio() > kSingularPivotRatio)) throw Error(diagnose_singular_constraints(C, p, speed_names, c));
  if (!p.independent.empty()) {  // empty when the constraints take every speed (a ball resting on the ground)
    s.lu.solve_columns(s.C_I, s.A);
    s.A *= -1.0;
  }
  s.lu.solve(c, s.B);
  s.B *= -1.0;
}

void partition_constraints(const System& system, KinematicsWorkspace& ws) {
  partition_constraints(C(system, ws), c(system, ws), system.partition(), system.description().speed_names,
                        ws.constraints);
}

void complete_dependent_speeds(const System& system, const KinematicsWorkspace& ws, Eigen::VectorXd& u) {
  const auto& dep = system.dependent();
  const auto& ind = system.independent();
  for (std::size_t i = 0; i < dep.size(); ++i) {
    double v = ws.constraints.B[static_cast<Eigen::Index>(i)];
    for (std::size_t k = 0; k < ind.size(); ++k)
      v += ws.constraints.A(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) *
           u[static_cast<Eigen::Index>(ind[k])];
    u[static_cast<Eigen::Index>(dep[i])] = v;
  }
}

}  // namespace kanedyn::kane
