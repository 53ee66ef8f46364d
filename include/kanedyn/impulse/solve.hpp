// impulse::solve — the algebraic impulse-momentum relations of Bajodah, Hodges & Chen (2004).
//
// Nonminimal form, Eq. (29)-(32): T u(t2) = E with T = [A1; A2 Q], A1 = [-A I], A2 = [I A^T],
// E = [B; A2 (Q u(t1) + I)], I the holonomic generalized impulse. Impact magnitudes lambda are
// unknowns too: I = I_applied + G lambda, closed by each impact's law (impulse/law.hpp). The
// solve uses the LU of T (never an inverse; Cholesky where T is symmetric positive definite): u(t2) = T^-1 (E0 + H
// lambda), then the k x k system for lambda (k impacts).
//
// Minimal form, Eq. (8)-(14), (72): nonholonomic partial velocities v~ = v N (N = [I; A] in
// independent/dependent order), Q~ = sum m v~^T v~, P~(t2) - P~(t1) = I~ for the independent
// speeds; dependent speeds from Eq. (17). An independent second method.
#pragma once

#include "kanedyn/impulse/problem.hpp"
#include "kanedyn/kane/system.hpp"

#include <string>
#include <vector>

namespace kanedyn::impulse {

// An activated holonomic row must hold at the state to this residual |f(q, t)|: a configuration
// solved by Newton (1e-13) or typed to 9-10 digits passes; one that misses the constraint does not.
constexpr double kActivatedResidual = 1e-9;

struct Result {
  Method method = Method::nonminimal;
  Eigen::VectorXd u_before, u_after;    // nu
  Eigen::VectorXd impulses;             // per impact, lambda >= 0 compressive
  Eigen::VectorXd restitution;          // per impact, the law's e at the state's parameters
  Eigen::MatrixXd n_N;                  // 3 x impacts: each impact's normal at the state, N components
  Eigen::VectorXd constraint_impulses;  // per activated constraint (multiplier of C u + c = 0)
  double kinetic_energy_before = 0, kinetic_energy_after = 0;
  // Nonminimal: T (nu x nu) and E (nu) of Eq. (29)-(32), E including the solved impact impulses,
  // so T u_after = E. Minimal: Q~ (p x p) and its right-hand side.
  Eigen::MatrixXd T;
  Eigen::VectorXd E;
  double constraint_residual = 0;     // max |C u_after + c| over the constraints after the instant
  std::vector<std::string> warnings;  // negative impact impulse, energy gain, nearly singular T
};

// Scratch for one thread: the System's workspace plus the problem's own buffers.
struct ImpulseWorkspace {
  ImpulseWorkspace(const kane::System& system, const Problem& problem);

  kane::KinematicsWorkspace kin;  // kinematics, Q                     (evaluate_kinematics, assemble_mass_matrix)
  std::vector<double> slots;      // problem tape registers
  Eigen::VectorXd out;            // problem tape outputs; constants written once, when made
  Eigen::MatrixXd C_all;          // (m + m_a) x nu, rows after the instant
  Eigen::VectorXd c_all;
  kane::PartitionScratch partition;  // A, B of the constraints after the instant
  Eigen::MatrixXd G;                 // nu x k: generalized impulse per unit lambda
  Eigen::MatrixXd Rr;                // k x nu: restitution rows (relative normal speed)
  Eigen::VectorXd r0;                // k: relative normal speed from explicit-time terms
  Eigen::VectorXd I_applied;         // nu: generalized impulse of the applied impulses
  Eigen::MatrixXd T;                 // nu x nu (nonminimal) or p x p (minimal)
  Eigen::VectorXd E0;                // right-hand side without the impact impulses
  Eigen::VectorXd QuI;               // nu: Q u(t1) + I_applied (nonminimal)
  Eigen::MatrixXd H;                 // rows of T's system x k: impact impulse columns
  DenseLU T_lu;                      // of T (fixed-size for small systems)
  DenseCholesky T_llt;               // of T instead, when it is symmetric positive definite (Q with no
                                     // dependent speeds, or the minimal form's Q~) and use_cholesky(n)
  Eigen::MatrixXd TinvH, S;          // T^-1 H, k x k Schur complement
  Eigen::VectorXd TinvE, s_rhs, lambda;
  DenseLU S_lu;                        // of S
  Eigen::MatrixXd Nmat;                // nu x p null-space basis N (minimal)
  Eigen::VectorXd b0;                  // nu: particular solution [0; B] (minimal)
  Eigen::MatrixXd Jt;                  // 3 x p scratch: v~ of one point (minimal)
  Eigen::VectorXd x;                   // solution of the T system
  Eigen::VectorXd momentum_residual;   // nu: Q du - I_applied - G lambda (constraint impulses)
  Eigen::VectorXd r_dep, mu;           // m: its dependent rows; the multipliers
  Eigen::VectorXd checked_parameters;  // parameters whose masses and inertias solve last found physical
};

// x = T^-1 b column by column with the factorization of T that the last solve made (LU or
// Cholesky); nothing is allocated.
void solve_T_columns(const ImpulseWorkspace& ws, const Eigen::Ref<const Eigen::MatrixXd>& b,
                     Eigen::Ref<Eigen::MatrixXd> x);

// Solves the problem at `state` (q, t, parameters, and the speeds before the instant, which must
// satisfy the constraints in force before it) into `result`, whose buffers are reused (no
// allocation once sized). Every caller gets the same checks, made here and nowhere else: it throws
// kanedyn::Error, located in the model file where it can be, for an activated holonomic constraint
// that does not hold at q, an impact law's coefficient out of its range (a restitution outside
// [0, 1]), an unphysical mass or inertia, a quaternion of other than unit norm, a singular T,
// redundant impacts or constraints, and a result that is not finite; it warns (result.warnings)
// of a negative impact impulse, of an impact that gains kinetic energy, and of a nearly singular T
// (pivot ratio below 1e-8, or a constraint residual after the instant above 1e-9 of its terms).
void solve(const kane::System& system, ImpulseWorkspace& ws, const kane::State& state, const Problem& problem,
           Result& result);

// The same, returning a new Result.
inline Result solve(const kane::System& system, ImpulseWorkspace& ws, const kane::State& state,
                    const Problem& problem) {
  Result result;
  solve(system, ws, state, problem, result);
  return result;
}

}  // namespace kanedyn::impulse
