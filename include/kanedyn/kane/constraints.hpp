// Stage: the constraint matrices of Eq. (17)-(19). From C u + c = 0 with a chosen set of
// dependent speeds, u_D = A u_I + B with A = -C_D^-1 C_I and B = -C_D^-1 c (LU, never an inverse).
#pragma once

#include "kanedyn/kane/system.hpp"

#include <string>
#include <vector>

namespace kanedyn::kane {

// Fills scratch.A and scratch.B. Throws kanedyn::Error naming the redundant constraints, or the
// dependent speeds the constraints cannot be solved for, when C_D is singular.
void partition_constraints(const Eigen::Ref<const Eigen::MatrixXd>& C, const Eigen::Ref<const Eigen::VectorXd>& c,
                           const ConstraintPartition& partition, const std::vector<std::string>& speed_names,
                           PartitionScratch& scratch);

// The system's own constraints at ws.kin, into ws.constraints.
void partition_constraints(const System& system, KinematicsWorkspace& ws);

// u_D = A u_I + B in place, from ws.constraints.
void complete_dependent_speeds(const System& system, const KinematicsWorkspace& ws, Eigen::VectorXd& u);

// The reason C_D is singular, as a message: dependent rows that contradict each other (given c of
// C u + c = 0), redundant rows, or a bad choice of dependent speeds (with a choice that works).
std::string diagnose_singular_constraints(const Eigen::Ref<const Eigen::MatrixXd>& C,
                                          const ConstraintPartition& partition,
                                          const std::vector<std::string>& speed_names,
                                          const Eigen::Ref<const Eigen::VectorXd>& c = Eigen::VectorXd());

}  // namespace kanedyn::kane
