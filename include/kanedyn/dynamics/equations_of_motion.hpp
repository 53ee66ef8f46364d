// Stage: the nonminimal equations of motion (Bajodah, Hodges & Chen's Ref. 10),
//
//     [A1; A2 Q] u' = [B' - A1' u; A2 (F - L)],   q' = W u + X,
//
// with A1 = [-A I], A2 = [I A^T] from u_D = A u_I + B of the constraints in force. The top block
// is the differentiated constraint C u + c = 0 divided through by C_D: B' - A1' u = -C_D^-1 g on
// the constraint manifold, g = C' u + c' compiled symbolically. Solved per evaluation by LU of the
// nu x nu matrix (never an inverse); nothing is allocated per evaluation. With no constraint in
// force T = Q, symmetric positive definite, and above DenseLU's fixed sizes it is solved by
// Cholesky instead (linalg.hpp use_cholesky). L comes from the tape or from the recursion over a
// hinge tree (Equations::inertia_forces()). An unconstrained hinge tree may instead take u' from
// the articulated-body pass (Equations::accelerations()), which forms neither Q nor L; where its
// pivots come near singular (min D / max D <= 1e-8) the evaluation takes the factorization, whose
// test and diagnosis decide.
#pragma once

#include "kanedyn/dynamics/articulated_body.hpp"
#include "kanedyn/dynamics/equations.hpp"
#include "kanedyn/dynamics/recursive_forces.hpp"

namespace kanedyn::dynamics {

// The constraints in force beyond the model's own: which switchable rows, each with the speed it
// eliminates. Changes only at events.
struct Mode {
  std::vector<std::size_t> rows;       // indices into Equations::rows(), ascending
  std::vector<std::size_t> dependent;  // speed index per row
};

// Scratch for one thread's evaluations. m = rows of the model's own constraints + active rows.
// Fields marked "factorization" evaluate_rhs leaves as they were when the articulated-body pass
// gives u' (Accelerations::articulated_body, no row in force, its pivots well away from singular);
// a caller that needs Q then calls kane::assemble_mass_matrix(system, ws.kin).
struct DynamicsWorkspace {
  explicit DynamicsWorkspace(const Equations& eq);

  kane::KinematicsWorkspace kin;     // W, X, C, c, partials; Q          (evaluate_rhs; Q: factorization)
  kane::State state;                 // q, t, parameters of the evaluation (evaluate_rhs; parameters: caller)
  Eigen::VectorXd inputs;            // [q | t | parameters | u]          (evaluate_rhs, evaluate_roots)
  std::vector<double> slots;         // dynamics tape registers            (evaluate_rhs)
  Eigen::VectorXd out;               // dynamics tape outputs              (evaluate_rhs)
  std::vector<double> event_slots;   // event tape registers               (evaluate_roots)
  Eigen::VectorXd event_out;         // event tape outputs                 (evaluate_roots)
  std::vector<double> energy_slots;  // energy tape registers              (energy)
  Eigen::VectorXd energy_out;        // energy tape outputs: V             (energy)

  Mode mode;                                 // constraints in force               (set_mode)
  kane::ConstraintPartition partition;       // dependent / independent speeds     (set_mode)
  Eigen::MatrixXd C_all;                     // m x nu: constraint rows in force   (evaluate_rhs)
  Eigen::VectorXd c_all, g_all;              // m: c and g = C' u + c'             (evaluate_rhs)
  kane::PartitionScratch constraints;        // A (m x nu-m), LU of C_D            (evaluate_rhs)
  RecursionScratch recursion;                // InertiaForces::recursion's pass    (evaluate_rhs, factorization)
  ArticulatedScratch articulated;            // the articulated-body pass          (evaluate_rhs)
  Eigen::VectorXd F, L;                      // nu: active forces, inertia remainder (evaluate_rhs, factorization)
  Eigen::VectorXd F_gravity;                 // nu: gravity's part of F, recursion (evaluate_rhs, factorization)
  Eigen::VectorXd Fnet;                      // nu: F - L                          (evaluate_rhs, factorization)
  Eigen::MatrixXd T;                         // nu x nu: [A1; A2 Q]                (evaluate_rhs, factorization)
  Eigen::VectorXd rhs;                       // nu: [B' - A1' u; A2 (F - L)]       (evaluate_rhs, factorization)
  DenseLU T_lu;                              // of T, fixed-size for nu <= 6       (evaluate_rhs, factorization)
  DenseCholesky Q_llt;                       // of Q = T when use_cholesky(nu)     (evaluate_rhs, factorization)
  Eigen::VectorXd top;                       // m: C_D^-1 g                        (evaluate_rhs, factorization)
  Eigen::VectorXd udot;                      // nu: u'                             (evaluate_rhs)
  Eigen::VectorXd ydot;                      // nq + nu: scratch derivative        (evaluate_roots, events, projection)
  Eigen::VectorXd residual, residual_D, mu;  // nu, m, m: Q u' - F + L, its dependent rows,
                                             // multipliers with Q u' = F - L + C^T mu (constraint_multipliers)
};

// Puts the mode in force: sizes the per-mode buffers (the only allocation, at events).
void set_mode(const Equations& eq, DynamicsWorkspace& ws, Mode mode);

// y = [q; u] at time t into ydot = [q'; u'] (each nq + nu). ws.state.parameters must be set.
// Throws kanedyn::Error when the constraints in force cannot be solved for their dependent speeds.
void evaluate_rhs(const Equations& eq, DynamicsWorkspace& ws, double t, const double* y, double* ydot);

// After evaluate_rhs: ws.mu, the multiplier of each constraint row in force (model rows first).
// For a contact at rest, mu > 0 pushes the points apart and mu < 0 would pull.
void constraint_multipliers(const Equations& eq, DynamicsWorkspace& ws);

// Kinetic plus potential energy (gravity, springs) at the state of the last evaluate_rhs.
double energy(const Equations& eq, DynamicsWorkspace& ws, const Eigen::VectorXd& u);

}  // namespace kanedyn::dynamics
