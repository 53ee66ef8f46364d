#include "kanedyn/dynamics/projection.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/model/description.hpp"

#include <cmath>
#include <sstream>

namespace kanedyn::dynamics {

using Eigen::Index;
namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }

// f (holonomic rows in force: the model's, then the active switchable ones) and df/dq at ws.state.
void holonomic(const Equations& eq, DynamicsWorkspace& ws, Eigen::VectorXd& f, Eigen::MatrixXd& J) {
  const kane::System& s = eq.system();
  const Index nq = idx(s.nq()), mh = idx(s.num_holonomic());
  kane::holonomic_residual(s, ws.kin, ws.state);  // fills ws.kin.hol = [f | df/dq col-major]
  std::size_t extra = 0;
  for (std::size_t r : ws.mode.rows) extra += eq.rows()[r].holonomic;
  f.resize(mh + idx(extra));
  J.resize(mh + idx(extra), nq);
  f.head(mh) = ws.kin.hol.head(mh);
  for (Index j = 0; j < nq; ++j) J.col(j).head(mh) = ws.kin.hol.segment(mh + j * mh, mh);
  Index k = mh;
  for (std::size_t r : ws.mode.rows) {
    const SwitchRow& row = eq.rows()[r];
    if (!row.holonomic) continue;
    const Index at = idx(row.C + s.nu() + 2);
    f[k] = ws.out[at];
    J.row(k) = ws.out.segment(at + 1, nq).transpose();
    ++k;
  }
}
}  // namespace

Residual constraint_residual(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y) {
  Eigen::VectorXd ydot(y.size());
  evaluate_rhs(eq, ws, t, y.data(), ydot.data());
  Residual r;
  Eigen::VectorXd f;
  Eigen::MatrixXd J;
  holonomic(eq, ws, f, J);
  if (f.size()) r.position = f.cwiseAbs().maxCoeff();
  const Eigen::Map<const Eigen::VectorXd> u(y.data() + eq.nq(), idx(eq.nu()));
  if (ws.C_all.rows()) r.velocity = (ws.C_all * u + ws.c_all).cwiseAbs().maxCoeff();
  return r;
}

Residual project(const Equations& eq, DynamicsWorkspace& ws, double t, Eigen::VectorXd& y) {
  const Index nq = idx(eq.nq());
  Eigen::VectorXd ydot(y.size()), f;
  Eigen::MatrixXd J;
  // Gauss-Newton converges quadratically from a drifted state; a few iterations reach round-off.
  for (int it = 0; it < 8; ++it) {
    evaluate_rhs(eq, ws, t, y.data(), ydot.data());
    holonomic(eq, ws, f, J);
    if (f.size() == 0 || f.cwiseAbs().maxCoeff() < 1e-15 * (1 + y.head(nq).cwiseAbs().maxCoeff())) break;
    const Eigen::VectorXd dq = J.transpose() * (J * J.transpose()).ldlt().solve(f);
    y.head(nq) -= dq;
  }
  evaluate_rhs(eq, ws, t, y.data(), ydot.data());
  // u_D = A u_I + B with B = -C_D^-1 c.
  const auto& dep = ws.partition.dependent;
  const auto& ind = ws.partition.independent;
  if (!dep.empty()) {
    Eigen::VectorXd B(ws.c_all.size());
    ws.constraints.lu.solve(ws.c_all, B);
    B *= -1.0;
    for (std::size_t i = 0; i < dep.size(); ++i) {
      double v = B[idx(i)];
      for (std::size_t k = 0; k < ind.size(); ++k) v += ws.constraints.A(idx(i), idx(k)) * y[nq + idx(ind[k])];
      y[nq + idx(dep[i])] = v;
    }
  }
  const Residual r = constraint_residual(eq, ws, t, y);
  if (!(r.max() < 1e-6)) {
    std::ostringstream os;
    os << "at t = " << t << " the state could not be projected back onto the constraints (residual " << r.max()
       << "): the mechanism may have reached a singular configuration";
    throw Error(os.str());
  }
  return r;
}

}  // namespace kanedyn::dynamics
