// Stage: the inertia remainder L and gravity's generalized forces of a hinge tree (Equations'
// InertiaForces::recursion) by a Newton-Euler pass over System::composite(), numerically, in O(N)
// for an N-link chain where the symbolic L of the tape costs O(N^2).
//
// Each speed r turns its set rigidly about the axis w_r through the pivot c_r, and its set is
// nested in its parent's. Outwards (parents first), the set's spatial velocity about N's origin
// and its acceleration at u' = 0:
//     w_r = w_p + w_r u_r,  v_r = v_p + (c_r x w_r) u_r,
//     alpha_r = alpha_p + w_p x w_r u_r,  a_r = a_p + w_p x (c_r x w_r) u_r + v_p x w_r u_r
// (Featherstone's c_r = v_p x s_r u_r: the axis is fixed in the parent's set). A member point P
// of set s moves with a_P = a_s + alpha_s x p + w_s x (v_s + w_s x p); a body adds
// I alpha_s + w_s x I w_s. Inwards, each set's force F and moment M about N's origin of the members'
// m a_P, and L_r = w_r . (M_r - c_r x F_r), the sum of m v_r . a_P and w_r . (I alpha + w x I w)
// over the set. Gravity's F_r = w_r . ((S_r - m_r c_r) x g) from the set's mass m_r and first
// moment S_r. Valid when nothing in the tree moves in explicit time (compile_equations checks).
#pragma once

#include "kanedyn/kane/system.hpp"

#include <Eigen/Dense>

namespace kanedyn::dynamics {

// Per speed of the hinge tree (columns indexed by speed; only the speeds of composite().order are
// written), N components; filled by recursive_inertia_forces.
struct RecursionScratch {
  explicit RecursionScratch(const kane::System& system);
  Eigen::Matrix3Xd w, v;      // 3 x nu: the set's angular velocity, velocity of the point at N's origin
  Eigen::Matrix3Xd alpha, a;  // 3 x nu: their rates at u' = 0
  Eigen::Matrix3Xd F, M;      // 3 x nu: sum of m a_P; moment about N's origin (with the bodies' terms)
  Eigen::Matrix3Xd S;         // 3 x nu: first moment sum m p of the set
  Eigen::VectorXd m;          // nu: mass of the set
};

// L (nu) and gravity's generalized forces F_gravity (nu) at speeds u from the evaluated kinematics
// (kin.kin) and the gravitational acceleration g_N; needs system.composite() (a hinge tree).
void recursive_inertia_forces(const kane::System& system, const kane::KinematicsWorkspace& kin, const double* u,
                              const Eigen::Vector3d& g_N, RecursionScratch& ws, Eigen::Ref<Eigen::VectorXd> L,
                              Eigen::Ref<Eigen::VectorXd> F_gravity);

}  // namespace kanedyn::dynamics
