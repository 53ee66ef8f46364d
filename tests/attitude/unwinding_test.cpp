// Unwinding: the velocity-free laws regulate q to η = +1, not to the attitude (η = ±1). A body
// starting 10° short of the target the long way round (350° about an axis, η(0) = cos 175° < 0)
// turns through 350°, not 10°; the same body at 10° (η(0) > 0) turns 10°.
#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace kanedyn::attitude;
using Eigen::Vector3d;

TEST(Unwinding, FromThreeHundredFiftyDegreesTheLawsTurnTheLongWay) {
  const Plant plant{make_rigid_body(Eigen::Vector3d(20, 17, 15).asDiagonal()), {}, std::nullopt};
  PlantWorkspace ws(plant);
  constexpr double deg = std::numbers::pi / 180;
  for (const Controller& law :
       {Controller{VelocityFreePd{1, 10, 1, 1}}, Controller{VelocityFreePiBounded{1, 10, 0.05, 1, 1, 2}},
        Controller{FullStatePd{1, 10}}}) {
    for (const double start : {10.0, 350.0}) {
      const Quaternion q0 = from_axis_angle(Vector3d(1, 2, -1), start * deg);
      const Trajectory run =
          simulate(plant, law, initial_state(law, q0, Vector3d::Zero()), {Method::rk4, 1500, 0.05, 0, 1}, ws);
      const Metrics m = compute_metrics(run, {});
      ASSERT_TRUE(m.converged()) << type_name(law) << " " << start;
      EXPECT_EQ(m.started_negative, start > 180);
      // Settled within 0.5° of the target (η → +1): the turn is the start angle to that band.
      EXPECT_NEAR(m.angle_travelled_deg, start, 0.5) << type_name(law) << " " << start;
      EXPECT_GT(run.samples.back().s[slot::eta], 0);
    }
  }
}

TEST(Unwinding, MonteCarloCountsTheLongTurns) {
  // Attitudes uniform on SO(3): about half the cases start with η < 0, and a law converging to
  // η = +1 turns more than 180° in every one of those (the turn is 2 acos η(0) > 180°).
  MonteCarloSpec spec;
  spec.runs = 16;
  spec.principal_moments = {10, 30};
  const Plant base{make_rigid_body(Eigen::Matrix3d::Identity()), {}, std::nullopt};
  const auto samples =
      monte_carlo(base, VelocityFreePd{1, 10, 1, 1}, {Method::rk4, 1500, 0.1, 0, 1.5}, {}, spec, nullptr);
  const MonteCarloStats s = statistics(samples);
  ASSERT_EQ(s.converged, 16);
  long negative = 0;
  for (long k = 0; k < spec.runs; ++k) negative += random_case(spec, k).q0_NB.eta < 0;
  EXPECT_GT(negative, 0);
  EXPECT_EQ(s.started_negative, negative);
  EXPECT_EQ(s.unwound, negative);
  EXPECT_GT(s.travelled_max_deg, 180);
}
