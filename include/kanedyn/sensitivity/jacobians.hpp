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

// Scratch for one thread; sized for up to max_variables variables at a time. Each field names its
// shape and the stage of jacobians() that fills it (src/sensitivity/jacobians.cpp), in stage order.
// nv: variables, ncol = nv + nu: the variables, then one unit generalized impulse per speed;
// rows, bases: Tangents::rows(), num_bases(); m_h: holonomic constraints; m0: constraints before
// the instant, m = m0 + activated: constraints after it; k: impacts; p: rows of the impulse solve's T.
struct SensitivityWorkspace {
  SensitivityWorkspace(const kane::System& system, const impulse::Problem& problem, const Tangents& tangents,
                       std::size_t max_variables);

  impulse::ImpulseWorkspace impulse;  // the solve the derivatives are taken at      (impulse::solve)

  // evaluate_tangents
  std::vector<double> slots;                                // tangent tape registers
  Eigen::MatrixXd partials;                                 // rows x bases: d quantity / d base, q_s held
  Eigen::MatrixXd solved_partials;                          // m_h x m_h: F_s = d f / d q_s
  Eigen::PartialPivLU<Eigen::MatrixXd> solved_partials_lu;  // LU of F_s
  Eigen::MatrixXd holonomic_partials;                       // m_h x nv: d f / d variable, q_s held
  Eigen::MatrixXd solved_coordinate_rates;                  // m_h x nv: F_s^-1 d f / d variable = -d q_s / d variable
  Eigen::MatrixXd base_derivatives;                         // bases x nv: d base / d variable (q_s follow f = 0)
  Eigen::MatrixXd total_derivatives;                        // rows x nv: d quantity / d variable

  // constraint_multipliers: C_D^T mu = [Q (u2 - u1) - I - G lambda]_D
  Eigen::VectorXd speed_change;        // nu: u2 - u1
  Eigen::VectorXd momentum_residual;   // nu: Q (u2 - u1) - I - G lambda
  Eigen::VectorXd dependent_residual;  // m: its dependent rows, then P mu (solved in place)
  Eigen::VectorXd multipliers;         // m: mu

  // speeds_before_derivatives
  Eigen::MatrixXd speeds_before;            // nu x nv: d u1 / d variable (dependent speeds follow C u1 + c = 0)
  Eigen::VectorXd constraint_drift_before;  // m0: dC u1 + dc of the constraints before the instant
  Eigen::VectorXd dependent_speed_drift;    // m0: C_D^-1 (dC u1 + dc) = -d u1_D (independent speeds held)

  // right_hand_sides: d rhs - dK [u2; mu; lambda] of the three row blocks of K, one variable
  // (column) at a time; generalized_impulse_rhs fills the columns nv.. (unit generalized impulses)
  Eigen::MatrixXd impact_jacobian_tangent;      // nu x k: dG of one column     (configuration_tangents)
  Eigen::MatrixXd constraint_jacobian_tangent;  // m x nu: dC after the instant (configuration_tangents)
  Eigen::VectorXd constraint_bias_tangent;      // m: dc                        (configuration_tangents)
  Eigen::VectorXd speed_drop;                   // nu: u1 - u2
  Eigen::MatrixXd momentum_rhs;     // nu x ncol: Q du1 + dQ (u1 - u2) + dI + dG lambda + dC^T mu (momentum_rhs);
                                    //   minimal: less Q du_p, du_p the particular solution (solve_reduced_system)
  Eigen::MatrixXd constraint_rhs;   // m x ncol: -(dC u2 + dc)                          (constraint_rhs)
  Eigen::MatrixXd restitution_rhs;  // k x ncol: d[-e (Rr u1 + r0) - r0] - dRr u2      (restitution_rhs)

  // solve_reduced_system: d u2 with the impact impulses held, then restitution_correction
  Eigen::MatrixXd constraint_rhs_solved;  // m x ncol: C_D^-1 constraint_rhs
  Eigen::MatrixXd reduced_rhs;            // p x ncol: right-hand side of the T system
  Eigen::MatrixXd reduced_speeds;         // p x ncol (minimal): T^-1 reduced_rhs, the independent speeds
  Eigen::MatrixXd speeds_after;           // nu x ncol: d u2 / d variable, d u2 / d I

  // restitution_correction: the k x k Schur complement S for d lambda, then d u2 += T^-1 H d lambda
  Eigen::MatrixXd restitution_residual;  // k x ncol: restitution_rhs - Rr speeds_after
  Eigen::MatrixXd impulses;              // k x ncol: d lambda / d variable, d lambda / d I
  Eigen::MatrixXd reduced_correction;    // p x ncol (minimal): T^-1 H d lambda

  // move_state
  Eigen::VectorXd q_saved;   // nq: configuration to fall back to
  std::vector<double> from;  // nv: variables' previous values
};

// Solves the problem at `state` (as impulse::solve) and differentiates the result with respect to
// each of `variables`. state.u must satisfy the constraints in force before the instant, and
// state.q the holonomic constraints. No allocation once `out` and `ws` are sized.
void jacobians(const kane::System& system, SensitivityWorkspace& ws, const kane::State& state,
               const impulse::Problem& problem, const Tangents& tangents, std::span<const Variable> variables,
               Jacobians& out);

}  // namespace kanedyn::sensitivity
