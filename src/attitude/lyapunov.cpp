#include "kanedyn/attitude/lyapunov.hpp"

#include <limits>

namespace kanedyn::attitude {

namespace {
Eigen::Vector3d filter_output(const VelocityFreePd& law, const StateVector& s) {
  return s.segment<3>(slot::x) + law.b * s.segment<3>(slot::eps);
}
}  // namespace

double lyapunov(const RigidBody& body, const VelocityFreePd& law, const StateVector& s) {
  const Eigen::Vector3d w = s.segment<3>(slot::w);
  return 0.5 * w.dot(body.J_B * w) + 2 * law.kp * (1 - s[slot::eta]) +
         law.kd / (2 * law.b) * filter_output(law, s).squaredNorm();
}

double lyapunov_rate(const VelocityFreePd& law, const StateVector& s) {
  return -law.kd * law.a / law.b * filter_output(law, s).squaredNorm();
}

LyapunovCheck check_lyapunov(const RigidBody& body, const VelocityFreePd& law, const Trajectory& run,
                             double tolerance) {
  LyapunovCheck c{{}, -std::numeric_limits<double>::infinity(), true};
  c.V.reserve(run.samples.size());
  for (const Sample& smp : run.samples) {
    c.V.push_back(lyapunov(body, law, smp.s));
    if (c.V.size() > 1) c.max_increase = std::max(c.max_increase, c.V.back() - c.V[c.V.size() - 2]);
  }
  c.nonincreasing = c.max_increase <= tolerance;
  return c;
}

}  // namespace kanedyn::attitude
