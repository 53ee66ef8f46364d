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

// The independent states: coordinates not in `solved`, then the independent speeds.
void partition(const kane::System& s, const std::vector<std::size_t>& solved, IndependentStates& p) {
  const model::Description& d = s.description();
  p.q_ind.clear();
  for (std::size_t j = 0; j < s.nq(); ++j)
    if (!contains(solved, j)) p.q_ind.push_back(j);
  p.u_ind = s.independent();
  p.u_dep = s.dependent();
  p.z_to_y.clear();
  for (std::size_t j : p.q_ind) p.z_to_y.push_back(j);
  for (std::size_t r : p.u_ind) p.z_to_y.push_back(s.nq() + r);
  // Assigned in place, so that names longer than the short-string buffer keep their storage.
  p.names.resize(p.z_to_y.size());
  for (std::size_t k = 0; k < p.q_ind.size(); ++k) p.names[k] = d.coordinate_names[p.q_ind[k]];
  for (std::size_t k = 0; k < p.u_ind.size(); ++k) p.names[p.q_ind.size() + k] = d.speed_names[p.u_ind[k]];
}

// `to` = the names of `from` at `at`, in place.
void assign_names(std::vector<std::string>& to, const std::vector<std::string>& from,
                  const std::vector<std::size_t>& at) {
  to.resize(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) to[i] = from[at[i]];
}

std::string joined(const std::vector<std::string>& names) {
  std::string all;
  for (const auto& n : names) all += (all.empty() ? "" : ", ") + n;
  return all;
}

// Positions in z of the explicit list.
void listed_states(const IndependentStates& p, const Selection& sel, const std::string& file,
                   std::vector<std::size_t>& keep) {
  for (const auto& name : sel.keep) {
    auto it = std::find(p.names.begin(), p.names.end(), name);
    if (it == p.names.end())
      throw Error(Location{file, 0, 0}, "linearize: '" + name +
                                            "' is not an independent coordinate or speed (solved coordinates and "
                                            "dependent speeds follow the others); independent: " +
                                            joined(p.names));
    keep.push_back(static_cast<std::size_t>(it - p.names.begin()));
  }
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
}

// The automatic rule (linearize.hpp), to a fixed point.
void coupled_states(const MatrixXd& A, std::size_t nq_ind, double tol, const std::string& file, std::vector<bool>& on,
                    std::vector<std::size_t>& keep) {
  const std::size_t nz = on.size();
  std::fill(on.begin(), on.end(), true);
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

// Kept positions in z (into ws.keep): the explicit list, or the automatic rule; a kept state may
// not depend on a dropped one.
void kept_states(LinearizeWorkspace& ws, const Selection& sel, const std::string& file) {
  const MatrixXd& A = ws.A_z;
  const IndependentStates& p = ws.part;
  const double tol = kZeroCoupling * std::max(1.0, A.cwiseAbs().maxCoeff());
  const std::size_t nz = p.names.size();
  ws.keep.clear();
  if (!sel.keep.empty()) listed_states(p, sel, file, ws.keep);
  else coupled_states(A, p.q_ind.size(), tol, file, ws.on, ws.keep);
  for (std::size_t k = 0; k < nz; ++k) {
    if (contains(ws.keep, k)) continue;
    for (std::size_t i : ws.keep)
      if (std::abs(A(idx(i), idx(k))) > tol)
        throw Error(Location{file, 0, 0}, "linearize: the kept state '" + p.names[i] + "' depends on '" + p.names[k] +
                                              "', which is not kept; keep it too");
  }
}

// By decreasing real part, then decreasing imaginary part.
void sort_eigenvalues(Eigen::VectorXcd& ev, std::vector<std::complex<double>>& v) {
  v.assign(ev.data(), ev.data() + ev.size());
  std::sort(v.begin(), v.end(),
            [](auto a, auto b) { return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag(); });
  for (std::size_t i = 0; i < v.size(); ++i) ev[idx(i)] = v[i];
}

// Entry `row` of the tangent outputs along base `base`.
double tangent(const LinearizeWorkspace& ws, const Linearization& lin, std::size_t row, std::size_t base) {
  return ws.out[idx(base * lin.rows() + row)];
}

// The state's motion (u' and the multipliers), then the tangent tape at it.
void motion(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws, const kane::State& state) {
  const kane::System& s = eq.system();
  const std::size_t nu = s.nu(), m = s.num_constraints();
  ws.dyn.state.parameters = state.parameters;
  ws.y << state.q, state.u;
  dynamics::evaluate_rhs(eq, ws.dyn, state.t, ws.y.data(), ws.ydot.data());
  dynamics::constraint_multipliers(eq, ws.dyn);
  kane::assemble_mass_matrix(s, ws.dyn.kin);  // the articulated-body pass forms none
  const Index n0 = idx(s.num_tape_inputs());
  ws.inputs.head(n0) = ws.dyn.kin.inputs;
  ws.inputs.segment(n0, idx(nu)) = state.u;
  ws.inputs.segment(n0 + idx(nu), idx(nu)) = ws.ydot.tail(idx(nu));
  if (m > 0) ws.inputs.tail(idx(m)) = ws.dyn.mu;
  lin.tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.slots,
                      {ws.out.data(), static_cast<std::size_t>(ws.out.size())});
}

// J = d[q'; u']/d[q; u], Jp = d[q'; u']/d parameters: u' from the constrained equations
// differentiated, [Q -C^T; C 0] [du'; dmu] = [dR; -dG].
void jacobian(const kane::System& s, const Linearization& lin, LinearizeWorkspace& ws) {
  const std::size_t nq = s.nq(), nu = s.nu(), m = s.num_constraints();
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t r = 0; r < nu; ++r) ws.C(idx(i), idx(r)) = tangent(ws, lin, lin.V_row() + i, nq + r);
  ws.KKT.setZero();
  ws.KKT.topLeftCorner(idx(nu), idx(nu)) = ws.dyn.kin.Q;
  ws.KKT.topRightCorner(idx(nu), idx(m)) = -ws.C.transpose();
  ws.KKT.bottomLeftCorner(idx(m), idx(nu)) = ws.C;
  ws.kkt.compute(ws.KKT);
  for (std::size_t b = 0; b < lin.bases(); ++b) {
    for (std::size_t r = 0; r < nu; ++r) ws.rhs(idx(r), idx(b)) = tangent(ws, lin, lin.R_row() + r, b);
    for (std::size_t i = 0; i < m; ++i) ws.rhs(idx(nu + i), idx(b)) = -tangent(ws, lin, lin.G_row() + i, b);
  }
  ws.dmotion = ws.kkt.solve(ws.rhs);
  for (std::size_t b = 0; b < lin.bases(); ++b)
    for (std::size_t j = 0; j < nq; ++j) ws.J(idx(j), idx(b)) = tangent(ws, lin, lin.K_row() + j, b);
  ws.J.bottomRows(idx(nu)) = ws.dmotion.topRows(idx(nu));
}

// Solved coordinates from df/dq dq = 0.
void solved_coordinates(const Linearization& lin, const std::vector<std::size_t>& solved, LinearizeWorkspace& ws) {
  const IndependentStates& part = ws.part;
  const std::size_t mh = solved.size();
  ws.H_I.setZero();
  for (std::size_t i = 0; i < mh; ++i) {
    for (std::size_t l = 0; l < mh; ++l) ws.H_D(idx(i), idx(l)) = tangent(ws, lin, lin.f_row() + i, solved[l]);
    for (std::size_t k = 0; k < part.q_ind.size(); ++k)
      ws.H_I(idx(i), idx(k)) = tangent(ws, lin, lin.f_row() + i, part.q_ind[k]);
  }
  ws.h_d.compute(ws.H_D);
  if (!(ws.h_d.pivot_ratio() > kSingularPivotRatio))
    throw Error(
        "linearize: the holonomic constraints do not determine the solved coordinates at the state (their "
        "Jacobian in them is singular); linearize about another state, or solve for other coordinates");
  ws.h_d.solve_columns(ws.H_I, ws.dq_D);
  for (std::size_t l = 0; l < mh; ++l) ws.P.row(idx(solved[l])) = -ws.dq_D.row(idx(l));
}

// Dependent speeds from C du + d(C u + c)/dq dq = 0, in P and in N.
void dependent_speeds(const kane::System& s, const Linearization& lin, LinearizeWorkspace& ws) {
  const IndependentStates& part = ws.part;
  const std::size_t nq = s.nq(), nu = s.nu(), m = s.num_constraints();
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t l = 0; l < m; ++l) ws.C_D(idx(i), idx(l)) = ws.C(idx(i), idx(part.u_dep[l]));
    for (std::size_t j = 0; j < nq; ++j) ws.G(idx(i), idx(j)) = tangent(ws, lin, lin.V_row() + i, j);
  }
  ws.c_d.compute(ws.C_D);
  if (!(ws.c_d.pivot_ratio() > kSingularPivotRatio))  // the threshold of kane::partition_constraints
    throw Error("linearize: " +
                kane::diagnose_singular_constraints(ws.C, {part.u_dep, part.u_ind, {}}, s.description().speed_names));
  // C_D du_D = -(C_I du_I + G dq), over the whole tangent at once (the u_D rows of P are zero).
  ws.dc.noalias() = ws.C * ws.P.bottomRows(idx(nu));
  ws.dc.noalias() += ws.G * ws.P.topRows(idx(nq));
  ws.c_d.solve_columns(ws.dc, ws.du_D);
  for (std::size_t l = 0; l < m; ++l) ws.P.row(idx(nq + part.u_dep[l])) = -ws.du_D.row(idx(l));
  for (std::size_t k = 0; k < part.u_ind.size(); ++k) ws.C_I.col(idx(k)) = ws.C.col(idx(part.u_ind[k]));
  ws.c_d.solve_columns(ws.C_I, ws.A_dep);
  for (std::size_t l = 0; l < m; ++l) ws.N.row(idx(part.u_dep[l])) = -ws.A_dep.row(idx(l));
}

// The tangent of the constraint manifold, [q; u] = P z, and N = du/du_I at fixed q.
void tangent_space(const kane::System& s, const Linearization& lin, const std::vector<std::size_t>& solved,
                   LinearizeWorkspace& ws) {
  partition(s, solved, ws.part);
  const IndependentStates& part = ws.part;
  ws.P.setZero();
  for (std::size_t k = 0; k < part.z_to_y.size(); ++k) ws.P(idx(part.z_to_y[k]), idx(k)) = 1;
  if (!solved.empty()) solved_coordinates(lin, solved, ws);
  ws.N.setZero();
  for (std::size_t k = 0; k < part.u_ind.size(); ++k) ws.N(idx(part.u_ind[k]), idx(k)) = 1;
  if (s.num_constraints() > 0) dependent_speeds(s, lin, ws);
}

// A in z: the rows of J P of the independent states.
void state_matrix(LinearizeWorkspace& ws, std::size_t ny) {
  ws.JP.noalias() = ws.J.leftCols(idx(ny)) * ws.P;
  for (std::size_t k = 0; k < ws.part.z_to_y.size(); ++k) ws.A_z.row(idx(k)) = ws.JP.row(idx(ws.part.z_to_y[k]));
}

// A and B over the kept states and the inputs, with the names of the kept and dropped states.
void reduce(const model::Description& d, LinearizeWorkspace& ws, std::size_t ny, const Selection& selection,
            LinearModel& out) {
  const IndependentStates& part = ws.part;
  const std::vector<std::size_t>& keep = ws.keep;
  ws.input_cols.clear();
  out.inputs.resize(selection.inputs.size());
  for (std::size_t w = 0; w < selection.inputs.size(); ++w) {
    const std::string& name = selection.inputs[w];
    const auto it = std::find(d.parameter_names.begin(), d.parameter_names.end(), name);
    if (it == d.parameter_names.end())
      throw Error(Location{d.file, 0, 0},
                  "linearize: input '" + name + "' is not a parameter" + did_you_mean(name, d.parameter_names));
    ws.input_cols.push_back(ny + static_cast<std::size_t>(it - d.parameter_names.begin()));
    out.inputs[w] = name;
  }
  const Index k = idx(keep.size());
  out.A.resize(k, k);
  out.B.resize(k, idx(ws.input_cols.size()));
  for (Index i = 0; i < k; ++i) {
    for (Index j = 0; j < k; ++j) out.A(i, j) = ws.A_z(idx(keep[idx(i)]), idx(keep[idx(j)]));
    for (std::size_t w = 0; w < ws.input_cols.size(); ++w)
      out.B(i, idx(w)) = ws.J(idx(part.z_to_y[keep[idx(i)]]), idx(ws.input_cols[w]));
  }
  assign_names(out.states, part.names, keep);
  std::size_t dropped = 0;
  for (std::size_t z = 0; z < part.names.size(); ++z) dropped += !contains(keep, z);
  out.dropped.resize(dropped);
  for (std::size_t z = 0, i = 0; z < part.names.size(); ++z)
    if (!contains(keep, z)) out.dropped[i++] = part.names[z];
}

// The largest |u'| and the largest rate among the kept states (0 at a steady motion).
void steadiness(const LinearizeWorkspace& ws, std::size_t nu, LinearModel& out) {
  out.acceleration_residual = ws.ydot.tail(idx(nu)).cwiseAbs().maxCoeff();
  out.kept_rate_residual = 0;
  out.kept_rate_worst.clear();
  for (std::size_t z : ws.keep) {
    const double rate = std::abs(ws.ydot[idx(ws.part.z_to_y[z])]);
    if (rate > out.kept_rate_residual || out.kept_rate_worst.empty())
      out.kept_rate_residual = rate, out.kept_rate_worst = ws.part.names[z];
  }
}

// Whether the kept coordinates' rates are the kept speeds, one to one: the rows kq of A are
// [0 I] over (kq, ku).
bool rates_are_kept_speeds(const LinearizeWorkspace& ws, const LinearModel& out) {
  const std::vector<std::size_t>&kq = ws.kq, &ku = ws.ku;
  if (kq.empty() || kq.size() != ku.size()) return false;
  const double tol = kZeroCoupling * std::max(1.0, out.A.cwiseAbs().maxCoeff());
  bool identity = true;
  for (std::size_t i = 0; i < kq.size(); ++i)
    for (std::size_t j = 0; j < kq.size(); ++j) {
      identity = identity && std::abs(out.A(idx(kq[i]), idx(kq[j]))) <= tol &&
                 std::abs(out.A(idx(kq[i]), idx(ku[j])) - (i == j ? 1.0 : 0.0)) <= tol;
    }
  return identity;
}

// M q'' + C q' + K q = F w, M the reduced mass matrix N^T Q N, when the kept coordinates' rates
// are the kept speeds; otherwise none (M, C, K, F empty).
void second_order_form(LinearizeWorkspace& ws, std::size_t nqi, LinearModel& out) {
  const std::vector<std::size_t>& keep = ws.keep;
  ws.kq.clear();
  ws.ku.clear();
  for (std::size_t i = 0; i < keep.size(); ++i) (keep[i] < nqi ? ws.kq : ws.ku).push_back(i);
  out.second_order = rates_are_kept_speeds(ws, out);
  if (!out.second_order) {
    out.coordinates.clear();
    for (MatrixXd* x : {&out.M, &out.C, &out.K, &out.F}) x->resize(0, 0);
    return;
  }
  const std::vector<std::size_t>&kq = ws.kq, &ku = ws.ku;
  const Index n2 = idx(kq.size());
  ws.NtQ.noalias() = ws.N.transpose() * ws.dyn.kin.Q;
  ws.M_I.noalias() = ws.NtQ * ws.N;
  out.M.resize(n2, n2);
  ws.A21.resize(n2, n2);
  ws.A22.resize(n2, n2);
  ws.B2.resize(n2, out.B.cols());
  for (Index i = 0; i < n2; ++i) {
    const std::size_t ui = keep[ku[idx(i)]] - nqi;
    for (Index j = 0; j < n2; ++j) {
      out.M(i, j) = ws.M_I(idx(ui), idx(keep[ku[idx(j)]] - nqi));
      ws.A21(i, j) = out.A(idx(ku[idx(i)]), idx(kq[idx(j)]));
      ws.A22(i, j) = out.A(idx(ku[idx(i)]), idx(ku[idx(j)]));
    }
    ws.B2.row(i) = out.B.row(idx(ku[idx(i)]));
  }
  out.K.noalias() = -out.M * ws.A21;
  out.C.noalias() = -out.M * ws.A22;
  out.F.noalias() = out.M * ws.B2;
  assign_names(out.coordinates, out.states, kq);
}
}  // namespace

LinearizeWorkspace::LinearizeWorkspace(const dynamics::Equations& eq, const Linearization& lin)
    : dyn(eq),
      y(idx(eq.state_size())),
      ydot(Eigen::VectorXd::Zero(idx(eq.state_size()))),
      inputs(Eigen::VectorXd::Zero(lin.tape().num_inputs())),
      slots(lin.tape().make_slots()),
      out(Eigen::VectorXd::Zero(idx(lin.tape().num_outputs()))) {
  const kane::System& s = eq.system();
  const Index nq = idx(s.nq()), nu = idx(s.nu()), m = idx(s.num_constraints()), mh = idx(s.num_holonomic());
  const Index ny = nq + nu, nb = idx(lin.bases()), ni = idx(s.independent().size()), nz = nq - mh + ni;
  C.resize(m, nu);
  KKT.resize(nu + m, nu + m);
  kkt = Eigen::PartialPivLU<MatrixXd>(nu + m);
  rhs.resize(nu + m, nb);
  dmotion.resize(nu + m, nb);
  J.resize(ny, nb);
  P.resize(ny, nz);
  H_D.resize(mh, mh);
  H_I.resize(mh, nz);
  dq_D.resize(mh, nz);
  h_d = DenseLU(static_cast<Eigen::Index>(mh));
  N.resize(nu, ni);
  C_D.resize(m, m);
  C_I.resize(m, ni);
  G.resize(m, nq);
  c_d = DenseLU(static_cast<Eigen::Index>(m));
  dc.resize(m, nz);
  du_D.resize(m, nz);
  A_dep.resize(m, ni);
  JP.resize(ny, nz);
  A_z.resize(nz, nz);
  on.resize(static_cast<std::size_t>(nz));
  keep.reserve(static_cast<std::size_t>(nz));
  // `eigen` stays default-constructed: its first compute sizes it. Assigning a preallocated one
  // would copy its unset ComputationInfo (UndefinedBehaviorSanitizer: an invalid enum load).
  sorted.reserve(static_cast<std::size_t>(nz));
  kq.reserve(static_cast<std::size_t>(nz));
  ku.reserve(static_cast<std::size_t>(nz));
  NtQ.resize(ni, nu);
  M_I.resize(ni, ni);
}

double damping_ratio(std::complex<double> lambda) {
  const double r = std::abs(lambda);
  return r == 0 ? 0.0 : -lambda.real() / r;
}

void linearize(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws,
               const kane::State& state, const std::vector<std::size_t>& solved, const Selection& selection,
               LinearModel& out) {
  const kane::System& s = eq.system();
  const std::size_t ny = s.nq() + s.nu(), mh = s.num_holonomic();
  KANEDYN_THROW_UNLESS(solved.size() == mh, solved.size(), " solved coordinates for ", mh, " holonomic constraints");
  motion(eq, lin, ws, state);
  jacobian(s, lin, ws);
  tangent_space(s, lin, solved, ws);
  state_matrix(ws, ny);
  kept_states(ws, selection, s.description().file);
  reduce(s.description(), ws, ny, selection, out);
  ws.eigen.compute(out.A, false);
  out.eigenvalues = ws.eigen.eigenvalues();
  sort_eigenvalues(out.eigenvalues, ws.sorted);
  steadiness(ws, s.nu(), out);
  second_order_form(ws, ws.part.q_ind.size(), out);
}

LinearModel linearize(const dynamics::Equations& eq, const Linearization& lin, LinearizeWorkspace& ws,
                      const kane::State& state, const std::vector<std::size_t>& solved, const Selection& selection) {
  LinearModel out;
  linearize(eq, lin, ws, state, solved, selection, out);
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
