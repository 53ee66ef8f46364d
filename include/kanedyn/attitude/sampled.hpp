// The sampled closed loop (a digital controller with zero-order hold, Sampling in simulate.hpp)
// linearized at rest. Over one period T the torque and the measurement are held, so the
// linearized loop is exactly z_k+1 = Φ z_k + Γ n_k, n_k the error of the measured ε (half the
// sensor's error rotation). Φ and Γ come from the matrix exponential of the continuous
// Jacobian split into the part that evolves during the period and the part that is held.
#pragma once

#include "kanedyn/attitude/linearization.hpp"

#include <optional>

namespace kanedyn::attitude {

struct SampledLinearization {
  Eigen::MatrixXd Phi;    // n × n, z in the coordinates of linear_state_names
  Eigen::MatrixXd Gamma;  // n × 3, the response to the measurement error of ε
  double spectral_radius;
  bool stable() const { return spectral_radius < 1; }
};
SampledLinearization linearize_sampled(const RigidBody& body, const Controller& law, double period);

// The interval of largest principal moments (the shape of J_shape scaled) on which the sampled
// loop is stable, found by bisection (relative width 1e-10) outwards from λ_max(J_shape) itself.
// nullopt when the loop is unstable at J_shape; an end is nullopt when no bound lies in
// [1e-3, 1e6] kg m².
struct InertiaInterval {
  std::optional<double> lower, upper;
};
std::optional<InertiaInterval> sampled_inertia_interval(const Eigen::Matrix3d& J_shape, const Controller& law,
                                                        double period);

// RMS principal angle (rad) of the attitude error in steady state under white sensor noise of
// 1σ = noise (rad) per axis: P = Φ P Φᵀ + Γ (σ²/4) Γᵀ (discrete Lyapunov equation), angle ≈ 2|ε|,
// so the RMS is 2 √(tr P_εε). Requires a stable loop.
double noise_rms_angle(const SampledLinearization& lin, double noise);

}  // namespace kanedyn::attitude
