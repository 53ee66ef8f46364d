#include "kanedyn/sensitivity/jacobians.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/io/suggest.hpp"
#include "kanedyn/kane/constraints.hpp"

#include <algorithm>

namespace kanedyn::sensitivity {

using Eigen::Index;
namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }
using Map3 = Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>>;
using MapV3 = Eigen::Map<const Eigen::Vector3d>;
using MapM3 = Eigen::Map<const Eigen::Matrix3d>;
constexpr const char* kAxes[3] = {"x", "y", "z"};

// x = A^-1 b from A's LU, column by column: Eigen's blocked solve with a matrix right-hand side
// allocates its panels on the heap, the vector solve does not.
void solve_columns(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, const Eigen::MatrixXd& b, Eigen::MatrixXd& x) {
  for (Index j = 0; j < b.cols(); ++j) x.col(j).noalias() = lu.solve(b.col(j));
}

bool is_configuration(const Variable& v) {
  return v.kind == VariableKind::coordinate || v.kind == VariableKind::parameter;
}

// Values (at `val`) and tangents (at `tan`, null for variables that do not move the configuration)
// of the kinematic quantities, both addressed by System offsets.
struct Quantities {
  const double* val;
  const double* tan;
  const Tangents& t;
  Index nu;
  Map3 J(std::size_t at) const { return {val + at, 3, nu}; }
  Map3 dJ(std::size_t at) const { return {tan + t.kinematic(at), 3, nu}; }
  MapV3 V(std::size_t at) const { return MapV3(val + at); }
  MapV3 dV(std::size_t at) const { return MapV3(tan + t.kinematic(at)); }
  MapM3 M(std::size_t at) const { return MapM3(val + at); }
  MapM3 dM(std::size_t at) const { return MapM3(tan + t.kinematic(at)); }
  double s(std::size_t at) const { return val[at]; }
  double ds(std::size_t at) const { return tan[t.kinematic(at)]; }
};

// d/dtheta of the kinetic energy at speeds u moving by du (and the configuration by q.tan).
double kinetic_energy_tangent(const kane::System& s, const Quantities& q, const Eigen::VectorXd& u,
                              const Eigen::Ref<const Eigen::VectorXd>& du) {
  double dT = 0;
  auto translation = [&](std::size_t point, std::size_t mass) {
    const kane::PointLayout& pl = s.points()[point];
    const Eigen::Vector3d v = q.J(pl.J) * u + q.V(pl.v_t);
    Eigen::Vector3d dv = q.J(pl.J) * du;
    if (q.tan) dv += q.dJ(pl.J) * u + q.dV(pl.v_t);
    dT += q.s(mass) * v.dot(dv);
    if (q.tan) dT += 0.5 * q.ds(mass) * v.squaredNorm();
  };
  for (const auto& p : s.particles()) translation(p.point, p.mass);
  for (const auto& b : s.bodies()) {
    translation(b.point, b.mass);
    const Eigen::Vector3d w = q.J(b.Wb) * u + q.V(b.w_t);
    Eigen::Vector3d dw = q.J(b.Wb) * du;
    if (q.tan) dw += q.dJ(b.Wb) * u + q.dV(b.w_t);
    dT += w.dot(q.M(b.inertia) * dw);
    if (q.tan) dT += 0.5 * w.dot(q.dM(b.inertia) * w);
  }
  return dT;
}
}  // namespace

std::vector<Variable> all_variables(const kane::System& s, const impulse::Problem& p, const Tangents& t) {
  const model::Description& d = s.description();
  std::vector<Variable> out;
  for (std::size_t r : s.independent()) out.push_back({VariableKind::speed_before, r, 0, d.speed_names[r]});
  for (std::size_t j = 0; j < s.nq(); ++j)
    if (std::find(t.solved().begin(), t.solved().end(), j) == t.solved().end())
      out.push_back({VariableKind::coordinate, j, 0, d.coordinate_names[j]});
  for (std::size_t j = 0; j < d.parameter_names.size(); ++j)
    out.push_back({VariableKind::parameter, j, 0, d.parameter_names[j]});
  for (std::size_t c = 0; c < p.impacts().size(); ++c)
    out.push_back({VariableKind::restitution, c, 0, "restitution:" + p.impacts()[c].name});
  for (std::size_t a = 0; a < p.applied().size(); ++a) {
    const impulse::Applied& ap = p.applied()[a];
    const std::string target =
        ap.angular ? "angular_impulse:" + d.bodies[ap.index].name : "impulse:" + d.points[ap.index].name;
    for (std::size_t i = 0; i < 3; ++i) out.push_back({VariableKind::applied, a, i, target + ":" + kAxes[i]});
  }
  return out;
}

const Variable& find_variable(const std::vector<Variable>& variables, const std::string& name,
                              const std::string& context) {
  std::vector<std::string> names;
  for (const auto& v : variables) {
    if (v.name == name) return v;
    names.push_back(v.name);
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw Error(context + ": unknown variable '" + name + "'" + io::did_you_mean(name, names) +
              " (expected one of: " + list + ")");
}

SensitivityWorkspace::SensitivityWorkspace(const kane::System& s, const impulse::Problem& p, const Tangents& t,
                                           std::size_t max_variables)
    : impulse(s, p), slots(t.tape().make_slots()) {
  std::size_t activated_holonomic = 0;
  for (const auto& row : p.activated()) {
    KANEDYN_THROW_UNLESS(row.stride == p.num_activated(), "tangents need the compiled problem's layout");
    if (row.f) ++activated_holonomic;
  }
  KANEDYN_THROW_UNLESS(t.holonomic(0) - t.problem(0) + activated_holonomic == p.tape().num_outputs(),
                       "tangents do not match the problem's layout");
  const Index nu = idx(s.nu()), m = idx(p.after().dependent.size()), k = idx(p.impacts().size());
  const Index nv = idx(max_variables), ncol = nv + nu, mh = idx(s.num_holonomic()), nb = idx(t.num_bases());
  D = Eigen::MatrixXd::Zero(idx(t.rows()), nb);
  chain = Eigen::MatrixXd::Zero(nb, nv);
  dK = Eigen::MatrixXd::Zero(idx(t.rows()), nv);
  F_s = Eigen::MatrixXd::Zero(mh, mh);
  F_rhs = Eigen::MatrixXd::Zero(mh, nv);
  F_lu = Eigen::PartialPivLU<Eigen::MatrixXd>(mh);
  du1 = Eigen::MatrixXd::Zero(nu, nv);
  a = Eigen::MatrixXd::Zero(nu, ncol);
  b = Eigen::MatrixXd::Zero(m, ncol);
  cc = Eigen::MatrixXd::Zero(k, ncol);
  y = Eigen::MatrixXd::Zero(nu, ncol);
  w = Eigen::MatrixXd::Zero(nu, ncol);
  Sw = Eigen::MatrixXd::Zero(k, ncol);
  dC = Eigen::MatrixXd::Zero(m, nu);
  dc = Eigen::VectorXd::Zero(m);
  mu = Eigen::VectorXd::Zero(m);
  r = Eigen::VectorXd::Zero(nu);
  rD = Eigen::VectorXd::Zero(m);
  v = Eigen::VectorXd::Zero(nu);
  tmp_m0 = Eigen::VectorXd::Zero(idx(s.num_constraints()));
  tmp_m0_sol = tmp_m0;
  F_sol = Eigen::MatrixXd::Zero(mh, nv);
  b_sol = Eigen::MatrixXd::Zero(m, ncol);
  z = Eigen::MatrixXd::Zero(nu, ncol);
  dlambda = Eigen::MatrixXd::Zero(k, ncol);
  dG = Eigen::MatrixXd::Zero(nu, k);
  q_saved = Eigen::VectorXd::Zero(idx(s.nq()));
  from.reserve(max_variables);
}

void jacobians(const kane::System& s, SensitivityWorkspace& ws, const kane::State& st, const impulse::Problem& p,
               const Tangents& t, std::span<const Variable> vars, Jacobians& out) {
  impulse::solve(s, ws.impulse, st, p, out.result);
  impulse::ImpulseWorkspace& iw = ws.impulse;
  kane::KinematicsWorkspace& kw = iw.kin;
  const bool minimal = p.method() == impulse::Method::minimal;
  const Index nu = idx(s.nu()), nq = idx(s.nq()), m0 = idx(s.num_constraints()), ma = idx(p.num_activated());
  const Index m = m0 + ma, k = idx(p.impacts().size()), nv = idx(vars.size()), ncol = nv + nu;
  const Index mh = idx(s.num_holonomic()), rows = idx(t.rows()), nb = idx(t.num_bases());
  const Eigen::VectorXd& u1 = out.result.u_before;
  const Eigen::VectorXd& u2 = out.result.u_after;
  const Eigen::VectorXd& lambda = iw.lambda;
  const auto& dep = p.after().dependent;
  const auto& ind = p.after().independent;

  // Partial derivatives at the configuration, then the chain rule through the solved coordinates.
  t.tape().evaluate({kw.inputs.data(), static_cast<std::size_t>(kw.inputs.size())}, ws.slots,
                    {ws.D.data(), static_cast<std::size_t>(ws.D.size())});
  ws.chain.resize(nb, nv);
  ws.chain.setZero();
  ws.F_rhs.resize(mh, nv);
  ws.F_rhs.setZero();
  for (Index j = 0; j < nv; ++j) {
    const Variable& var = vars[static_cast<std::size_t>(j)];
    if (!is_configuration(var)) continue;
    const Index base = var.kind == VariableKind::coordinate ? idx(var.index) : nq + idx(var.index);
    ws.chain(base, j) = 1.0;
    for (Index i = 0; i < mh; ++i) ws.F_rhs(i, j) = ws.D(idx(t.holonomic(static_cast<std::size_t>(i))), base);
  }
  if (mh > 0) {
    for (Index i = 0; i < mh; ++i)
      for (Index l = 0; l < mh; ++l)
        ws.F_s(i, l) =
            ws.D(idx(t.holonomic(static_cast<std::size_t>(i))), idx(t.solved()[static_cast<std::size_t>(l)]));
    ws.F_lu.compute(ws.F_s);
    // dq_s/dtheta = -F_s^-1 df/dtheta (solves go into separate buffers: Eigen's in-place
    // permutation allocates)
    ws.F_sol.resize(mh, nv);
    solve_columns(ws.F_lu, ws.F_rhs, ws.F_sol);
    for (Index l = 0; l < mh; ++l) ws.chain.row(idx(t.solved()[static_cast<std::size_t>(l)])) -= ws.F_sol.row(l);
  }
  ws.dK.resize(rows, nv);
  ws.dK.noalias() = ws.D * ws.chain;

  // Multipliers of the constraints after the instant: C_D^T mu = [Q (u2 - u1) - I - G lambda]_D.
  ws.v = u2 - u1;
  ws.r.noalias() = kw.Q * ws.v;
  ws.r -= iw.I_applied;
  ws.r.noalias() -= iw.G * lambda;
  for (std::size_t i = 0; i < dep.size(); ++i) ws.rD[idx(i)] = ws.r[idx(dep[i])];
  if (m > 0) {
    // (P^T L U)^T mu = rD by hand: Eigen's lu.transpose() copies the factorization.
    const auto& lu = iw.partition.lu;
    lu.matrixLU().triangularView<Eigen::Upper>().transpose().solveInPlace(ws.rD);
    lu.matrixLU().triangularView<Eigen::UnitLower>().transpose().solveInPlace(ws.rD);
    ws.mu.noalias() = lu.permutationP().transpose() * ws.rD;
  }

  // The constraints in force before the instant fix the dependent speeds before.
  if (m0 > 0) kane::partition_constraints(s, kw);
  const auto& dep0 = s.dependent();
  const auto& ind0 = s.independent();

  ws.du1.resize(nu, nv);
  ws.a.resize(nu, ncol);
  ws.b.resize(m, ncol);
  ws.cc.resize(k, ncol);
  ws.v = u1 - u2;
  for (Index j = 0; j < nv; ++j) {
    const Variable& var = vars[static_cast<std::size_t>(j)];
    const bool config = is_configuration(var);
    const Quantities q{kw.kin.data(), config ? ws.dK.col(j).data() : nullptr, t, nu};
    auto du1 = ws.du1.col(j);
    du1.setZero();
    if (var.kind == VariableKind::speed_before) {
      du1[idx(var.index)] = 1.0;
      const Index kk = idx(std::find(ind0.begin(), ind0.end(), var.index) - ind0.begin());
      for (std::size_t i = 0; i < dep0.size(); ++i) du1[idx(dep0[i])] = kw.constraints.A(idx(i), kk);
    } else if (config && m0 > 0) {
      // C (u1 + du1) + c stays zero with the independent speeds before held: C_D du_D = -(dC u1 + dc).
      Eigen::Map<const Eigen::MatrixXd> dC0(q.tan + t.kinematic(s.C_offset()), m0, nu);
      Eigen::Map<const Eigen::VectorXd> dc0(q.tan + t.kinematic(s.c_offset()), m0);
      ws.tmp_m0.noalias() = dC0 * u1;
      ws.tmp_m0 += dc0;
      ws.tmp_m0_sol.noalias() = kw.constraints.lu.solve(ws.tmp_m0);
      for (std::size_t i = 0; i < dep0.size(); ++i) du1[idx(dep0[i])] = -ws.tmp_m0_sol[idx(i)];
    }

    auto a = ws.a.col(j);
    a.noalias() = kw.Q * du1;
    if (config) {
      // dQ (u1 - u2)
      auto add_mass = [&](std::size_t point, std::size_t mass) {
        const std::size_t at = s.points()[point].J;
        const Eigen::Vector3d Jv = q.J(at) * ws.v, dJv = q.dJ(at) * ws.v;
        a.noalias() += (q.ds(mass) * q.J(at).transpose()) * Jv;
        a.noalias() += (q.s(mass) * q.dJ(at).transpose()) * Jv;
        a.noalias() += (q.s(mass) * q.J(at).transpose()) * dJv;
      };
      for (const auto& pa : s.particles()) add_mass(pa.point, pa.mass);
      for (const auto& bo : s.bodies()) {
        add_mass(bo.point, bo.mass);
        const Eigen::Vector3d Wv = q.J(bo.Wb) * ws.v, dWv = q.dJ(bo.Wb) * ws.v;
        a.noalias() += q.dJ(bo.Wb).transpose() * (q.M(bo.inertia) * Wv);
        a.noalias() += q.J(bo.Wb).transpose() * (q.dM(bo.inertia) * Wv + q.M(bo.inertia) * dWv);
      }
      // dI of the applied impulses
      for (const impulse::Applied& ap : p.applied()) {
        const Eigen::Vector3d P = MapV3(iw.out.data() + ap.value);
        const Eigen::Vector3d dP = MapV3(q.tan + t.problem(ap.value));
        if (ap.angular) {
          const kane::BodyLayout& bo = s.bodies()[ap.index];
          a.noalias() += q.dJ(bo.Wb).transpose() * (q.M(bo.R_NB).transpose() * P);
          a.noalias() += q.J(bo.Wb).transpose() * (q.dM(bo.R_NB).transpose() * P + q.M(bo.R_NB).transpose() * dP);
        } else {
          const std::size_t at = s.points()[ap.index].J;
          a.noalias() += q.dJ(at).transpose() * P;
          a.noalias() += q.J(at).transpose() * dP;
        }
      }
      // dG lambda
      for (Index c = 0; c < k; ++c) {
        const impulse::ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
        const Eigen::Vector3d n = MapV3(iw.out.data() + im.normal), dn = MapV3(q.tan + t.problem(im.normal));
        const std::size_t Ja = s.points()[im.point_a].J, Jb = s.points()[im.point_b].J;
        auto g = ws.dG.col(c);
        // G = (J_A - J_B)^T n: A receives +lambda n.
        g.noalias() = q.dJ(Ja).transpose() * n;
        g.noalias() -= q.dJ(Jb).transpose() * n;
        g.noalias() += q.J(Ja).transpose() * dn;
        g.noalias() -= q.J(Jb).transpose() * dn;
      }
      if (k > 0) a.noalias() += ws.dG * lambda;
      // dC^T mu, and the constraint rows: C du2 = -(dC u2 + dc)
      ws.dC.topRows(m0) = Eigen::Map<const Eigen::MatrixXd>(q.tan + t.kinematic(s.C_offset()), m0, nu);
      ws.dc.head(m0) = Eigen::Map<const Eigen::VectorXd>(q.tan + t.kinematic(s.c_offset()), m0);
      if (ma > 0) {
        // The compiled problem lays its activated rows out column-major (compile_problem.hpp).
        ws.dC.bottomRows(ma) = Eigen::Map<const Eigen::MatrixXd>(q.tan + t.problem(p.activated()[0].C), ma, nu);
        ws.dc.tail(ma) = Eigen::Map<const Eigen::VectorXd>(q.tan + t.problem(p.activated()[0].c), ma);
      }
      a.noalias() += ws.dC.transpose() * ws.mu;
      ws.b.col(j).noalias() = ws.dC * u2;
      ws.b.col(j) += ws.dc;
      ws.b.col(j) *= -1.0;
    } else {
      ws.b.col(j).setZero();
    }
    if (var.kind == VariableKind::applied) {
      const impulse::Applied& ap = p.applied()[var.index];
      const Index i = idx(var.component);
      if (ap.angular) {
        const kane::BodyLayout& bo = s.bodies()[ap.index];
        a.noalias() += q.J(bo.Wb).transpose() * q.M(bo.R_NB).row(i).transpose();
      } else {
        a += q.J(s.points()[ap.index].J).row(i).transpose();
      }
    }
    // Restitution rows: Rr du2 = cc.
    for (Index c = 0; c < k; ++c) {
      const impulse::ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
      const double e = im.restitution;
      double val = -e * iw.Rr.row(c).dot(du1);
      if (config) {
        const Eigen::Vector3d n = MapV3(iw.out.data() + im.normal), dn = MapV3(q.tan + t.problem(im.normal));
        const kane::PointLayout &A = s.points()[im.point_a], &B = s.points()[im.point_b];
        const double dr0 = dn.dot(q.V(A.v_t) - q.V(B.v_t)) + n.dot(q.dV(A.v_t) - q.dV(B.v_t));
        // Rr = G^T, so dRr = dG^T on both sides of Rr u2 + r0 = -e (Rr u1 + r0).
        val += -(1 + e) * dr0 - e * ws.dG.col(c).dot(u1) - ws.dG.col(c).dot(u2);
      }
      if (var.kind == VariableKind::restitution && idx(var.index) == c) val -= iw.Rr.row(c).dot(u1) + iw.r0[c];
      ws.cc(c, j) = val;
    }
  }
  // Columns nv.. : unit generalized impulses.
  ws.a.rightCols(nu).setIdentity();
  ws.b.rightCols(nu).setZero();
  ws.cc.rightCols(nu).setZero();

  // The linear system with K, through the impulse solve's factorizations.
  const Eigen::MatrixXd& A = iw.partition.A;
  ws.y.resize(iw.T.rows(), ncol);
  ws.w.resize(nu, ncol);
  ws.b_sol.resize(m, ncol);
  if (m > 0) solve_columns(iw.partition.lu, ws.b, ws.b_sol);  // C_D^-1 b
  if (minimal) {
    ws.w.setZero();  // the particular solution du_p
    for (std::size_t i = 0; i < dep.size(); ++i) ws.w.row(idx(dep[i])) = ws.b_sol.row(idx(i));
    ws.a.noalias() -= kw.Q * ws.w;
    ws.y.noalias() = iw.Nmat.transpose() * ws.a;
    ws.z.resize(ws.y.rows(), ncol);
    solve_columns(iw.T_lu, ws.y, ws.z);
    ws.w.noalias() += iw.Nmat * ws.z;
  } else {
    for (std::size_t i = 0; i < dep.size(); ++i) ws.y.row(idx(i)) = ws.b_sol.row(idx(i));
    for (std::size_t kk = 0; kk < ind.size(); ++kk) {
      auto row = ws.y.row(m + idx(kk));
      row = ws.a.row(idx(ind[kk]));
      for (std::size_t i = 0; i < dep.size(); ++i) row += A(idx(i), idx(kk)) * ws.a.row(idx(dep[i]));
    }
    solve_columns(iw.T_lu, ws.y, ws.w);
  }
  out.d_impulses.resize(k, nv);
  out.d_impulses_d_generalized_impulse.resize(k, nu);
  if (k > 0) {
    ws.Sw.resize(k, ncol);
    ws.Sw = ws.cc;
    ws.Sw.noalias() -= iw.Rr * ws.w;
    ws.dlambda.resize(k, ncol);
    solve_columns(iw.S_lu, ws.Sw, ws.dlambda);
    if (minimal) {
      ws.y.noalias() = iw.TinvH * ws.dlambda;
      ws.w.noalias() += iw.Nmat * ws.y;
    } else {
      ws.w.noalias() += iw.TinvH * ws.dlambda;
    }
    out.d_impulses = ws.dlambda.leftCols(nv);
    out.d_impulses_d_generalized_impulse = ws.dlambda.rightCols(nu);
  }
  out.d_speeds_after = ws.w.leftCols(nv);
  out.d_speeds_d_generalized_impulse = ws.w.rightCols(nu);

  out.d_kinetic_energy_before.resize(nv);
  out.d_kinetic_energy_after.resize(nv);
  for (Index j = 0; j < nv; ++j) {
    const Quantities q{kw.kin.data(),
                       is_configuration(vars[static_cast<std::size_t>(j)]) ? ws.dK.col(j).data() : nullptr, t, nu};
    out.d_kinetic_energy_before[j] = kinetic_energy_tangent(s, q, u1, ws.du1.col(j));
    out.d_kinetic_energy_after[j] = kinetic_energy_tangent(s, q, u2, ws.w.col(j));
  }
}

}  // namespace kanedyn::sensitivity
