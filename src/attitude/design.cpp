// Stage: the integral-gain limit of laws 4 and 5 (docs/attitude.md, "Gain design").
#include "kanedyn/attitude/design.hpp"

#include "kanedyn/attitude/linearization.hpp"

#include <cmath>

namespace kanedyn::attitude {

double ki_max_closed_form(double kp, double kd, double a, double b, double lambda) {
  const double B = 4 * a * a * lambda - b * kd + 2 * kp;
  return a / 4 * (-B + std::sqrt(B * B + 8 * b * kd * kp));
}

double ki_max_bisection(double kp, double kd, double a, double b, double lambda) {
  const RigidBody body = make_rigid_body(lambda * Eigen::Matrix3d::Identity());
  double lo = 0, hi = a * b * kd / 2;  // stable as ki → 0⁺; unstable for every inertia at a b kd / 2
  while (hi - lo > 1e-12 * hi) {
    const double ki = 0.5 * (lo + hi);
    (linearize(body, VelocityFreePi{kp, kd, ki, a, b}).stable() ? lo : hi) = ki;
  }
  return 0.5 * (lo + hi);
}

}  // namespace kanedyn::attitude
