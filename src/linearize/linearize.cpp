#include "kanedyn/linearize/linearize.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/suggest.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kanedyn::linearize {

using Eigen::Index;
using Eigen::MatrixXd;

namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }

// An entry of A counts as zero below this fraction of A's largest entry: structural zeros come out
// as exact zeros or round-off of cancelling terms (1e-15 relative), real couplings far above.
constexpr double kZeroCoupling = 1e-10;

bool contains(const std::vector<std::size_t>& v, std::size_t x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// The independent states z = [q_I; u_I] and their indices into y = [q; u].
struct Partition {
  std::vector<std::size_t> q_ind, u_ind, u_dep;
  std::vector<std::size_t> z_to_y;
  std::vector<std::string> names;
};

Partition partition(const kane::System& s, const std::vector<std::size_t>& solved) {
  const model::Description& d = s.description();
  Partition p;
  for (std::size_t j = 0; j < s.nq(); ++j)
    if (!contains(solved, j)) p.q_ind.push_back(j);
  p.u_ind = s.independent();
  p.u_dep = s.dependent();
  for (std::size_t j : p.q_ind) p.z_to_y.push_back(j), p.names.push_back(d.coordinate_names[j]);
  for (std::size_t r : p.u_ind) p.z_to_y.push_back(s.nq() + r), p.names.push_back(d.speed_names[r]);
  return p;
}

// Kept positions in z: the explicit list, or the automatic rule (linearize.hpp).
std::vector<std::size_t> kept_states(const MatrixXd& A, const Partition& p, std::size_t nq_ind, const Selection& sel,
                                     const std::string& file) {
  const double tol = kZeroCoupling * std::max(1.0, A.cwiseAbs().maxCoeff());
  const std::size_t nz = p.names.size();
  std::vector<std::size_t> keep;
  if (!sel.keep.empty()) {
    for (const auto& name : sel.keep) {
      auto it = std::find(p.names.begin(), p.names.end(), name);
      if (it == p.names.end())
        throw Error(
            Location{file, 0, 0}, "linearize: '" + name +
                                      "' is not an independent coordinate or speed (solved coordinates and "
                                      "dependent speeds follow the others); independent: " +
                                      [&] {
                                        std::string all;
                                        for (const auto& n : p.names) all += (all.empty() ? "" : ", ") + n;
                                        return all;
                                      }());
      keep.push_back(static_cast<std::size_t>(it - p.names.begin()));
    }
    std::sort(keep.begin(), keep.end());
    keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  } else {
    std::vector<bool> on(nz, true);
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t k = 0; k < nz; ++k) {
        if (!on[k]) continue;
        double col = 0, row = 0;
        for (std::size_t i = 0; i < nz; ++i)
          if (on[i]) col = std::max(col, std::abs(A(idx(i), idx(k)))), row = std::max(row, std::abs(A(idx(k), idx(i))));
        const bool coordinate = k < nq_ind;
        if (col <= tol && (coordinate || row <= tol)) on[k] = false, changed = true;
      }
    }
    for (std::size_t k = 0; k < nz; ++k)
      if (on[k]) keep.push_back(k);
    if (keep.empty())
      throw Error(Location{file, 0, 0},
                  "linearize: every state is cyclic or decoupled at this state; name the states to keep (keep:)");
  }
  for (std::size_t k = 0; k < nz; ++k) {
    if (contains(keep, k)) continue;
    for (std::size_t i : keep)
      if (std::abs(A(idx(i), idx(k))) > tol)
        throw Error(Location{file, 0, 0}, "linearize: the kept state '" + p.names[i] + "' depends on '" + p.names[k] +
                                              "', which is not kept; keep it too");
  }
  return keep;
}

void sort_eigenvalues(Eigen::VectorXcd& ev) {
  std::vector<std::complex<double>> v(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  for (std::size_t i = 0; i < v.size(); ++i) ev[idx(i)] = v[i];
}
}  // namespace

LinearizeWorkspace::LinearizeWorkspace(const dynamics::Equations& eq, const Linearization& lin)
    : dyn(eq),
      inputs(Eigen::VectorXd::Zero(lin.tape().num_inputs())),
      slots(lin.tape().make_slots()),
      out(Eigen::VectorXd::Zero(idx(lin.tape().num_outputs()))),
      ydot(Eigen::VectorXd::Zero(idx(eq.state_size()))) {}

double damping_ratio(std::complex<double> lambda) {
  const double r = std::abs(lambda);
  return r == 0 ? 0.0 : -lambda.real() / r;
}

LinearModel linearize(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws,
                      const kane::State& state, const std::vector<std::size_t>& solved, const Selection& selection) {
  const kane::System& s = eq.system();
  const model::Description& d = s.description();
  const std::size_t nq = s.nq(), nu = s.nu(), mh = s.num_holonomic(), m = s.num_constraints(), ny = nq + nu;
  KANEDYN_THROW_UNLESS(solved.size() == mh, solved.size(), " solved coordinates for ", mh, " holonomic constraints");

  // The state's motion: u' and the multipliers.
  ws.dyn.state.parameters = state.parameters;
  Eigen::VectorXd y(idx(ny));
  y << state.q, state.u;
  dynamics::evaluate_rhs(eq, ws.dyn, state.t, y.data(), ws.ydot.data());
  dynamics::constraint_multipliers(eq, ws.dyn);
  kane::assemble_mass_matrix(s, ws.dyn.kin);  // the articulated-body pass forms none
  const Index n0 = idx(s.num_tape_inputs());
  ws.inputs.head(n0) = ws.dyn.kin.inputs;
  ws.inputs.segment(n0, idx(nu)) = state.u;
  ws.inputs.segment(n0 + idx(nu), idx(nu)) = ws.ydot.tail(idx(nu));
  if (m > 0) ws.inputs.tail(idx(m)) = ws.dyn.mu;
  lin.tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.slots,
                      {ws.out.data(), static_cast<std::size_t>(ws.out.size())});
  const std::size_t rows = lin.rows();
  auto D = [&](std::size_t row, std::size_t base) { return ws.out[idx(base * rows + row)]; };

  // J = d[q'; u']/d[q; u], Jp = d[q'; u']/d parameters.
  const MatrixXd& Q = ws.dyn.kin.Q;
  MatrixXd C(idx(m), idx(nu));
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t r = 0; r < nu; ++r) C(idx(i), idx(r)) = D(lin.V_row() + i, nq + r);
  MatrixXd KKT = MatrixXd::Zero(idx(nu + m), idx(nu + m));
  KKT.topLeftCorner(idx(nu), idx(nu)) = Q;
  KKT.topRightCorner(idx(nu), idx(m)) = -C.transpose();
  KKT.bottomLeftCorner(idx(m), idx(nu)) = C;
  const Eigen::PartialPivLU<MatrixXd> kkt(KKT);
  MatrixXd rhs(idx(nu + m), idx(lin.bases()));
  for (std::size_t b = 0; b < lin.bases(); ++b) {
    for (std::size_t r = 0; r < nu; ++r) rhs(idx(r), idx(b)) = D(lin.R_row() + r, b);
    for (std::size_t i = 0; i < m; ++i) rhs(idx(nu + i), idx(b)) = -D(lin.G_row() + i, b);
  }
  const MatrixXd da = kkt.solve(rhs).topRows(idx(nu));
  MatrixXd J(idx(ny), idx(lin.bases()));
  for (std::size_t b = 0; b < lin.bases(); ++b)
    for (std::size_t j = 0; j < nq; ++j) J(idx(j), idx(b)) = D(lin.K_row() + j, b);
  J.bottomRows(idx(nu)) = da;

  // The tangent of the constraint manifold.
  const Partition part = partition(s, solved);
  const std::size_t nz = part.names.size(), nqi = part.q_ind.size();
  MatrixXd P = MatrixXd::Zero(idx(ny), idx(nz));
  for (std::size_t k = 0; k < nz; ++k) P(idx(part.z_to_y[k]), idx(k)) = 1;
  if (mh > 0) {
    MatrixXd H_D(idx(mh), idx(mh)), H_I(idx(mh), idx(nz));
    H_I.setZero();
    for (std::size_t i = 0; i < mh; ++i) {
      for (std::size_t l = 0; l < mh; ++l) H_D(idx(i), idx(l)) = D(lin.f_row() + i, solved[l]);
      for (std::size_t k = 0; k < nqi; ++k) H_I(idx(i), idx(k)) = D(lin.f_row() + i, part.q_ind[k]);
    }
    const MatrixXd dq_D = -H_D.partialPivLu().solve(H_I);
    for (std::size_t l = 0; l < mh; ++l) P.row(idx(solved[l])) = dq_D.row(idx(l));
  }
  MatrixXd N = MatrixXd::Zero(idx(nu), idx(part.u_ind.size()));  // du/du_I at fixed q
  for (std::size_t k = 0; k < part.u_ind.size(); ++k) N(idx(part.u_ind[k]), idx(k)) = 1;
  if (m > 0) {
    MatrixXd C_D(idx(m), idx(m)), G(idx(m), idx(nq));
    for (std::size_t i = 0; i < m; ++i) {
      for (std::size_t l = 0; l < m; ++l) C_D(idx(i), idx(l)) = C(idx(i), idx(part.u_dep[l]));
      for (std::size_t j = 0; j < nq; ++j) G(idx(i), idx(j)) = D(lin.V_row() + i, j);
    }
    const Eigen::PartialPivLU<MatrixXd> cd(C_D);
    // C_D du_D = -(C_I du_I + G dq), over the whole tangent at once (the u_D rows of P are zero).
    const MatrixXd du_D = -cd.solve(C * P.bottomRows(idx(nu)) + G * P.topRows(idx(nq)));
    for (std::size_t l = 0; l < m; ++l) P.row(idx(nq + part.u_dep[l])) = du_D.row(idx(l));
    MatrixXd C_I(idx(m), idx(part.u_ind.size()));
    for (std::size_t k = 0; k < part.u_ind.size(); ++k) C_I.col(idx(k)) = C.col(idx(part.u_ind[k]));
    const MatrixXd A_dep = -cd.solve(C_I);
    for (std::size_t l = 0; l < m; ++l) N.row(idx(part.u_dep[l])) = A_dep.row(idx(l));
  }

  const MatrixXd JP = J.leftCols(idx(ny)) * P;
  MatrixXd A_z(idx(nz), idx(nz));
  for (std::size_t k = 0; k < nz; ++k) A_z.row(idx(k)) = JP.row(idx(part.z_to_y[k]));
  const std::vector<std::size_t> keep = kept_states(A_z, part, nqi, selection, d.file);

  LinearModel out;
  std::vector<std::size_t> input_cols;
  for (const auto& name : selection.inputs) {
    const auto it = std::find(d.parameter_names.begin(), d.parameter_names.end(), name);
    if (it == d.parameter_names.end())
      throw Error(Location{d.file, 0, 0},
                  "linearize: input '" + name + "' is not a parameter" + did_you_mean(name, d.parameter_names));
    input_cols.push_back(ny + static_cast<std::size_t>(it - d.parameter_names.begin()));
    out.inputs.push_back(name);
  }
  const Index k = idx(keep.size());
  out.A.resize(k, k);
  out.B.resize(k, idx(input_cols.size()));
  for (Index i = 0; i < k; ++i) {
    for (Index j = 0; j < k; ++j) out.A(i, j) = A_z(idx(keep[idx(i)]), idx(keep[idx(j)]));
    for (std::size_t w = 0; w < input_cols.size(); ++w)
      out.B(i, idx(w)) = J(idx(part.z_to_y[keep[idx(i)]]), idx(input_cols[w]));
  }
  for (std::size_t z : keep) out.states.push_back(part.names[z]);
  for (std::size_t z = 0; z < nz; ++z)
    if (!contains(keep, z)) out.dropped.push_back(part.names[z]);
  out.eigenvalues = Eigen::EigenSolver<MatrixXd>(out.A, false).eigenvalues();
  sort_eigenvalues(out.eigenvalues);

  // Steadiness.
  out.acceleration_residual = ws.ydot.tail(idx(nu)).cwiseAbs().maxCoeff();
  for (std::size_t z : keep) {
    const double rate = std::abs(ws.ydot[idx(part.z_to_y[z])]);
    if (rate > out.kept_rate_residual || out.kept_rate_worst.empty())
      out.kept_rate_residual = rate, out.kept_rate_worst = part.names[z];
  }

  // Second-order form: the kept coordinates' rates are the kept speeds, one to one.
  std::vector<std::size_t> kq, ku;
  for (Index i = 0; i < k; ++i) (keep[idx(i)] < nqi ? kq : ku).push_back(static_cast<std::size_t>(i));
  if (!kq.empty() && kq.size() == ku.size()) {
    const double tol = kZeroCoupling * std::max(1.0, out.A.cwiseAbs().maxCoeff());
    bool identity = true;
    for (std::size_t i = 0; i < kq.size(); ++i)
      for (std::size_t j = 0; j < kq.size(); ++j) {
        identity = identity && std::abs(out.A(idx(kq[i]), idx(kq[j]))) <= tol &&
                   std::abs(out.A(idx(kq[i]), idx(ku[j])) - (i == j ? 1.0 : 0.0)) <= tol;
      }
    if (identity) {
      out.second_order = true;
      const Index n2 = idx(kq.size());
      const MatrixXd M_I = N.transpose() * Q * N;
      out.M.resize(n2, n2);
      MatrixXd A21(n2, n2), A22(n2, n2), B2(n2, out.B.cols());
      for (Index i = 0; i < n2; ++i) {
        const std::size_t ui = keep[ku[idx(i)]] - nqi;
        for (Index j = 0; j < n2; ++j) {
          out.M(i, j) = M_I(idx(ui), idx(keep[ku[idx(j)]] - nqi));
          A21(i, j) = out.A(idx(ku[idx(i)]), idx(kq[idx(j)]));
          A22(i, j) = out.A(idx(ku[idx(i)]), idx(ku[idx(j)]));
        }
        B2.row(i) = out.B.row(idx(ku[idx(i)]));
      }
      out.K = -out.M * A21;
      out.C = -out.M * A22;
      out.F = out.M * B2;
      for (std::size_t i : kq) out.coordinates.push_back(out.states[i]);
    }
  }
  return out;
}

kane::State with_value(const kane::System& s, kane::KinematicsWorkspace& ws, kane::State st,
                       const std::vector<std::size_t>& solved, const std::string& name, double value,
                       const std::string& option) {
  const model::Description& d = s.description();
  if (const int p =
          [&] {
            auto it = std::find(d.parameter_names.begin(), d.parameter_names.end(), name);
            return it == d.parameter_names.end() ? -1 : static_cast<int>(it - d.parameter_names.begin());
          }();
      p >= 0) {
    st.parameters[p] = value;
  } else if (const int q = d.coordinate_index(name); q >= 0) {
    if (contains(solved, static_cast<std::size_t>(q)))
      throw Error(option + ": coordinate '" + name + "' is solved from the holonomic constraints; vary another one");
    st.q[q] = value;
  } else if (const int u = d.speed_index(name); u >= 0) {
    if (contains(s.dependent(), static_cast<std::size_t>(u)))
      throw Error(option + ": speed '" + name + "' is dependent (it follows from the constraints); vary another one");
    st.u[u] = value;
  } else {
    std::vector<std::string> all = d.parameter_names;
    all.insert(all.end(), d.coordinate_names.begin(), d.coordinate_names.end());
    all.insert(all.end(), d.speed_names.begin(), d.speed_names.end());
    throw Error(option + ": unknown name '" + name + "'" + did_you_mean(name, all) +
                " (expected a parameter, an independent coordinate or an independent speed)");
  }
  if (!solved.empty()) kane::solve_configuration(s, ws, st, solved);
  kane::evaluate_kinematics(s, ws, st);
  if (s.num_constraints() > 0) {
    kane::partition_constraints(s, ws);
    kane::complete_dependent_speeds(s, ws, st.u);
  }
  return st;
}

namespace {
int unstable(const LinearModel& lm) {
  int n = 0;
  for (Index i = 0; i < lm.eigenvalues.size(); ++i) n += lm.eigenvalues[i].real() > 0;
  return n;
}
}  // namespace

VaryResult vary(const dynamics::Equations& eq, const Linearization& lin, const kane::State& state,
                const std::vector<std::size_t>& solved, const Selection& selection, const std::string& name,
                const std::vector<double>& values, const std::string& option) {
  const kane::System& s = eq.system();
  LinearizeWorkspace ws(eq, lin);
  kane::KinematicsWorkspace kin(s);
  VaryResult out;
  out.name = name;
  out.values = values;
  Selection fixed = selection;
  kane::State current = state;
  auto at = [&](double v) {
    current = with_value(s, kin, current, solved, name, v, option);
    return linearize(eq, lin, ws, current, solved, fixed);
  };
  for (double v : values) {
    out.models.push_back(at(v));
    if (fixed.keep.empty()) fixed.keep = out.models.back().states;
  }
  // Bisection on the count of unstable eigenvalues: ~50 halvings reach round-off of the value.
  constexpr int kBisections = 60;
  for (std::size_t i = 1; i < values.size(); ++i) {
    const int before = unstable(out.models[i - 1]), after = unstable(out.models[i]);
    if (before == after) continue;
    double lo = values[i - 1], hi = values[i];
    // Until the bracket is a few ulps of the value wide.
    for (int it = 0; it < kBisections && std::abs(hi - lo) > 4 * std::numeric_limits<double>::epsilon() *
                                                                 std::max(std::abs(lo), std::abs(hi));
         ++it) {
      const double mid = 0.5 * (lo + hi);
      (unstable(at(mid)) == before ? lo : hi) = mid;
    }
    Crossing c;
    c.value = 0.5 * (lo + hi);
    const LinearModel lm = at(c.value);
    Index nearest = 0;
    for (Index j = 1; j < lm.eigenvalues.size(); ++j)
      if (std::abs(lm.eigenvalues[j].real()) < std::abs(lm.eigenvalues[nearest].real())) nearest = j;
    c.frequency = std::abs(lm.eigenvalues[nearest].imag());
    c.unstable_before = before;
    c.unstable_after = after;
    out.crossings.push_back(c);
  }
  return out;
}

}  // namespace kanedyn::linearize
