#include "kanedyn/impulse/solve.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/kane/mass_matrix.hpp"
#include "kanedyn/linalg.hpp"
#include "kanedyn/model/description.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

namespace kanedyn::impulse {

using Eigen::Index;
namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }

// Where the model file gives the impact or the activated constraint `name`, for messages: the
// impulse: section, else an event's activate: (a problem assembled from a run's catalog). Empty
// when neither names it.
Location where_in_file(const model::Description& d, const std::string& name) {
  auto in_set = [&](const model::ConstraintSet& set) -> const Location* {
    for (const auto* list : {&set.holonomic, &set.nonholonomic})
      for (const model::Constraint& c : *list)
        if (c.name == name) return c.statement ? &c.statement->where : &c.expr.where;
    return nullptr;
  };
  if (d.impulse) {
    for (const model::ImpactSpec& im : d.impulse->impacts)
      if (im.name == name) return im.where;
    if (const Location* at = in_set(d.impulse->activate)) return *at;
  }
  if (d.simulate)
    for (const model::Event& e : d.simulate->events)
      if (const Location* at = in_set(e.activate)) return *at;
  return {};
}
}  // namespace

ImpulseWorkspace::ImpulseWorkspace(const kane::System& s, const Problem& p) : kin(s), slots(p.tape().make_slots()) {
  const Index nu = idx(s.nu()), m = idx(p.after().dependent.size()), k = idx(p.impacts().size());
  const Index pdof = nu - m;
  out = Eigen::VectorXd::Zero(idx(p.tape().num_outputs()));
  // The constant outputs, once (evaluate_configuration writes the varying ones).
  p.tape().evaluate({kin.inputs.data(), static_cast<std::size_t>(kin.inputs.size())}, slots,
                    {out.data(), static_cast<std::size_t>(out.size())});
  C_all = Eigen::MatrixXd::Zero(m, nu);
  c_all = Eigen::VectorXd::Zero(m);
  partition.resize(m, nu);
  G = Eigen::MatrixXd::Zero(nu, k);
  Rr = Eigen::MatrixXd::Zero(k, nu);
  r0 = Eigen::VectorXd::Zero(k);
  I_applied = Eigen::VectorXd::Zero(nu);
  const Index n_sys = p.method() == Method::minimal ? pdof : nu;
  T = Eigen::MatrixXd::Zero(n_sys, n_sys);
  E0 = Eigen::VectorXd::Zero(n_sys);
  QuI = Eigen::VectorXd::Zero(nu);
  H = Eigen::MatrixXd::Zero(n_sys, k);
  const bool spd = p.method() == Method::minimal || m == 0;
  if (spd && use_cholesky(n_sys)) T_llt = DenseCholesky(n_sys);
  else T_lu = DenseLU(n_sys);
  TinvH = Eigen::MatrixXd::Zero(n_sys, k);
  S = Eigen::MatrixXd::Zero(k, k);
  TinvE = Eigen::VectorXd::Zero(n_sys);
  s_rhs = Eigen::VectorXd::Zero(k);
  lambda = Eigen::VectorXd::Zero(k);
  S_lu = DenseLU(k);
  Nmat = Eigen::MatrixXd::Zero(nu, pdof);
  b0 = Eigen::VectorXd::Zero(nu);
  Jt = Eigen::MatrixXd::Zero(3, pdof);
  x = Eigen::VectorXd::Zero(n_sys);
  momentum_residual = Eigen::VectorXd::Zero(nu);
  r_dep = Eigen::VectorXd::Zero(m);
  mu = Eigen::VectorXd::Zero(m);
  checked_parameters =
      Eigen::VectorXd::Constant(idx(s.default_parameters().size()), std::numeric_limits<double>::quiet_NaN());
}

namespace {

// Stage 1: everything that depends on the configuration only.
void evaluate_configuration(const kane::System& s, ImpulseWorkspace& ws, const kane::State& st, const Problem& p) {
  kane::evaluate_kinematics(s, ws.kin, st);
  kane::assemble_mass_matrix(s, ws.kin);
  p.tape().evaluate_varying({ws.kin.inputs.data(), static_cast<std::size_t>(ws.kin.inputs.size())}, ws.slots,
                            {ws.out.data(), static_cast<std::size_t>(ws.out.size())});
  const Index m0 = idx(s.num_constraints()), nu = idx(s.nu());
  ws.C_all.topRows(m0) = kane::C(s, ws.kin);
  ws.c_all.head(m0) = kane::c(s, ws.kin);
  for (std::size_t i = 0; i < p.activated().size(); ++i) {
    const ActivatedRow& row = p.activated()[i];
    for (Index r = 0; r < nu; ++r)
      ws.C_all(m0 + idx(i), r) = ws.out[idx(row.C + static_cast<std::size_t>(r) * row.stride)];
    ws.c_all[m0 + idx(i)] = ws.out[idx(row.c)];
  }
  try {
    kane::partition_constraints(ws.C_all, ws.c_all, p.after(), s.description().speed_names, ws.partition);
  } catch (const Error& e) {
    // The state's own constraints were partitioned when it was prepared: the activated ones
    // make the rows after the instant singular. Located at the first of them.
    if (p.activated().empty()) throw;
    throw Error(where_in_file(s.description(), p.activated().front().name),
                e.message() + " (the constraints after the instant, with those activated)");
  }

  // Generalized impulses: per unit impact magnitude (G) and of the applied impulses.
  ws.I_applied.setZero();
  for (const Applied& a : p.applied()) {
    Eigen::Map<const Eigen::Vector3d> P(ws.out.data() + a.value);
    if (a.angular) {
      // w_r . H with w_r in N: body partials are in body components, so rotate H into B.
      const kane::BodyLayout& b = s.bodies()[a.index];
      Eigen::Map<const Eigen::Matrix3d> R_NB(ws.kin.kin.data() + b.R_NB);
      Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.kin.data() + b.Wb, 3, nu);
      ws.I_applied.noalias() += Wb.transpose() * (R_NB.transpose() * P);
    } else {
      ws.I_applied.noalias() += kane::J(s, ws.kin, a.index).transpose() * P;
    }
  }
  for (std::size_t c = 0; c < p.impacts().size(); ++c) {
    const ImpactPair& im = p.impacts()[c];
    // n points from B towards A: A receives +lambda n, B receives -lambda n. Scalar loops over
    // each point's speed support: Eigen's products of these thin dynamic maps cost more in size
    // logic than in arithmetic on a small mechanism.
    const double* n = ws.out.data() + im.normal;
    const double* kin = ws.kin.kin.data();
    double* Gc = ws.G.col(idx(c)).data();
    for (Index r = 0; r < ws.G.rows(); ++r) Gc[r] = 0.0;
    auto add = [&](std::size_t point, double sign) {
      const kane::PointLayout& pl = s.points()[point];
      for (std::size_t r = pl.first_speed; r < pl.last_speed; ++r) {
        const double* Jr = kin + pl.J + 3 * r;
        Gc[r] += sign * (Jr[0] * n[0] + Jr[1] * n[1] + Jr[2] * n[2]);
      }
      const double* vt = kin + pl.v_t;
      return sign * (vt[0] * n[0] + vt[1] * n[1] + vt[2] * n[2]);
    };
    // Separation speed of A from B along n (negative while approaching): Rr u + r0.
    ws.r0[idx(c)] = add(im.point_a, 1.0) + add(im.point_b, -1.0);
    for (Index r = 0; r < ws.G.rows(); ++r) ws.Rr(idx(c), r) = Gc[r];
  }
}

// What only this stage sees, checked before the solve for every caller (the CLI, Python single
// calls and batches, jacobians, sweeps, optimizations, a run's jumps): the activated holonomic rows
// hold at q, each impact law's coefficients are admissible at the parameters, the masses and
// inertias are physical (again only when the parameters changed: they depend on nothing else), and
// quaternions written with coordinates are unit.
void check_inputs(const kane::System& s, ImpulseWorkspace& ws, const kane::State& st, const Problem& p) {
  for (const ActivatedRow& row : p.activated()) {
    if (!row.f) continue;
    const double f = ws.out[idx(*row.f)];
    if (!(std::abs(f) <= kActivatedResidual)) {
      std::ostringstream os;
      os << "activated holonomic constraint '" << row.name << "' does not hold at the state (residual " << f
         << "); a constraint can only activate where it is satisfied";
      throw Error(where_in_file(s.description(), row.name), os.str());
    }
  }
  for (const ImpactPair& im : p.impacts()) {
    const double e = ws.out[idx(im.law.restitution)];
    if (const std::string problem = restitution_problem(im.law, e); !problem.empty()) {
      std::ostringstream os;
      os << "impact '" << im.name << "'" << problem << ", got " << e << " at the state's parameter values";
      throw Error(where_in_file(s.description(), im.name), os.str());
    }
  }
  if (!(ws.checked_parameters.size() == st.parameters.size() && ws.checked_parameters == st.parameters)) {
    kane::require_physical_masses(s, ws.kin);
    ws.checked_parameters = st.parameters;
  }
  kane::require_unit_quaternions(s, st);
  kane::require_regular_kinematics(s, ws.kin, st);
}

// Nonminimal: T = [A1; A2 Q] in (dependent rows, then independent rows) order, columns in the
// user's speed order; E0 = [B; A2 (Q u1 + I_applied)]; H = [0; A2 G].
void build_nonminimal(const kane::System& s, ImpulseWorkspace& ws, const kane::State& st, const Problem& p) {
  // Scalar loops: on a small mechanism Eigen's row expressions over dynamic, column-major
  // matrices cost several times their arithmetic. Q is symmetric, so its rows are read as
  // (contiguous) columns.
  const auto& dep = p.after().dependent;
  const auto& ind = p.after().independent;
  const Index m = idx(dep.size()), nu = idx(s.nu()), k = ws.H.cols();
  const auto& A = ws.partition.A;
  const auto& Q = ws.kin.Q;
  for (Index r = 0; r < nu; ++r) {
    double e = ws.I_applied[r];
    for (Index c = 0; c < nu; ++c) e += Q(c, r) * st.u[c];
    ws.QuI[r] = e;  // Q u1 + I_applied
  }
  for (Index i = 0; i < m; ++i) {
    for (Index c = 0; c < nu; ++c) ws.T(i, c) = 0.0;
    for (std::size_t j = 0; j < ind.size(); ++j) ws.T(i, idx(ind[j])) = 0.0 - A(i, idx(j));  // no -0 in reports
    ws.T(i, idx(dep[i])) = 1.0;
    ws.E0[i] = ws.partition.B[i];
    for (Index c = 0; c < k; ++c) ws.H(i, c) = 0.0;
  }
  for (std::size_t j = 0; j < ind.size(); ++j) {
    const Index row = m + idx(j), r = idx(ind[j]);
    // Row j of A2 = [I A^T]: e_j + sum_i A(i, j) e_dep(i).
    for (Index c = 0; c < nu; ++c) ws.T(row, c) = Q(c, r);
    double e = ws.QuI[r];
    for (Index c = 0; c < k; ++c) ws.H(row, c) = ws.G(r, c);
    for (Index i = 0; i < m; ++i) {
      const double a = A(i, idx(j));
      if (a == 0.0) continue;
      const Index d = idx(dep[i]);
      for (Index c = 0; c < nu; ++c) ws.T(row, c) += a * Q(c, d);
      e += a * ws.QuI[d];
      for (Index c = 0; c < k; ++c) ws.H(row, c) += a * ws.G(d, c);
    }
    ws.E0[row] = e;
  }
}

// Minimal: Q~ = sum m v~^T v~ from the nonholonomic partial velocities, P~(t1) + I~ on the right.
void build_minimal(const kane::System& s, ImpulseWorkspace& ws, const kane::State& st, const Problem& p) {
  const auto& dep = p.after().dependent;
  const auto& ind = p.after().independent;
  const Index nu = idx(s.nu());
  ws.Nmat.setZero();
  ws.b0.setZero();
  for (std::size_t k = 0; k < ind.size(); ++k) ws.Nmat(idx(ind[k]), idx(k)) = 1.0;
  for (std::size_t i = 0; i < dep.size(); ++i) {
    ws.Nmat.row(idx(dep[i])) = ws.partition.A.row(idx(i));
    ws.b0[idx(dep[i])] = ws.partition.B[idx(i)];
  }
  ws.T.setZero();
  ws.E0.setZero();
  auto add_mass = [&](const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& Jp, const Eigen::Vector3d& vt,
                      double m) {
    ws.Jt.noalias() = Jp * ws.Nmat;  // v~_r, r = 1..p
    ws.T.noalias() += m * ws.Jt.transpose() * ws.Jt;
    // Right-hand side: P~(t1) less the part of P~(t2) fixed by B and the explicit-time terms.
    const Eigen::Vector3d v1 = Jp * st.u + vt;
    const Eigen::Vector3d v2_fixed = Jp * ws.b0 + vt;
    ws.E0.noalias() += m * ws.Jt.transpose() * (v1 - v2_fixed);
  };
  for (const auto& part : s.particles())
    add_mass(kane::J(s, ws.kin, part.point), kane::v_t(s, ws.kin, part.point), ws.kin.kin[idx(part.mass)]);
  for (const auto& b : s.bodies()) {
    add_mass(kane::J(s, ws.kin, b.point), kane::v_t(s, ws.kin, b.point), ws.kin.kin[idx(b.mass)]);
    Eigen::Map<const Eigen::Matrix3d> I(ws.kin.kin.data() + b.inertia);
    Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.kin.data() + b.Wb, 3, nu);
    Eigen::Map<const Eigen::Vector3d> wt(ws.kin.kin.data() + b.w_t);
    ws.Jt.noalias() = Wb * ws.Nmat;             // w~_r in body components
    for (Index j = 0; j < ws.Jt.cols(); ++j) {  // Jt^T I Jt without a heap temporary for I Jt
      const Eigen::Vector3d Iw = I * ws.Jt.col(j);
      for (Index i = 0; i < ws.Jt.cols(); ++i) ws.T(i, j) += ws.Jt.col(i).dot(Iw);
    }
    const Eigen::Vector3d w1 = Wb * st.u + wt;
    const Eigen::Vector3d w2_fixed = Wb * ws.b0 + wt;
    ws.E0.noalias() += ws.Jt.transpose() * (I * (w1 - w2_fixed));
  }
  // I~ = N^T I, per unit lambda: N^T G.
  ws.E0.noalias() += ws.Nmat.transpose() * ws.I_applied;
  ws.H.noalias() = ws.Nmat.transpose() * ws.G;
}

std::string mass_diagnosis(const kane::System& s, const ImpulseWorkspace& ws, const Problem& p) {
  // T is singular when the mass matrix is singular on the admissible motions: some combination of
  // independent speeds moves no mass.
  const auto& ind = p.after().independent;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(idx(s.nu()), idx(ind.size()));
  for (std::size_t k = 0; k < ind.size(); ++k) N(idx(ind[k]), idx(k)) = 1.0;
  for (std::size_t i = 0; i < p.after().dependent.size(); ++i)
    N.row(idx(p.after().dependent[i])) = ws.partition.A.row(idx(i));
  const std::string overflow = kane::first_nonfinite_entry(s, ws.kin.Q);
  if (!overflow.empty())
    return "T is not finite: the mass matrix has " + overflow +
           " at the state (an expression of a position or rotation overflows or divides by zero there)";
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(N.transpose() * ws.kin.Q * N);
  std::ostringstream os;
  os << "T is singular: the mass matrix vanishes along an admissible motion";
  if (eig.info() == Eigen::Success && eig.eigenvalues().size() > 0) {
    const Eigen::VectorXd v = N * eig.eigenvectors().col(0);
    const auto& names = s.description().speed_names;
    os << " (speeds ";
    bool first = true;
    for (Index r = 0; r < v.size(); ++r)
      if (std::abs(v[r]) > 1e-6 * v.cwiseAbs().maxCoeff()) os << (first ? "" : ", ") << names[r], first = false;
    os << " move no mass); give every coordinate a particle or body that it moves, or constrain it";
  }
  return os.str();
}

[[noreturn]] void fail_not_finite(const std::string& name, double value) {
  std::ostringstream os;
  os << "the result is not finite: " << name << " = " << value
     << "; values this large overflow the solve: use smaller ones, or other units";
  throw Error(os.str());
}

// A state or parameter so large that the solve overflows gives an error naming the first value
// that is not finite, never inf or NaN in a result.
void require_finite(const kane::System& s, const Problem& p, const Result& r) {
  const auto& d = s.description();
  for (Index i = 0; i < r.u_after.size(); ++i)
    if (!std::isfinite(r.u_after[i]))
      fail_not_finite("speed " + d.speed_names[static_cast<std::size_t>(i)] + " after", r.u_after[i]);
  for (Index i = 0; i < r.impulses.size(); ++i)
    if (!std::isfinite(r.impulses[i]))
      fail_not_finite("impulse of " + p.impacts()[static_cast<std::size_t>(i)].name, r.impulses[i]);
  for (Index i = 0; i < r.constraint_impulses.size(); ++i)
    if (!std::isfinite(r.constraint_impulses[i]))
      fail_not_finite("constraint impulse " + p.after().row_names[s.num_constraints() + static_cast<std::size_t>(i)],
                      r.constraint_impulses[i]);
  if (!std::isfinite(r.kinetic_energy_before)) fail_not_finite("kinetic energy before", r.kinetic_energy_before);
  if (!std::isfinite(r.kinetic_energy_after)) fail_not_finite("kinetic energy after", r.kinetic_energy_after);
}

}  // namespace

void solve_T_columns(const ImpulseWorkspace& ws, const Eigen::Ref<const Eigen::MatrixXd>& b,
                     Eigen::Ref<Eigen::MatrixXd> x) {
  if (ws.T_llt.size() > 0) ws.T_llt.solve_columns(b, x);
  else ws.T_lu.solve_columns(b, x);
}

void solve(const kane::System& s, ImpulseWorkspace& ws, const kane::State& st, const Problem& p, Result& res) {
  evaluate_configuration(s, ws, st, p);
  check_inputs(s, ws, st, p);
  const bool minimal = p.method() == Method::minimal;
  if (minimal) build_minimal(s, ws, st, p);
  else build_nonminimal(s, ws, st, p);

  const bool cholesky = ws.T_llt.size() > 0;
  if (cholesky) ws.T_llt.compute(ws.T);
  else ws.T_lu.compute(ws.T);
  const double T_pivot_ratio = cholesky ? ws.T_llt.pivot_ratio() : ws.T_lu.pivot_ratio();
  if (!(T_pivot_ratio > kSingularPivotRatio)) throw Error(mass_diagnosis(s, ws, p));

  // Impact magnitudes: restitution rows on u(t2) = T^-1 (E0 + H lambda) [+ mapped through N].
  const Index k = idx(p.impacts().size());
  if (cholesky) ws.T_llt.solve(ws.E0, ws.TinvE);
  else ws.T_lu.solve(ws.E0, ws.TinvE);
  if (k > 0) {
    solve_T_columns(ws, ws.H, ws.TinvH);
    for (Index c = 0; c < k; ++c) {
      const ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
      const double e = ws.out[idx(im.law.restitution)];
      const double before = ws.Rr.row(c).dot(st.u) + ws.r0[c];
      const double after = closing_speed(im.law, e, before);
      if (minimal) {
        // Scalar loops: (Rr N) and N x would be heap temporaries on every solve.
        double rhs = after - ws.r0[c];
        for (Index r = 0; r < ws.Rr.cols(); ++r) rhs -= ws.Rr(c, r) * (ws.Nmat.row(r).dot(ws.TinvE) + ws.b0[r]);
        ws.s_rhs[c] = rhs;
        for (Index j = 0; j < k; ++j) {
          double v = 0;
          for (Index r = 0; r < ws.Rr.cols(); ++r) v += ws.Rr(c, r) * ws.Nmat.row(r).dot(ws.TinvH.col(j));
          ws.S(c, j) = v;
        }
      } else {
        double rhs = after - ws.r0[c];
        for (Index r = 0; r < ws.Rr.cols(); ++r) rhs -= ws.Rr(c, r) * ws.TinvE[r];
        ws.s_rhs[c] = rhs;
        for (Index j = 0; j < k; ++j) {
          double v = 0;
          for (Index r = 0; r < ws.Rr.cols(); ++r) v += ws.Rr(c, r) * ws.TinvH(r, j);
          ws.S(c, j) = v;
        }
      }
    }
    ws.S_lu.compute(ws.S);
    if (!(ws.S_lu.pivot_ratio() > kSingularPivotRatio)) {
      std::ostringstream os;
      os << "the impacts are redundant: their normal relative speeds are not independent at this configuration (";
      for (Index c = 0; c < k; ++c) {
        const std::string& name = p.impacts()[static_cast<std::size_t>(c)].name;
        const Location at = where_in_file(s.description(), name);
        os << (c ? ", " : "") << name << (c > 0 && at.line > 0 ? " at " + at.str() : "");
      }
      os << "); an impact between points that cannot move relative to each other along the normal has no solution";
      throw Error(where_in_file(s.description(), p.impacts().front().name), os.str());
    }
    ws.S_lu.solve(ws.s_rhs, ws.lambda);
    for (Index r = 0; r < ws.x.size(); ++r) {
      double v = ws.TinvE[r];
      for (Index j = 0; j < k; ++j) v += ws.TinvH(r, j) * ws.lambda[j];
      ws.x[r] = v;
    }
  } else {
    ws.x = ws.TinvE;
  }

  res.method = p.method();
  res.u_before = st.u;
  if (minimal) {
    res.u_after = ws.b0;
    res.u_after.noalias() += ws.Nmat * ws.x;
  } else {
    res.u_after = ws.x;
  }
  res.impulses = ws.lambda;
  res.restitution.resize(k);
  res.n_N.resize(3, k);
  for (Index c = 0; c < k; ++c) {
    const ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
    res.restitution[c] = ws.out[idx(im.law.restitution)];
    res.n_N.col(c) = ws.out.segment<3>(idx(im.normal));
  }
  res.T = ws.T;
  res.E = ws.E0;
  for (Index r = 0; r < res.E.size(); ++r)
    for (Index j = 0; j < k; ++j) res.E[r] += ws.H(r, j) * ws.lambda[j];

  // Constraint impulses of the activated rows: Q du - I_applied - G lambda = C_all^T mu; the rows
  // of the dependent speeds determine mu through C_D^T.
  const Index ma = idx(p.num_activated());
  res.constraint_impulses.resize(ma);
  if (ma > 0) {
    // Two products, not Q * (u_after - u_before): the difference would be a heap temporary.
    ws.momentum_residual.noalias() = ws.kin.Q * res.u_after;
    ws.momentum_residual.noalias() -= ws.kin.Q * res.u_before;
    ws.momentum_residual -= ws.I_applied;
    ws.momentum_residual.noalias() -= ws.G * ws.lambda;
    for (std::size_t i = 0; i < p.after().dependent.size(); ++i)
      ws.r_dep[idx(i)] = ws.momentum_residual[idx(p.after().dependent[i])];
    ws.partition.lu.solve_transpose(ws.r_dep, ws.mu);  // C_D^T mu = r_D
    res.constraint_impulses = ws.mu.tail(ma);
  }

  res.kinetic_energy_before = kane::kinetic_energy_with_mass_matrix(s, ws.kin, res.u_before);
  res.kinetic_energy_after = kane::kinetic_energy_with_mass_matrix(s, ws.kin, res.u_after);
  require_finite(s, p, res);
  // Row by row: (C u + c) as an expression would evaluate the product into a heap temporary.
  // `terms` is the largest sum |C_ij u_j| + |c_i| of a row: the size of what cancels to zero, the
  // scale that round-off in the residual is relative to.
  res.constraint_residual = 0.0;
  double terms = 0.0;
  for (Index i = 0; i < ws.C_all.rows(); ++i) {
    res.constraint_residual =
        std::max(res.constraint_residual, std::abs(ws.C_all.row(i).dot(res.u_after) + ws.c_all[i]));
    double row = std::abs(ws.c_all[i]);
    for (Index j = 0; j < ws.C_all.cols(); ++j) row += std::abs(ws.C_all(i, j) * res.u_after[j]);
    terms = std::max(terms, row);
  }

  res.warnings.clear();
  for (Index c = 0; c < k; ++c)
    if (ws.lambda[c] < 0) {
      std::ostringstream os;
      os << "impact '" << p.impacts()[static_cast<std::size_t>(c)].name << "' has a negative impulse (" << ws.lambda[c]
         << "): the contact would pull; the points were separating, or another impact carries the load";
      res.warnings.push_back(os.str());
    }
  // Near a singular configuration (a slider crank at dead centre, cond(T) 8.75e9) the solve
  // still passes the singularity test but keeps few digits. A pivot ratio below 1e-8 means a
  // condition number of 1e8 or more: round-off of 1e-16 grows past 1e-8, so the 7 to 8 digits
  // the reports print are no longer all correct. A residual above 1e-9 of its terms (a sound
  // solve leaves about 1e-15) says the same of the constraints after the instant.
  constexpr double kIllConditionedPivotRatio = 1e-8;
  constexpr double kResidualTolerance = 1e-9;
  if (T_pivot_ratio < kIllConditionedPivotRatio || res.constraint_residual > kResidualTolerance * terms) {
    std::ostringstream os;
    os << std::setprecision(3) << (minimal ? "Q~" : "T") << " is nearly singular (pivot ratio " << T_pivot_ratio
       << ", constraint residual after the instant " << res.constraint_residual
       << "): the results may have few correct digits; the configuration is close to one where the constraints or "
          "the mass matrix lose rank (a dead centre, a locked gimbal)";
    res.warnings.push_back(os.str());
  }
  const double scale = std::max(1.0, std::abs(res.kinetic_energy_before));
  // Only an impact is suspect: a constraint that does work (c != 0: a moving belt, a driven
  // turntable) or an applied impulse may add energy.
  const bool workless = ws.c_all.size() == 0 || ws.c_all.cwiseAbs().maxCoeff() == 0;
  if (res.kinetic_energy_after - res.kinetic_energy_before > 1e-9 * scale && p.applied().empty() && k > 0 && workless) {
    std::ostringstream os;
    os << "the impulse gains kinetic energy (" << res.kinetic_energy_before << " -> " << res.kinetic_energy_after
       << "): a restitution or impact geometry that creates energy is not physical";
    res.warnings.push_back(os.str());
  }
}

}  // namespace kanedyn::impulse
