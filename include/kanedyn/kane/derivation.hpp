// Symbolic Kane quantities derived from a Description: kinematics (q' = W u + X), rotation and
// angular velocity of every frame, position and velocity of every point, their holonomic partial
// velocities v_r and partial angular velocities w_r, and the velocity-form constraints C u + c = 0
// (differentiated holonomic constraints, then nonholonomic ones).
//
// Kinematics is derived recursively, frame on parent and point on point (w_F = w_P + w_rel,
// v_P = v_O + w_F x r + R r'), with every frame's rotation and every partial velocity a named
// intermediate in `graph`: the derivation never differentiates a composed rotation and never
// expands, so its size grows with the number of (body, speed) pairs, not faster.
#pragma once

#include "kanedyn/model/description.hpp"
#include "kanedyn/symbolic/graph.hpp"

#include <array>
#include <vector>

namespace kanedyn::kane {

using Vec3 = std::array<GiNaC::ex, 3>;

// A vector field linear in the speeds: value = sum_r partial[r] u_r + remainder.
struct LinearInSpeeds {
  std::vector<Vec3> partial;  // one per speed
  Vec3 remainder;             // the part not multiplied by a speed (explicit time, X)
};

struct FrameKinematics {
  std::array<GiNaC::ex, 9> R_NF;  // row-major; column j = F's basis vector j in N components
  LinearInSpeeds w_NF_N;          // angular velocity of F in N, N components
  // Angular velocity of F in its parent P, P components, in rate form: partial[j] multiplies the
  // coordinate rate q'_j (nq entries; empty for N). The recursive accelerations start from it.
  LinearInSpeeds w_PF_P;
};

struct PointKinematics {
  Vec3 p_NoP_N;           // position from N's origin, N components
  LinearInSpeeds v_NP_N;  // velocity in N, N components
};

struct BodyKinematics {
  LinearInSpeeds w_NB_B;  // angular velocity of B in N, components in B (for the inertia)
};

struct Derivation {
  symbolic::Graph graph;
  std::size_t nq = 0, nu = 0;
  std::vector<std::vector<GiNaC::ex>> W;                   // nq x nu
  std::vector<GiNaC::ex> X;                                // nq
  std::vector<GiNaC::ex> holonomic;                        // f(q, t), m_h
  std::vector<std::vector<GiNaC::ex>> holonomic_jacobian;  // df/dq, m_h x nq
  std::vector<std::vector<GiNaC::ex>> C;                   // m x nu: holonomic rows, then nonholonomic rows
  std::vector<GiNaC::ex> c;                                // m
  std::vector<std::string> constraint_names;
  std::vector<FrameKinematics> frames;  // as Description::frames
  std::vector<PointKinematics> points;  // as Description::points
  std::vector<BodyKinematics> bodies;   // as Description::bodies
};

Derivation derive(const model::Description& d);

// Velocity-form rows (C u + c) of extra constraints written against the same derivation, e.g.
// constraints activated by an impulse. Appends to C, c and constraint_names of `out`.
struct ConstraintRows {
  std::vector<std::vector<GiNaC::ex>> C;
  std::vector<GiNaC::ex> c;
  std::vector<std::string> names;
};
ConstraintRows constraint_rows(const model::Description& d, Derivation& derivation, const model::ConstraintSet& set);

// f(q, t) of a holonomic constraint: its expression, or for a position_zero statement e . p_NoP
// (e the unit direction), a named intermediate of the derivation's graph.
GiNaC::ex holonomic_function(const model::Description& d, Derivation& derivation, const model::Constraint& h);

// A vector given in frame `frame` (inertial when empty), as N components.
Vec3 to_inertial(const model::Description& d, const Derivation& derivation, const model::Vector& v);

}  // namespace kanedyn::kane
