// The velocity-free laws cannot read ω: their measurement type has no angular velocity, and they
// cannot be called with one that has. These are compile-time facts; the static_asserts below
// fail the build if someone adds a rate to AttitudeMeasurement or changes a law's Measurement.
#include "kanedyn/attitude/closed_loop.hpp"

#include <gtest/gtest.h>

#include <type_traits>

using namespace kanedyn::attitude;

namespace {
template <class M>
concept HasRate = requires(M m) {
  m.w_NB_B;
};
template <class Law, class M>
concept AcceptsMeasurement = requires(Law l, M m, ControllerState s) {
  evaluate(l, m, s);
};
}  // namespace

static_assert(!HasRate<AttitudeMeasurement>, "a velocity-free measurement must not carry ω");
static_assert(HasRate<FullStateMeasurement>);
// AttitudeMeasurement is exactly {t, q}: nothing can be smuggled in beside them.
static_assert(sizeof(AttitudeMeasurement) == sizeof(double) + sizeof(Quaternion));
static_assert(std::is_same_v<VelocityFreePd::Measurement, AttitudeMeasurement>);
static_assert(std::is_same_v<VelocityFreePi::Measurement, AttitudeMeasurement>);
static_assert(std::is_same_v<VelocityFreePiBounded::Measurement, AttitudeMeasurement>);
static_assert(std::is_same_v<FullStatePd::Measurement, FullStateMeasurement>);
static_assert(std::is_same_v<FullStatePid::Measurement, FullStateMeasurement>);
// No conversion from a full-state measurement into a velocity-free law's input, and no overload
// of evaluate() that hands a velocity-free law the full state.
static_assert(!std::is_convertible_v<FullStateMeasurement, AttitudeMeasurement>);
static_assert(!AcceptsMeasurement<VelocityFreePd, FullStateMeasurement>);
static_assert(!AcceptsMeasurement<VelocityFreePi, FullStateMeasurement>);
static_assert(AcceptsMeasurement<VelocityFreePi, AttitudeMeasurement>);
static_assert(!AcceptsMeasurement<VelocityFreePiBounded, FullStateMeasurement>);
static_assert(AcceptsMeasurement<VelocityFreePiBounded, AttitudeMeasurement>);
static_assert(!AcceptsMeasurement<FullStatePd, AttitudeMeasurement>);  // and a PD cannot run without ω
// measure<Law> builds exactly the law's measurement from the true state.
static_assert(
    std::is_same_v<decltype(measure<VelocityFreePi>(0.0, Quaternion{}, Eigen::Vector3d{})), AttitudeMeasurement>);
static_assert(std::is_same_v<decltype(measure<VelocityFreePiBounded>(0.0, Quaternion{}, Eigen::Vector3d{})),
                             AttitudeMeasurement>);

TEST(MeasurementTypes, VelocityFreeTorqueDoesNotDependOnRate) {
  // The runtime consequence: two closed-loop states that differ only in ω give the same torque and
  // the same controller-state rates for laws 3, 4 and 5 (ξ = (1, 2, 3) lies
  // beyond law 5's bound, so its projection is active and still rate-free), and different torques for laws 1 and 2.
  const Plant plant{make_rigid_body(Eigen::Vector3d(10, 12, 14).asDiagonal()), {}, std::nullopt};
  PlantWorkspace ws(plant);
  const Quaternion q = from_axis_angle(Eigen::Vector3d(1, -1, 2), 0.8);
  const ControllerState c{Eigen::Vector3d(0.1, 0.2, -0.3), Eigen::Vector3d(1, 2, 3)};
  const StateVector a = pack(q, Eigen::Vector3d(0.1, 0.2, 0.3), c), b = pack(q, Eigen::Vector3d(-5, 7, 1), c);
  const Controller laws[] = {FullStatePd{1, 10}, FullStatePid{1, 10, 0.1}, VelocityFreePd{1, 10, 1, 1},
                             VelocityFreePi{1, 10, 0.05, 1, 1}, VelocityFreePiBounded{1, 10, 0.05, 1, 1, 0.5}};
  for (const Controller& law : laws) {
    const auto ea = std::visit([&](const auto& l) { return closed_loop(plant, l, 0.0, a, ws); }, law);
    const auto eb = std::visit([&](const auto& l) { return closed_loop(plant, l, 0.0, b, ws); }, law);
    if (has_filter(law)) {
      EXPECT_EQ(ea.u_B, eb.u_B) << type_name(law);
      EXPECT_EQ(ea.rate.tail<6>(), eb.rate.tail<6>()) << type_name(law);
    } else {
      EXPECT_GT((ea.u_B - eb.u_B).norm(), 1) << type_name(law);
    }
  }
}
