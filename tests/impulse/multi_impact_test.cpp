// Several impacts at once: a rod falling flat strikes the ground with both ends in the same
// instant. The impulse magnitudes are unknowns of one linear system with the exit speeds.
#include "../support/mechanics.hpp"

#include <gtest/gtest.h>

namespace kanedyn {
namespace {

// Planar rod (mass m, length L, central inertia m L^2 / 12 about z), falling at speed v with
// spin w. Both ends touch the ground (y = 0) at the state.
std::string rod(double v, double w, double e) {
  return "kanedyn: 1\nparameters: {m: 2.0, L: 1.5}\ncoordinates: [x, y, th]\nframes:\n  N: inertial\n"
         "  B: {parent: N, rotation: {axis: [0, 0, 1], angle: th}}\npoints:\n  O: {fixed_in: N}\n"
         "  C: {from: O, position: [x, y, 0], frame: N}\n  A: {from: C, position: [-L/2, 0, 0], frame: B}\n"
         "  Z: {from: C, position: [L/2, 0, 0], frame: B}\n  GA: {from: O, position: [-0.75, 0, 0], frame: N}\n"
         "  GZ: {from: O, position: [0.75, 0, 0], frame: N}\nbodies:\n"
         "  rod: {frame: B, mass_center: C, mass: m, inertia: [0.001, m*L^2/12, m*L^2/12, 0, 0, 0]}\n"
         "state:\n  coordinates: {x: 0, y: 0, th: 0}\n  speeds: {u1: 0, u2: " +
         std::to_string(-v) + ", u3: " + std::to_string(w) +
         "}\nimpulse:\n  impacts:\n"
         "    - {name: left, points: [A, GA], normal: [0, 1, 0], restitution: " +
         std::to_string(e) +
         "}\n"
         "    - {name: right, points: [Z, GZ], normal: [0, 1, 0], restitution: " +
         std::to_string(e) + "}\n";
}

TEST(SimultaneousImpacts, RodFallingFlatBouncesWithoutSpin) {
  // No spin: by symmetry each end takes half of the momentum change m (1 + e) v.
  const mech::Solved s(io::load_model_from_string(rod(3.0, 0.0, 0.5), "rod.yaml"));
  EXPECT_NEAR(s.result.impulses[0], 2.0 * 1.5 * 3.0 / 2, 1e-12);
  EXPECT_NEAR(s.result.impulses[1], 2.0 * 1.5 * 3.0 / 2, 1e-12);
  EXPECT_NEAR(s.result.u_after[1], 0.5 * 3.0, 1e-12);  // y' = e v upward
  EXPECT_NEAR(s.result.u_after[2], 0.0, 1e-12);
}

TEST(SimultaneousImpacts, SpinningRodObeysNewtonsLawAtBothEnds) {
  // With spin w the ends approach at v -+ w L/2. Newton's law at each end gives the exit end
  // speeds e (v -+ w L/2) upward, so y' = e v and th' = -e w; the impulses follow from momentum:
  // lambda_l + lambda_r = m (1 + e) v, (lambda_r - lambda_l) L/2 = I (1 + e) (-w)... with I = m L^2/12.
  const double v = 3.0, w = 1.2, e = 0.6, m = 2.0, L = 1.5, I = m * L * L / 12;
  const mech::Solved s(io::load_model_from_string(rod(v, w, e), "rod.yaml"));
  EXPECT_NEAR(s.result.u_after[1], e * v, 1e-12);
  EXPECT_NEAR(s.result.u_after[2], -e * w, 1e-12);
  const double sum = m * (1 + e) * v, diff = -I * (1 + e) * w / (L / 2);  // right minus left
  EXPECT_NEAR(s.result.impulses[0], (sum - diff) / 2, 1e-12);
  EXPECT_NEAR(s.result.impulses[1], (sum + diff) / 2, 1e-12);
  // Both impulses compressive here (v > w L / 2): no warning.
  EXPECT_TRUE(s.result.warnings.empty());
}

TEST(SimultaneousImpacts, PullingContactIsWarnedAbout) {
  // Spin so fast that one end is separating (w L/2 > v): its impulse comes out negative.
  const mech::Solved s(io::load_model_from_string(rod(0.5, 4.0, 0.5), "rod.yaml"));
  EXPECT_LT(std::min(s.result.impulses[0], s.result.impulses[1]), 0.0);
  ASSERT_FALSE(s.result.warnings.empty());
  EXPECT_NE(s.result.warnings[0].find("negative impulse"), std::string::npos);
}

}  // namespace
}  // namespace kanedyn
