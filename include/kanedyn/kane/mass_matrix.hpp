// The composite-inertia assembly of Q on its own, for the tests that check it against the point
// sum and an independent derivation, and for the benchmarks that compare the two in one run.
// System::mass_matrix_method() says which one kane::assemble_mass_matrix uses: the recursion is
// possible on a hinge tree (System::composite().order non-empty) and chosen there when its
// estimated work is below the point sum's (compile_system.cpp: about 40 flops per set and member
// plus 4 per nested pair of speeds, against one per entry of each J^T J triangle); for the planar
// chain it is chosen from about N = 32, where it starts to win (docs/performance.md).
#pragma once

#include "kanedyn/kane/system.hpp"

#include <string>

namespace kanedyn::kane {

// Q by the composite-inertia recursion into ws.Q; needs system.composite() (a hinge tree).
void assemble_mass_matrix_by_composites(const System& system, KinematicsWorkspace& ws);

// "Q[u1, u2] = inf" for the first entry of Q that is not finite, "" when all are. A mass matrix
// that overflowed (a position like q1^1e300) is not "singular": the diagnoses say which it is.
std::string first_nonfinite_entry(const System& system, const Eigen::MatrixXd& Q);

// The masses and central inertias at ws (after evaluate_kinematics), checked as the model file's
// reader checks them (model/validate.hpp): every consumer of a state whose parameters may have
// changed after loading (Python, a sweep, a batch) gets the reader's verdict. Throws
// kanedyn::Error located at the particle or body: "body 'B': mass must be positive, got -2 ...".
void require_physical_masses(const System& system, const KinematicsWorkspace& ws);

}  // namespace kanedyn::kane
