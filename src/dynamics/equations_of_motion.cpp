#include "kanedyn/dynamics/equations_of_motion.hpp"

#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/kane/mass_matrix.hpp"
#include "kanedyn/model/description.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <sstream>

namespace kanedyn::dynamics {

using Eigen::Index;
namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }
// C_D counts as singular when its LU pivots span more than this ratio: far below any usable choice
// of dependent speeds, far above round-off of an exact dependence.
constexpr double kSingularPivotRatio = 1e-13;
// The articulated-body pass's pivots (min D / max D) come in another order than the
// factorization's: near a singularity the factorization decides, so both routes give one verdict.
constexpr double kArticulatedPivotRatio = 1e-8;

// [A1; A2 Q] is singular when the mass matrix vanishes along a motion the constraints in force
// allow: name the speeds of that motion (the null vector of N^T Q N, N = [I; A] on the independent
// speeds) and the state.
std::string singular_mass_matrix(const Equations& eq, const DynamicsWorkspace& ws, double t) {
  const kane::System& s = eq.system();
  const auto& ind = ws.partition.independent;
  const auto& dep = ws.partition.dependent;
  Eigen::MatrixXd N = Eigen::MatrixXd::Zero(idx(s.nu()), idx(ind.size()));
  for (std::size_t k = 0; k < ind.size(); ++k) N(idx(ind[k]), idx(k)) = 1.0;
  for (std::size_t i = 0; i < dep.size(); ++i) N.row(idx(dep[i])) = ws.constraints.A.row(idx(i));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(N.transpose() * ws.kin.Q * N);
  const model::Description& d = s.description();
  std::ostringstream os;
  const std::string overflow = kane::first_nonfinite_entry(s, ws.kin.Q);
  if (!overflow.empty()) {
    os << "at t = " << t << " the mass matrix is not finite (" << overflow << ") at the state";
    for (std::size_t j = 0; j < s.nq(); ++j) os << " " << d.coordinate_names[j] << " = " << ws.state.q[idx(j)];
    os << ": an expression of a position or rotation overflows or divides by zero there";
    return os.str();
  }
  os << "at t = " << t << " the mass matrix is singular";
  if (eig.info() == Eigen::Success && eig.eigenvalues().size() > 0) {
    const Eigen::VectorXd v = N * eig.eigenvectors().col(0);
    os << ": speeds";
    for (Index r = 0; r < v.size(); ++r)
      if (std::abs(v[r]) > 1e-6 * v.cwiseAbs().maxCoeff()) os << " " << d.speed_names[static_cast<std::size_t>(r)];
    os << " move no mass";
  }
  os << " (state";
  for (std::size_t j = 0; j < s.nq(); ++j) os << " " << d.coordinate_names[j] << " = " << ws.state.q[idx(j)];
  os << "); no motion follows from it: give every coordinate a particle or body it moves with nonzero mass and "
        "length (a zero parameter?), or constrain it";
  return os.str();
}
}  // namespace

DynamicsWorkspace::DynamicsWorkspace(const Equations& eq)
    : kin(eq.system()),
      state(kane::make_state(eq.system())),
      inputs(Eigen::VectorXd::Zero(idx(eq.num_inputs()))),
      slots(eq.tape().make_slots()),
      out(Eigen::VectorXd::Zero(idx(eq.tape().num_outputs()))),
      event_slots(eq.event_tape().make_slots()),
      event_out(Eigen::VectorXd::Zero(idx(eq.event_tape().num_outputs()))),
      energy_slots(eq.energy_tape().make_slots()),
      energy_out(Eigen::VectorXd::Zero(idx(eq.energy_tape().num_outputs()))),
      recursion(eq.system()),
      articulated(eq.system()),
      F(Eigen::VectorXd::Zero(idx(eq.nu()))),
      L(Eigen::VectorXd::Zero(idx(eq.nu()))),
      F_gravity(Eigen::VectorXd::Zero(idx(eq.nu()))),
      Fnet(Eigen::VectorXd::Zero(idx(eq.nu()))),
      T(Eigen::MatrixXd::Zero(idx(eq.nu()), idx(eq.nu()))),
      rhs(Eigen::VectorXd::Zero(idx(eq.nu()))),
      T_lu(idx(eq.nu())),
      Q_llt(use_cholesky(idx(eq.nu())) ? idx(eq.nu()) : 0),
      udot(Eigen::VectorXd::Zero(idx(eq.nu()))),
      ydot(Eigen::VectorXd::Zero(idx(eq.state_size()))),
      residual(Eigen::VectorXd::Zero(idx(eq.nu()))) {
  set_mode(eq, *this, Mode{});
}

void set_mode(const Equations& eq, DynamicsWorkspace& ws, Mode mode) {
  const kane::System& s = eq.system();
  ws.mode = std::move(mode);
  ws.partition = s.partition();
  for (std::size_t i = 0; i < ws.mode.rows.size(); ++i) {
    ws.partition.dependent.push_back(ws.mode.dependent[i]);
    ws.partition.row_names.push_back(eq.rows()[ws.mode.rows[i]].name);
  }
  ws.partition.independent = kane::independent_speeds(ws.partition.dependent, s.nu());
  const Index m = idx(ws.partition.dependent.size()), nu = idx(s.nu());
  ws.C_all = Eigen::MatrixXd::Zero(m, nu);
  ws.c_all = Eigen::VectorXd::Zero(m);
  ws.g_all = Eigen::VectorXd::Zero(m);
  ws.constraints.resize(m, nu);
  ws.top = Eigen::VectorXd::Zero(m);
  ws.residual_D = Eigen::VectorXd::Zero(m);
  ws.mu = Eigen::VectorXd::Zero(m);
}

void evaluate_rhs(const Equations& eq, DynamicsWorkspace& ws, double t, const double* y, double* ydot) {
  const kane::System& s = eq.system();
  const Index nq = idx(s.nq()), nu = idx(s.nu());
  ws.state.q = Eigen::Map<const Eigen::VectorXd>(y, nq);
  ws.state.t = t;
  kane::evaluate_kinematics(s, ws.kin, ws.state);
  const Eigen::Map<const Eigen::VectorXd> u(y + nq, nu);
  const Index n0 = ws.kin.inputs.size();
  ws.inputs.head(n0) = ws.kin.inputs;
  ws.inputs.tail(nu) = u;
  eq.tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.slots,
                     {ws.out.data(), static_cast<std::size_t>(ws.out.size())});

  // q' = X + W u in two statements: the sum of a product and a vector evaluates the product into a
  // heap temporary.
  Eigen::Map<Eigen::VectorXd> qdot(ydot, nq);
  qdot = kane::X(s, ws.kin);
  qdot.noalias() += kane::W(s, ws.kin) * u;
  const auto& dep = ws.partition.dependent;
  if (eq.accelerations() == Accelerations::articulated_body && dep.empty()) {
    const Eigen::Vector3d g_N(ws.out.data() + eq.gravity_offset());
    const double ratio = articulated_body_accelerations(s, ws.kin, u.data(), g_N, ws.out.data() + eq.F_offset(),
                                                        ws.articulated, ws.udot);
    if (ratio > kArticulatedPivotRatio) {
      Eigen::Map<Eigen::VectorXd>(ydot + nq, nu) = ws.udot;
      return;
    }
  }
  kane::assemble_mass_matrix(s, ws.kin);
  ws.F = ws.out.segment(idx(eq.F_offset()), nu);
  if (eq.inertia_forces() == InertiaForces::tape) {
    ws.L = ws.out.segment(idx(eq.L_offset()), nu);
  } else {
    const Eigen::Vector3d g_N(ws.out.data() + eq.gravity_offset());
    recursive_inertia_forces(s, ws.kin, u.data(), g_N, ws.recursion, ws.L, ws.F_gravity);
    ws.F += ws.F_gravity;
  }
  ws.Fnet = ws.F - ws.L;

  const auto& ind = ws.partition.independent;
  const Index m0 = idx(s.num_constraints()), m = idx(dep.size());
  if (m == 0 && use_cholesky(nu)) {  // T = Q
    ws.Q_llt.compute(ws.kin.Q);
    if (!(ws.Q_llt.pivot_ratio() > kSingularPivotRatio)) throw Error(singular_mass_matrix(eq, ws, t));
    ws.Q_llt.solve(ws.Fnet, ws.udot);
    Eigen::Map<Eigen::VectorXd>(ydot + nq, nu) = ws.udot;
    return;
  }
  kane::PartitionScratch& p = ws.constraints;
  if (m > 0) {
    ws.C_all.topRows(m0) = kane::C(s, ws.kin);
    ws.c_all.head(m0) = kane::c(s, ws.kin);
    ws.g_all.head(m0) = ws.out.segment(idx(eq.g_offset()), m0);
    for (std::size_t i = 0; i < ws.mode.rows.size(); ++i) {
      const Index at = idx(eq.rows()[ws.mode.rows[i]].C);
      ws.C_all.row(m0 + idx(i)) = ws.out.segment(at, nu).transpose();
      ws.c_all[m0 + idx(i)] = ws.out[at + nu];
      ws.g_all[m0 + idx(i)] = ws.out[at + nu + 1];
    }
    // The one partition of the constraints (kane::partition_constraints), with g in place of c:
    // its B = -C_D^-1 g, so top = C_D^-1 g is -B (exactly: a negation twice).
    try {
      kane::partition_constraints(ws.C_all, ws.g_all, ws.partition, s.description().speed_names, p);
    } catch (const Error& e) {
      throw Error("at t = " + std::to_string(t) + ": " + e.message());
    }
    ws.top = -p.B;
  }
  // Rows of A1 (dependent speeds), then of A2 Q: row k of A2 is e_ind(k) + sum_i A(i, k) e_dep(i).
  const auto& Q = ws.kin.Q;
  for (Index i = 0; i < m; ++i) {
    ws.T.row(i).setZero();
    for (std::size_t k = 0; k < ind.size(); ++k) ws.T(i, idx(ind[k])) = -p.A(i, idx(k));
    ws.T(i, idx(dep[i])) = 1.0;
    ws.rhs[i] = -ws.top[i];
  }
  for (std::size_t k = 0; k < ind.size(); ++k) {
    const Index row = m + idx(k);
    ws.T.row(row) = Q.row(idx(ind[k]));
    double f = ws.Fnet[idx(ind[k])];
    for (Index i = 0; i < m; ++i) {
      const double a = p.A(i, idx(k));
      if (a == 0.0) continue;
      ws.T.row(row) += a * Q.row(idx(dep[i]));
      f += a * ws.Fnet[idx(dep[i])];
    }
    ws.rhs[row] = f;
  }
  ws.T_lu.compute(ws.T);
  if (nu > 0 && !(ws.T_lu.pivot_ratio() > kSingularPivotRatio)) throw Error(singular_mass_matrix(eq, ws, t));
  ws.T_lu.solve(ws.rhs, ws.udot);
  Eigen::Map<Eigen::VectorXd>(ydot + nq, nu) = ws.udot;
}

void constraint_multipliers(const Equations& eq, DynamicsWorkspace& ws) {
  const auto& dep = ws.partition.dependent;
  if (dep.empty()) return;
  ws.residual.noalias() = ws.kin.Q * ws.udot;
  ws.residual -= ws.Fnet;
  for (std::size_t i = 0; i < dep.size(); ++i) ws.residual_D[idx(i)] = ws.residual[idx(dep[i])];
  // C^T mu = Q u' - F + L; its dependent rows give C_D^T mu.
  ws.constraints.lu.solve_transpose(ws.residual_D, ws.mu);
}

double energy(const Equations& eq, DynamicsWorkspace& ws, const Eigen::VectorXd& u) {
  eq.energy_tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.energy_slots,
                            {ws.energy_out.data(), static_cast<std::size_t>(ws.energy_out.size())});
  return kane::kinetic_energy(eq.system(), ws.kin, u) + ws.energy_out[0];
}

}  // namespace kanedyn::dynamics
