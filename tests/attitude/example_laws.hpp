// The laws and inertia of examples/attitude/pi_anti_windup.yaml, shared by the tests of laws 4 and 5.
#pragma once

#include "kanedyn/attitude/controllers.hpp"

namespace kanedyn::attitude::example {
inline const VelocityFreePi kPi{1, 10, 0.05, 1, 1};
inline const VelocityFreePiBounded kBounded{1, 10, 0.05, 1, 1, 2};
inline const Eigen::Matrix3d kShape = (Eigen::Matrix3d() << 20, 1.2, 0.9, 1.2, 17, 1.4, 0.9, 1.4, 15).finished();
}  // namespace kanedyn::attitude::example
