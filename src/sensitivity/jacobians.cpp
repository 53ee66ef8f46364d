#include "kanedyn/sensitivity/jacobians.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/suggest.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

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
  throw Error(context + ": unknown variable '" + name + "'" + did_you_mean(name, names) + " (expected one of: " + list +
              ")");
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
  const Index m0 = idx(s.num_constraints());
  partials = Eigen::MatrixXd::Zero(idx(t.rows()), nb);
  solved_partials = Eigen::MatrixXd::Zero(mh, mh);
  solved_partials_lu = Eigen::PartialPivLU<Eigen::MatrixXd>(mh);
  holonomic_partials = Eigen::MatrixXd::Zero(mh, nv);
  solved_coordinate_rates = Eigen::MatrixXd::Zero(mh, nv);
  base_derivatives = Eigen::MatrixXd::Zero(nb, nv);
  total_derivatives = Eigen::MatrixXd::Zero(idx(t.rows()), nv);
  speed_change = Eigen::VectorXd::Zero(nu);
  momentum_residual = Eigen::VectorXd::Zero(nu);
  dependent_residual = Eigen::VectorXd::Zero(m);
  multipliers = Eigen::VectorXd::Zero(m);
  speeds_before = Eigen::MatrixXd::Zero(nu, nv);
  constraint_drift_before = Eigen::VectorXd::Zero(m0);
  dependent_speed_drift = Eigen::VectorXd::Zero(m0);
  impact_jacobian_tangent = Eigen::MatrixXd::Zero(nu, k);
  constraint_jacobian_tangent = Eigen::MatrixXd::Zero(m, nu);
  constraint_bias_tangent = Eigen::VectorXd::Zero(m);
  speed_drop = Eigen::VectorXd::Zero(nu);
  momentum_rhs = Eigen::MatrixXd::Zero(nu, ncol);
  constraint_rhs = Eigen::MatrixXd::Zero(m, ncol);
  restitution_rhs = Eigen::MatrixXd::Zero(k, ncol);
  constraint_rhs_solved = Eigen::MatrixXd::Zero(m, ncol);
  reduced_rhs = Eigen::MatrixXd::Zero(nu, ncol);
  reduced_speeds = Eigen::MatrixXd::Zero(nu, ncol);
  speeds_after = Eigen::MatrixXd::Zero(nu, ncol);
  restitution_residual = Eigen::MatrixXd::Zero(k, ncol);
  impulses = Eigen::MatrixXd::Zero(k, ncol);
  reduced_correction = Eigen::MatrixXd::Zero(nu, ncol);
  q_saved = Eigen::VectorXd::Zero(idx(s.nq()));
  from.reserve(max_variables);
}

namespace {

// nv variables; ncol = nv + nu columns (the variables, then a unit generalized impulse per speed);
// m = m0 + ma constraints after the instant; k impacts; mh holonomic constraints; tangent rows x nb bases.
struct Sizes {
  Index nu, nq, m0, ma, m, k, nv, ncol, mh, rows, nb;
};

Sizes sizes_of(const kane::System& s, const impulse::Problem& p, const Tangents& t, std::size_t num_variables) {
  const Index m0 = idx(s.num_constraints()), ma = idx(p.num_activated()), nu = idx(s.nu()), nv = idx(num_variables);
  return {.nu = nu,
          .nq = idx(s.nq()),
          .m0 = m0,
          .ma = ma,
          .m = m0 + ma,
          .k = idx(p.impacts().size()),
          .nv = nv,
          .ncol = nv + nu,
          .mh = idx(s.num_holonomic()),
          .rows = idx(t.rows()),
          .nb = idx(t.num_bases())};
}

// The values and, for a variable that moves the configuration, the tangents along column j.
Quantities quantities_along(const kane::KinematicsWorkspace& kw, const SensitivityWorkspace& ws, const Tangents& t,
                            std::span<const Variable> vars, Index j, Index nu) {
  return {kw.kin.data(),
          is_configuration(vars[static_cast<std::size_t>(j)]) ? ws.total_derivatives.col(j).data() : nullptr, t, nu};
}

// The solved coordinates follow the holonomic constraints f = 0: dq_s/dtheta = -F_s^-1 df/dtheta.
void chain_through_solved_coordinates(const Tangents& t, const Sizes& z, SensitivityWorkspace& ws) {
  const Index mh = z.mh;
  for (Index i = 0; i < mh; ++i)
    for (Index l = 0; l < mh; ++l)
      ws.solved_partials(i, l) =
          ws.partials(idx(t.holonomic(static_cast<std::size_t>(i))), idx(t.solved()[static_cast<std::size_t>(l)]));
  ws.solved_partials_lu.compute(ws.solved_partials);
  // Solves go into separate buffers: Eigen's in-place permutation allocates.
  ws.solved_coordinate_rates.resize(mh, z.nv);
  solve_columns(ws.solved_partials_lu, ws.holonomic_partials, ws.solved_coordinate_rates);
  for (Index l = 0; l < mh; ++l)
    ws.base_derivatives.row(idx(t.solved()[static_cast<std::size_t>(l)])) -= ws.solved_coordinate_rates.row(l);
}

// Partial derivatives at the configuration, then the chain rule through the solved coordinates:
// the total derivative of every tangent row along every variable.
void evaluate_tangents(const kane::KinematicsWorkspace& kw, const Tangents& t, std::span<const Variable> vars,
                       const Sizes& z, SensitivityWorkspace& ws) {
  t.tape().evaluate({kw.inputs.data(), static_cast<std::size_t>(kw.inputs.size())}, ws.slots,
                    {ws.partials.data(), static_cast<std::size_t>(ws.partials.size())});
  ws.base_derivatives.resize(z.nb, z.nv);
  ws.base_derivatives.setZero();
  ws.holonomic_partials.resize(z.mh, z.nv);
  ws.holonomic_partials.setZero();
  for (Index j = 0; j < z.nv; ++j) {
    const Variable& var = vars[static_cast<std::size_t>(j)];
    if (!is_configuration(var)) continue;
    const Index base = var.kind == VariableKind::coordinate ? idx(var.index) : z.nq + idx(var.index);
    ws.base_derivatives(base, j) = 1.0;
    for (Index i = 0; i < z.mh; ++i)
      ws.holonomic_partials(i, j) = ws.partials(idx(t.holonomic(static_cast<std::size_t>(i))), base);
  }
  if (z.mh > 0) chain_through_solved_coordinates(t, z, ws);
  ws.total_derivatives.resize(z.rows, z.nv);
  ws.total_derivatives.noalias() = ws.partials * ws.base_derivatives;
}

// Multipliers of the constraints after the instant: C_D^T mu = [Q (u2 - u1) - I - G lambda]_D.
void constraint_multipliers(const impulse::Problem& p, const impulse::ImpulseWorkspace& iw, const Eigen::VectorXd& u1,
                            const Eigen::VectorXd& u2, const Sizes& z, SensitivityWorkspace& ws) {
  const auto& dep = p.after().dependent;
  ws.speed_change = u2 - u1;
  ws.momentum_residual.noalias() = iw.kin.Q * ws.speed_change;
  ws.momentum_residual -= iw.I_applied;
  ws.momentum_residual.noalias() -= iw.G * iw.lambda;
  for (std::size_t i = 0; i < dep.size(); ++i) ws.dependent_residual[idx(i)] = ws.momentum_residual[idx(dep[i])];
  if (z.m > 0) {
    iw.partition.lu.solve_transpose(ws.dependent_residual, ws.multipliers);
  }
}

// The constraints in force before the instant fix the dependent speeds before: a speed variable
// moves its own speed and the dependent ones through u_D = A u_I + B; a configuration variable,
// with the independent speeds held, moves the dependent ones by C_D du_D = -(dC u1 + dc).
void speeds_before_derivatives(const kane::System& s, kane::KinematicsWorkspace& kw, const Tangents& t,
                               std::span<const Variable> vars, const Eigen::VectorXd& u1, const Sizes& z,
                               SensitivityWorkspace& ws) {
  if (z.m0 > 0) kane::partition_constraints(s, kw);
  const auto& dep0 = s.dependent();
  const auto& ind0 = s.independent();
  ws.speeds_before.resize(z.nu, z.nv);
  for (Index j = 0; j < z.nv; ++j) {
    const Variable& var = vars[static_cast<std::size_t>(j)];
    auto du1 = ws.speeds_before.col(j);
    du1.setZero();
    if (var.kind == VariableKind::speed_before) {
      du1[idx(var.index)] = 1.0;
      const Index kk = idx(std::find(ind0.begin(), ind0.end(), var.index) - ind0.begin());
      for (std::size_t i = 0; i < dep0.size(); ++i) du1[idx(dep0[i])] = kw.constraints.A(idx(i), kk);
    } else if (is_configuration(var) && z.m0 > 0) {
      const double* tan = ws.total_derivatives.col(j).data();
      Eigen::Map<const Eigen::MatrixXd> dC0(tan + t.kinematic(s.C_offset()), z.m0, z.nu);
      Eigen::Map<const Eigen::VectorXd> dc0(tan + t.kinematic(s.c_offset()), z.m0);
      ws.constraint_drift_before.noalias() = dC0 * u1;
      ws.constraint_drift_before += dc0;
      kw.constraints.lu.solve(ws.constraint_drift_before, ws.dependent_speed_drift);
      for (std::size_t i = 0; i < dep0.size(); ++i) du1[idx(dep0[i])] = -ws.dependent_speed_drift[idx(i)];
    }
  }
}

// dG, dC and dc of the constraints after the instant along one configuration variable.
void configuration_tangents(const kane::System& s, const impulse::Problem& p, const impulse::ImpulseWorkspace& iw,
                            const Tangents& t, const Quantities& q, const Sizes& z, SensitivityWorkspace& ws) {
  for (Index c = 0; c < z.k; ++c) {
    const impulse::ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
    const Eigen::Vector3d n = MapV3(iw.out.data() + im.normal), dn = MapV3(q.tan + t.problem(im.normal));
    const std::size_t Ja = s.points()[im.point_a].J, Jb = s.points()[im.point_b].J;
    auto g = ws.impact_jacobian_tangent.col(c);
    // G = (J_A - J_B)^T n: A receives +lambda n.
    g.noalias() = q.dJ(Ja).transpose() * n;
    g.noalias() -= q.dJ(Jb).transpose() * n;
    g.noalias() += q.J(Ja).transpose() * dn;
    g.noalias() -= q.J(Jb).transpose() * dn;
  }
  const Index m0 = z.m0, ma = z.ma;
  ws.constraint_jacobian_tangent.topRows(m0) =
      Eigen::Map<const Eigen::MatrixXd>(q.tan + t.kinematic(s.C_offset()), m0, z.nu);
  ws.constraint_bias_tangent.head(m0) = Eigen::Map<const Eigen::VectorXd>(q.tan + t.kinematic(s.c_offset()), m0);
  if (ma > 0) {
    // The compiled problem lays its activated rows out column-major (compile_problem.hpp).
    ws.constraint_jacobian_tangent.bottomRows(ma) =
        Eigen::Map<const Eigen::MatrixXd>(q.tan + t.problem(p.activated()[0].C), ma, z.nu);
    ws.constraint_bias_tangent.tail(ma) = Eigen::Map<const Eigen::VectorXd>(q.tan + t.problem(p.activated()[0].c), ma);
  }
}

// a += dQ (u1 - u2), with dQ from the tangents of the partial velocities, masses and inertias.
void add_mass_matrix_tangent(const kane::System& s, const Quantities& q, const Eigen::VectorXd& speed_drop,
                             Eigen::Ref<Eigen::VectorXd> a) {
  auto add_mass = [&](std::size_t point, std::size_t mass) {
    const std::size_t at = s.points()[point].J;
    const Eigen::Vector3d Jv = q.J(at) * speed_drop, dJv = q.dJ(at) * speed_drop;
    a.noalias() += (q.ds(mass) * q.J(at).transpose()) * Jv;
    a.noalias() += (q.s(mass) * q.dJ(at).transpose()) * Jv;
    a.noalias() += (q.s(mass) * q.J(at).transpose()) * dJv;
  };
  for (const auto& pa : s.particles()) add_mass(pa.point, pa.mass);
  for (const auto& bo : s.bodies()) {
    add_mass(bo.point, bo.mass);
    const Eigen::Vector3d Wv = q.J(bo.Wb) * speed_drop, dWv = q.dJ(bo.Wb) * speed_drop;
    a.noalias() += q.dJ(bo.Wb).transpose() * (q.M(bo.inertia) * Wv);
    a.noalias() += q.J(bo.Wb).transpose() * (q.dM(bo.inertia) * Wv + q.M(bo.inertia) * dWv);
  }
}

// a += dI: the applied impulses' generalized impulse moves with the configuration.
void add_applied_impulse_tangent(const kane::System& s, const impulse::Problem& p, const impulse::ImpulseWorkspace& iw,
                                 const Tangents& t, const Quantities& q, Eigen::Ref<Eigen::VectorXd> a) {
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
}

// a += d I / d (one N component of an applied impulse).
void add_unit_applied_impulse(const kane::System& s, const impulse::Problem& p, const Quantities& q,
                              const Variable& var, Eigen::Ref<Eigen::VectorXd> a) {
  const impulse::Applied& ap = p.applied()[var.index];
  const Index i = idx(var.component);
  if (ap.angular) {
    const kane::BodyLayout& bo = s.bodies()[ap.index];
    a.noalias() += q.J(bo.Wb).transpose() * q.M(bo.R_NB).row(i).transpose();
  } else {
    a += q.J(s.points()[ap.index].J).row(i).transpose();
  }
}

// Impulse-momentum rows: Q du2 - G dlambda - C^T dmu = Q du1 + dQ (u1 - u2) + dI + dG lambda + dC^T mu.
void momentum_rhs(const kane::System& s, const impulse::Problem& p, const impulse::ImpulseWorkspace& iw,
                  const Tangents& t, const Quantities& q, const Variable& var, Index j, const Sizes& z,
                  SensitivityWorkspace& ws) {
  auto a = ws.momentum_rhs.col(j);
  a.noalias() = iw.kin.Q * ws.speeds_before.col(j);
  if (q.tan) {
    add_mass_matrix_tangent(s, q, ws.speed_drop, a);
    add_applied_impulse_tangent(s, p, iw, t, q, a);
    if (z.k > 0) a.noalias() += ws.impact_jacobian_tangent * iw.lambda;
    a.noalias() += ws.constraint_jacobian_tangent.transpose() * ws.multipliers;
  }
  if (var.kind == VariableKind::applied) add_unit_applied_impulse(s, p, q, var, a);
}

// Constraint rows after the instant: C du2 = -(dC u2 + dc).
void constraint_rhs(const Quantities& q, const Eigen::VectorXd& u2, Index j, SensitivityWorkspace& ws) {
  auto b = ws.constraint_rhs.col(j);
  if (q.tan) {
    b.noalias() = ws.constraint_jacobian_tangent * u2;
    b += ws.constraint_bias_tangent;
    b *= -1.0;
  } else {
    b.setZero();
  }
}

// Closing rows: Rr du2 = cc, from Rr u2 + r0 = v(b, e) (the law's closing speed, Newton's -e b)
// with b = Rr u1 + r0 the speed before and Rr = G^T (so dRr = dG^T); e is a problem output, so a
// parameter's column carries dv/de de/dx and restitution:NAME's carries dv/de.
void restitution_rhs(const kane::System& s, const impulse::Problem& p, const impulse::ImpulseWorkspace& iw,
                     const Tangents& t, const Quantities& q, const Variable& var, const Eigen::VectorXd& u1,
                     const Eigen::VectorXd& u2, Index j, const Sizes& z, SensitivityWorkspace& ws) {
  const auto du1 = ws.speeds_before.col(j);
  for (Index c = 0; c < z.k; ++c) {
    const impulse::ImpactPair& im = p.impacts()[static_cast<std::size_t>(c)];
    const double e = iw.out[idx(im.law.restitution)];
    const double before = iw.Rr.row(c).dot(u1) + iw.r0[c];
    const double dv_db = impulse::closing_speed_d_before(im.law, e);
    const double dv_de = impulse::closing_speed_d_restitution(im.law, before);
    double val = dv_db * iw.Rr.row(c).dot(du1);
    if (q.tan) {
      const Eigen::Vector3d n = MapV3(iw.out.data() + im.normal), dn = MapV3(q.tan + t.problem(im.normal));
      const kane::PointLayout &A = s.points()[im.point_a], &B = s.points()[im.point_b];
      const double dr0 = dn.dot(q.V(A.v_t) - q.V(B.v_t)) + n.dot(q.dV(A.v_t) - q.dV(B.v_t));
      const auto dg = ws.impact_jacobian_tangent.col(c);
      val += (dv_db - 1) * dr0 + dv_db * dg.dot(u1) - dg.dot(u2);
      val += dv_de * q.tan[t.problem(im.law.restitution)];
    }
    if (var.kind == VariableKind::restitution && idx(var.index) == c) val += dv_de;
    ws.restitution_rhs(c, j) = val;
  }
}

// d rhs - dK [u2; mu; lambda] along each variable: columns 0..nv-1 of the three blocks.
void right_hand_sides(const kane::System& s, const impulse::Problem& p, const impulse::ImpulseWorkspace& iw,
                      const Tangents& t, std::span<const Variable> vars, const Eigen::VectorXd& u1,
                      const Eigen::VectorXd& u2, const Sizes& z, SensitivityWorkspace& ws) {
  ws.momentum_rhs.resize(z.nu, z.ncol);
  ws.constraint_rhs.resize(z.m, z.ncol);
  ws.restitution_rhs.resize(z.k, z.ncol);
  ws.speed_drop = u1 - u2;
  for (Index j = 0; j < z.nv; ++j) {
    const Variable& var = vars[static_cast<std::size_t>(j)];
    const Quantities q = quantities_along(iw.kin, ws, t, vars, j, z.nu);
    if (q.tan) configuration_tangents(s, p, iw, t, q, z, ws);
    momentum_rhs(s, p, iw, t, q, var, j, z, ws);
    constraint_rhs(q, u2, j, ws);
    restitution_rhs(s, p, iw, t, q, var, u1, u2, j, z, ws);
  }
}

// Columns nv.. : a unit generalized impulse along each speed enters the momentum rows only, so
// the same solve gives d u2 / d I and d lambda / d I.
void generalized_impulse_rhs(const Sizes& z, SensitivityWorkspace& ws) {
  ws.momentum_rhs.rightCols(z.nu).setIdentity();
  ws.constraint_rhs.rightCols(z.nu).setZero();
  ws.restitution_rhs.rightCols(z.nu).setZero();
}

// d u2 with the impact impulses held: the momentum and constraint rows of K solved through the
// impulse solve's LU of C_D and of T (minimal: T~ on the null space N, after the particular solution).
void solve_reduced_system(const impulse::Problem& p, const impulse::ImpulseWorkspace& iw, bool minimal, const Sizes& z,
                          SensitivityWorkspace& ws) {
  const auto& dep = p.after().dependent;
  const auto& ind = p.after().independent;
  ws.reduced_rhs.resize(iw.T.rows(), z.ncol);
  ws.speeds_after.resize(z.nu, z.ncol);
  ws.constraint_rhs_solved.resize(z.m, z.ncol);
  if (z.m > 0) iw.partition.lu.solve_columns(ws.constraint_rhs, ws.constraint_rhs_solved);
  if (minimal) {
    auto& du2 = ws.speeds_after;
    du2.setZero();  // the particular solution du_p
    for (std::size_t i = 0; i < dep.size(); ++i) du2.row(idx(dep[i])) = ws.constraint_rhs_solved.row(idx(i));
    ws.momentum_rhs.noalias() -= iw.kin.Q * du2;
    ws.reduced_rhs.noalias() = iw.Nmat.transpose() * ws.momentum_rhs;
    ws.reduced_speeds.resize(ws.reduced_rhs.rows(), z.ncol);
    impulse::solve_T_columns(iw, ws.reduced_rhs, ws.reduced_speeds);
    du2.noalias() += iw.Nmat * ws.reduced_speeds;
  } else {
    const Eigen::MatrixXd& A = iw.partition.A;
    for (std::size_t i = 0; i < dep.size(); ++i) ws.reduced_rhs.row(idx(i)) = ws.constraint_rhs_solved.row(idx(i));
    for (std::size_t kk = 0; kk < ind.size(); ++kk) {
      auto row = ws.reduced_rhs.row(z.m + idx(kk));
      row = ws.momentum_rhs.row(idx(ind[kk]));
      for (std::size_t i = 0; i < dep.size(); ++i) row += A(idx(i), idx(kk)) * ws.momentum_rhs.row(idx(dep[i]));
    }
    impulse::solve_T_columns(iw, ws.reduced_rhs, ws.speeds_after);
  }
}

// The restitution rows close the system: S dlambda = cc - Rr du2 (S the impulse solve's Schur
// complement), then du2 += T^-1 H dlambda.
void restitution_correction(const impulse::ImpulseWorkspace& iw, bool minimal, const Sizes& z,
                            SensitivityWorkspace& ws) {
  ws.restitution_residual.resize(z.k, z.ncol);
  ws.restitution_residual = ws.restitution_rhs;
  ws.restitution_residual.noalias() -= iw.Rr * ws.speeds_after;
  ws.impulses.resize(z.k, z.ncol);
  iw.S_lu.solve_columns(ws.restitution_residual, ws.impulses);
  if (minimal) {
    ws.reduced_correction.noalias() = iw.TinvH * ws.impulses;
    ws.speeds_after.noalias() += iw.Nmat * ws.reduced_correction;
  } else {
    ws.speeds_after.noalias() += iw.TinvH * ws.impulses;
  }
}

// The solution's columns: along the variables, then along the unit generalized impulses.
void store_derivatives(const SensitivityWorkspace& ws, const Sizes& z, Jacobians& out) {
  out.d_impulses.resize(z.k, z.nv);
  out.d_impulses_d_generalized_impulse.resize(z.k, z.nu);
  if (z.k > 0) {
    out.d_impulses = ws.impulses.leftCols(z.nv);
    out.d_impulses_d_generalized_impulse = ws.impulses.rightCols(z.nu);
  }
  out.d_speeds_after = ws.speeds_after.leftCols(z.nv);
  out.d_speeds_d_generalized_impulse = ws.speeds_after.rightCols(z.nu);
}

// dT/dtheta before and after the instant, the configuration moving with configuration variables.
void kinetic_energy_derivatives(const kane::System& s, const kane::KinematicsWorkspace& kw, const Tangents& t,
                                std::span<const Variable> vars, const Eigen::VectorXd& u1, const Eigen::VectorXd& u2,
                                const Sizes& z, const SensitivityWorkspace& ws, Jacobians& out) {
  out.d_kinetic_energy_before.resize(z.nv);
  out.d_kinetic_energy_after.resize(z.nv);
  for (Index j = 0; j < z.nv; ++j) {
    const Quantities q = quantities_along(kw, ws, t, vars, j, z.nu);
    out.d_kinetic_energy_before[j] = kinetic_energy_tangent(s, q, u1, ws.speeds_before.col(j));
    out.d_kinetic_energy_after[j] = kinetic_energy_tangent(s, q, u2, ws.speeds_after.col(j));
  }
}

// A derivative that overflows is an error naming it (d u1 / d q2), as the solve's results are.
void require_finite_derivatives(const kane::System& s, const impulse::Problem& p, std::span<const Variable> vars,
                                const Jacobians& J) {
  auto check = [&](const Eigen::MatrixXd& values, auto&& row_name) {
    for (Index i = 0; i < values.rows(); ++i)
      for (Index j = 0; j < values.cols() && j < idx(vars.size()); ++j)
        if (!std::isfinite(values(i, j))) {
          std::ostringstream os;
          os << "the result is not finite: derivative d " << row_name(static_cast<std::size_t>(i)) << " / d "
             << vars[static_cast<std::size_t>(j)].name << " = " << values(i, j)
             << "; values this large overflow the solve: use smaller ones, or other units";
          throw Error(os.str());
        }
  };
  check(J.d_speeds_after, [&](std::size_t i) { return s.description().speed_names[i]; });
  check(J.d_impulses, [&](std::size_t i) { return p.impacts()[i].name; });
}

}  // namespace

void jacobians(const kane::System& s, SensitivityWorkspace& ws, const kane::State& st, const impulse::Problem& p,
               const Tangents& t, std::span<const Variable> vars, Jacobians& out) {
  impulse::solve(s, ws.impulse, st, p, out.result);
  impulse::ImpulseWorkspace& iw = ws.impulse;
  const bool minimal = p.method() == impulse::Method::minimal;
  const Sizes z = sizes_of(s, p, t, vars.size());
  const Eigen::VectorXd& u1 = out.result.u_before;
  const Eigen::VectorXd& u2 = out.result.u_after;

  evaluate_tangents(iw.kin, t, vars, z, ws);
  constraint_multipliers(p, iw, u1, u2, z, ws);
  speeds_before_derivatives(s, iw.kin, t, vars, u1, z, ws);
  right_hand_sides(s, p, iw, t, vars, u1, u2, z, ws);
  generalized_impulse_rhs(z, ws);
  solve_reduced_system(p, iw, minimal, z, ws);
  if (z.k > 0) restitution_correction(iw, minimal, z, ws);
  store_derivatives(ws, z, out);
  kinetic_energy_derivatives(s, iw.kin, t, vars, u1, u2, z, ws, out);
  require_finite_derivatives(s, p, vars, out);
}

}  // namespace kanedyn::sensitivity
