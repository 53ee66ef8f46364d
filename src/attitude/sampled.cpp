// Stage: the ZOH discretization of the linearized loop (docs/attitude.md, "Flight hardware").
#include "kanedyn/attitude/sampled.hpp"

#include "kanedyn/error.hpp"

#include <unsupported/Eigen/KroneckerProduct>
#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

namespace kanedyn::attitude {

using Eigen::MatrixXd;

SampledLinearization linearize_sampled(const RigidBody& body, const Controller& law, double period) {
  KANEDYN_THROW_UNLESS(period > 0, "sample period ", period);
  // Rows of z = [ε, ω, controller states]: ε follows ω continuously; ω follows the held torque
  // (every column held); the controller states follow their own ODE continuously, driven by the
  // held measurement (the ε and ω columns held).
  const MatrixXd A = jacobian_analytic(body, law);
  const long n = A.rows();
  MatrixXd held = MatrixXd::Zero(n, n);
  held.middleRows(3, 3) = A.middleRows(3, 3);
  held.bottomLeftCorner(n - 6, 6) = A.bottomLeftCorner(n - 6, 6);
  // exp([[F, H], [0, 0]] T) = [[e^{FT}, ∫₀ᵀ e^{Fs} ds H], [0, I]], and z_k+1 = (e^{FT} + ∫e^{Fs}ds H) z_k.
  MatrixXd M = MatrixXd::Zero(2 * n, 2 * n);
  M.topLeftCorner(n, n) = A - held;
  M.topRightCorner(n, n) = held;
  const MatrixXd E = (M * period).exp();
  SampledLinearization lin;
  lin.Phi = E.topLeftCorner(n, n) + E.topRightCorner(n, n);
  lin.Gamma = E.block(0, n, n, 3);  // the held ε columns of ∫e^{Fs}ds H
  lin.spectral_radius = lin.Phi.eigenvalues().cwiseAbs().maxCoeff();
  return lin;
}

std::optional<InertiaInterval> sampled_inertia_interval(const Eigen::Matrix3d& J_shape, const Controller& law,
                                                        double period) {
  const double s0 = make_rigid_body(J_shape).lambda_max;
  const Eigen::Matrix3d unit = J_shape / s0;
  auto stable = [&](double s) { return linearize_sampled(make_rigid_body(s * unit), law, period).stable(); };
  if (!stable(s0)) return std::nullopt;
  // From the stable s0 outwards by factors of 2 to the first unstable scale, then bisect.
  auto edge = [&](double factor, double limit) -> std::optional<double> {
    double in = s0, out = s0;
    while (stable(out)) {
      in = out;
      out *= factor;
      if (factor > 1 ? out > limit : out < limit) return std::nullopt;
    }
    while (std::abs(out - in) > 1e-10 * out) {
      const double mid = 0.5 * (in + out);
      (stable(mid) ? in : out) = mid;
    }
    return 0.5 * (in + out);
  };
  return InertiaInterval{edge(0.5, 1e-3), edge(2, 1e6)};
}

double noise_rms_angle(const SampledLinearization& lin, double noise) {
  KANEDYN_THROW_UNLESS(lin.stable(), "spectral radius ", lin.spectral_radius);
  const long n = lin.Phi.rows();
  const MatrixXd Q = lin.Gamma * (0.25 * noise * noise) * lin.Gamma.transpose();
  // vec(P) = (I - Φ ⊗ Φ)⁻¹ vec(Q): n² unknowns (144 for the PI), solved directly.
  const MatrixXd K = MatrixXd::Identity(n * n, n * n) - Eigen::kroneckerProduct(lin.Phi, lin.Phi).eval();
  const Eigen::VectorXd p = K.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(Q.data(), n * n));
  const Eigen::Map<const MatrixXd> P(p.data(), n, n);
  return 2 * std::sqrt(P.topLeftCorner(3, 3).trace());
}

}  // namespace kanedyn::attitude
