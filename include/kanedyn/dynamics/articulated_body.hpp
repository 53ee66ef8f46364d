// Stage: u' of an unconstrained hinge tree (Equations' Accelerations::articulated_body) by
// Featherstone's articulated-body algorithm over System::composite(), in O(N) for an N-link chain,
// without forming Q, L or a factorization (Featherstone, Rigid Body Dynamics Algorithms, 2008,
// Sec. 7.3, in ground coordinates: every spatial quantity in N components about N's origin).
//
// Spatial vectors are (angular; linear): a set's velocity V = (w; v_O), v_O the velocity of its
// point at N's origin; a force (n_O; f), n_O the moment about N's origin. Speed r turns its set
// about the axis w_r through the pivot c_r: its motion s_r = (w_r; c_r x w_r). A set's own mass
// (its members, not its children's) has the inertia I = [J, [S]x; -[S]x, m 1] about N's origin
// (m, first moment S = sum m p, J = sum of R I_B R^T + m (|p|^2 1 - p p^T)), so I V is its momentum.
//   outwards:  V_r = V_p + s_r u_r,  c_r = V_p x s_r u_r,  IA_r = I_r,  pA_r = V_r x* I_r V_r
//   inwards:   U_r = IA_r s_r,  D_r = s_r^T U_r,  e_r = tau_r - s_r^T pA_r, and into the parent
//              IA_p += IA_r - U_r U_r^T / D_r,  pA_p += pA_r + (IA_r - U_r U_r^T / D_r) c_r + U_r e_r / D_r
//   outwards:  A' = A_p + c_r,  u'_r = (e_r - U_r^T A') / D_r,  A_r = A' + s_r u'_r
// with A = (0; -g) at the roots, which is uniform gravity on every mass (I A_0 = -(S x g; m g)),
// and tau the generalized forces of the other loads. D_r are the pivots of Q's factorization
// along the tree (Q = K^T D K, K unit triangular in tree order), so min D / max D measures how
// near singular Q is. Valid where recursive_forces.hpp is, with no constraint in force.
#pragma once

#include "kanedyn/kane/system.hpp"

#include <Eigen/Dense>

#include <vector>

namespace kanedyn::dynamics {

// Per speed of the hinge tree (indexed by speed; only the speeds of composite().order are
// written), N components about N's origin; filled by articulated_body_accelerations.
struct ArticulatedScratch {
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  explicit ArticulatedScratch(const kane::System& system);
  std::vector<Vector6d> s;   // motion per unit u_r: (w_r; c_r x w_r)
  std::vector<Vector6d> V;   // the set's spatial velocity
  std::vector<Vector6d> c;   // velocity-product acceleration V_p x s_r u_r
  std::vector<Matrix6d> IA;  // articulated inertia: the set's own, then with its children's
  std::vector<Vector6d> pA;  // articulated bias force
  std::vector<Vector6d> U;   // IA s_r
  std::vector<double> D;     // s_r^T IA s_r
  std::vector<double> e;     // tau_r - s_r^T pA
  std::vector<Vector6d> A;   // the set's spatial acceleration (with gravity as the roots' -g)
};

// u' (nu) of the unconstrained hinge tree at speeds u from the evaluated kinematics (kin.kin),
// the gravitational acceleration g_N and the other loads' generalized forces tau (nu). Returns
// min D_r / max D_r over the speeds, 0 when some speed moves no mass or a D_r is not positive (or
// NaN); the caller reads a ratio not above its singularity bound as a singular mass matrix, and
// udot is then meaningless.
double articulated_body_accelerations(const kane::System& system, const kane::KinematicsWorkspace& kin, const double* u,
                                      const Eigen::Vector3d& g_N, const double* tau, ArticulatedScratch& ws,
                                      Eigen::Ref<Eigen::VectorXd> udot);

}  // namespace kanedyn::dynamics
