// The rigid-body plant: full inertia, disturbance torque d(t), optional per-axis saturation.
//   dη/dt = -½ εᵀ ω,  dε/dt = ½ (η I + ε^×) ω,  J dω/dt = -ω × J ω + sat(u) + d(t)
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/error.hpp"

#include <Eigen/Dense>

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::attitude {

struct RigidBody {
  Eigen::Matrix3d J_B;  // central inertia, components in B, kg m²
  Eigen::Matrix3d J_B_inv;
  double lambda_max;  // largest principal moment, kg m²
};
// Throws kanedyn::Error unless J_B is symmetric (to 1e-9 relative) and positive definite.
RigidBody make_rigid_body(const Eigen::Matrix3d& J_B);

// d(t) = constant + amplitude ⊙ sin(frequency t + phase) + expression(t), components in B (N m).
struct Disturbance {
  Eigen::Vector3d constant = Eigen::Vector3d::Zero();
  Eigen::Vector3d amplitude = Eigen::Vector3d::Zero();
  double frequency = 0;                             // rad/s
  Eigen::Vector3d phase = Eigen::Vector3d::Zero();  // rad
  std::shared_ptr<const compile::Tape> expression;  // inputs: t; outputs: 3 torque components
  bool is_constant() const { return amplitude.isZero() && !expression; }
};
// Compiles three expressions in `t` (and `pi`) with the project's parser; `where` locates each
// text for error messages.
std::shared_ptr<const compile::Tape> compile_disturbance(const std::array<std::string, 3>& texts,
                                                         const std::array<Location, 3>& where);

struct Plant {
  RigidBody body;
  Disturbance disturbance;
  std::optional<Eigen::Vector3d> torque_limit_B;  // |u_i| ≤ limit_i, N m
};

// Mutable scratch for evaluating a plant (one per thread).
struct PlantWorkspace {
  std::vector<double> slots;  // the expression tape's slot buffer
  explicit PlantWorkspace(const Plant& plant);
};

Eigen::Vector3d disturbance_torque(const Disturbance& d, double t, PlantWorkspace& ws);

inline Eigen::Vector3d saturate(const Plant& plant, const Eigen::Vector3d& u_B) {
  if (!plant.torque_limit_B) return u_B;
  return u_B.cwiseMax(-*plant.torque_limit_B).cwiseMin(*plant.torque_limit_B);
}

}  // namespace kanedyn::attitude
