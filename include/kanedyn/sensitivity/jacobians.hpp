// sensitivity::jacobians — derivatives of the exit speeds u(t2) and impact magnitudes lambda of an
// impulse problem (docs/sensitivity.md has the derivation).
//
// The solve is the linear system of the impulse-momentum relations, closed by the constraints
// after the instant and by Newton's restitution law:
//   Q (u2 - u1) = I + G lambda + C^T mu,   C u2 + c = 0,   Rr u2 + r0 = -e (Rr u1 + r0).
// For any variable theta, d[u2; mu; lambda] = K^-1 (d rhs - dK [u2; mu; lambda]); the system with
// matrix K is solved with the factorizations the impulse solve already made (LU of T, of the
// constraint block C_D and of the k x k restitution Schur complement), never a new one. d/du(t1)
// and d/dI enter only the right-hand side; d/dq and d/dparameters bring dQ, dC, dG, ... from the
// compiled symbolic Tangents, with the solved coordinates following the holonomic constraints
// (dq_s/dtheta = -F_s^-1 df/dtheta) and the dependent speeds before following the constraints in
// force before the instant.
#pragma once

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/sensitivity/tangents.hpp"

#include <span>
#include <string>
#include <vector>

namespace kanedyn::sensitivity {

enum class VariableKind { speed_before, coordinate, parameter, restitution, applied };

struct Variable {
  VariableKind kind;
  std::size_t index = 0;      // speed, coordinate, parameter, impact or applied-impulse number
  std::size_t component = 0;  // applied: N component 0, 1, 2
  std::string name;           // u1, q1, L2, restitution:R, impulse:P3:x, angular_impulse:B:z
};

// Every variable of the problem at the model's state: the independent speeds before the instant,
// the coordinates not solved from the holonomic constraints, the parameters, the restitutions and
// the N components of the applied impulses.
std::vector<Variable> all_variables(const kane::System& system, const impulse::Problem& problem,
                                    const Tangents& tangents);

// The variable called `name` among `variables`; throws kanedyn::Error naming the nearest one.
const Variable& find_variable(const std::vector<Variable>& variables, const std::string& name,
                              const std::string& context);

struct Jacobians {
  impulse::Result result;                                              // the solve the derivatives are taken at
  Eigen::MatrixXd d_speeds_after;                                      // nu x nv
  Eigen::MatrixXd d_impulses;                                          // k x nv
  Eigen::RowVectorXd d_kinetic_energy_before, d_kinetic_energy_after;  // nv
  Eigen::MatrixXd d_speeds_d_generalized_impulse;    // nu x nu: d u2 / d I (I the holonomic generalized impulse)
  Eigen::MatrixXd d_impulses_d_generalized_impulse;  // k x nu
};

// Scratch for one thread; sized for up to max_variables variables at a time.
struct SensitivityWorkspace {
  SensitivityWorkspace(const kane::System& system, const impulse::Problem& problem, const Tangents& tangents,
                       std::size_t max_variables);

  impulse::ImpulseWorkspace impulse;
  std::vector<double> slots;   // tangent tape registers
  Eigen::MatrixXd D;           // rows x bases: partial derivatives
  Eigen::MatrixXd chain;       // bases x nv: d base / d variable (solved coordinates follow)
  Eigen::MatrixXd dK;          // rows x nv: total derivative of each quantity along each variable
  Eigen::MatrixXd F_s, F_rhs;  // m_h x m_h, m_h x nv
  Eigen::PartialPivLU<Eigen::MatrixXd> F_lu;
  Eigen::MatrixXd du1;                       // nu x nv: speeds before
  Eigen::MatrixXd a, b, cc;                  // right-hand sides: nu x nv, m x nv, k x nv
  Eigen::MatrixXd y, w, Sw;                  // reduced solve scratch
  Eigen::MatrixXd F_sol, b_sol, z, dlambda;  // solutions (never in place)
  Eigen::MatrixXd dC;                        // m x nu
  Eigen::VectorXd dc, mu, r, rD, v, tmp_m0, tmp_m0_sol;
  Eigen::MatrixXd dG;        // nu x k
  Eigen::VectorXd q_saved;   // move_state: configuration to fall back to
  std::vector<double> from;  // move_state: variables' previous values
};

// Solves the problem at `state` (as impulse::solve) and differentiates the result with respect to
// each of `variables`. state.u must satisfy the constraints in force before the instant, and
// state.q the holonomic constraints. No allocation once `out` and `ws` are sized.
void jacobians(const kane::System& system, SensitivityWorkspace& ws, const kane::State& state,
               const impulse::Problem& problem, const Tangents& tangents, std::span<const Variable> variables,
               Jacobians& out);

}  // namespace kanedyn::sensitivity
