// The slider-crank of examples/slider_crank.yaml: crank and connecting rod are rigid bodies with
// central inertia, the rod described by absolute coordinates (x2, y2, q2) and closed by four pin
// constraints; the slider strikes a stop.
#include "../support/mechanics.hpp"

namespace kanedyn::mech {
namespace {

using impulse::Method;

// Quantities are O(1) (speeds up to 4, impulse ~9, KE ~2) and cond(T) = 6 (printed by the CLI):
// different operation sequences for the same number agree to ~1e-14; 1e-12 leaves margin.
constexpr double kRoundoff = 1e-12;
constexpr double kMethods = 1e-10;  // the figure for the two methods (actual ~1e-15)

class SliderCrank : public ::testing::Test {
 protected:
  Solved s{load_example("slider_crank.yaml")};
};

TEST_F(SliderCrank, LoopClosesAtTheState) {
  // sin q2 = -L1 sin q1 / L2 (rod end B on the x axis), x3 = L1 cos q1 + L2 cos q2.
  const double L1 = s.p("L1"), L2 = s.p("L2"), q1 = s.q("q1");
  const double q2 = std::asin(-L1 * std::sin(q1) / L2);
  EXPECT_NEAR(s.q("q2"), q2, 1e-12);  // Newton converges to 1e-13 in |f| with O(1) Jacobian
  EXPECT_NEAR(s.q("x3"), L1 * std::cos(q1) + L2 * std::cos(q2), 1e-12);
}

TEST_F(SliderCrank, MatchesOneDegreeOfFreedomClosedForm) {
  // One degree of freedom, crank speed u1 = q1'. With k2 = dq2/dq1 = -L1 cos q1 / (L2 cos q2):
  //   v_G1 = (L1/2)(-s1, c1) u1,  v_G2 = [L1 (-s1, c1) + (L2/2)(-s2, c2) k2] u1,
  //   x3' = (-L1 s1 - L2 s2 k2) u1 = k3 u1,
  // generalized mass M = m1 L1^2/4 + I1 + m2 |dG2|^2 + I2 k2^2 + m3 k3^2 (I = m L^2/12).
  // The stop gives the generalized impulse -lambda k3: M (u1' - u1) = -lambda k3. Since the
  // mechanism is scleronomic with one speed, every speed is proportional to u1 and Newton's law
  // x3'(after) = -e x3'(before) makes all speeds scale by -e; then lambda = (1 + e) M u1 / k3 and
  // the kinetic energy scales by e^2.
  const double L1 = s.p("L1"), L2 = s.p("L2"), m1 = s.p("m1"), m2 = s.p("m2"), m3 = s.p("m3");
  const double q1 = s.q("q1"), q2 = s.q("q2"), e = 0.5;
  const double s1 = std::sin(q1), c1 = std::cos(q1), s2 = std::sin(q2), c2 = std::cos(q2);
  const double k2 = -L1 * c1 / (L2 * c2);
  const Eigen::Vector2d dG2 = L1 * Eigen::Vector2d(-s1, c1) + 0.5 * L2 * k2 * Eigen::Vector2d(-s2, c2);
  const double k3 = -L1 * s1 - L2 * s2 * k2;
  const double M =
      m1 * L1 * L1 / 4 + m1 * L1 * L1 / 12 + m2 * dG2.squaredNorm() + m2 * L2 * L2 / 12 * k2 * k2 + m3 * k3 * k3;
  const double u1 = s.u_before("u1");
  ASSERT_DOUBLE_EQ(u1, -4.0);

  EXPECT_NEAR(s.result.kinetic_energy_before, 0.5 * M * u1 * u1, kRoundoff);
  EXPECT_NEAR(s.u_before("u4"), k2 * u1, kRoundoff);
  EXPECT_NEAR(s.u_before("u5"), k3 * u1, kRoundoff);
  EXPECT_LT(max_diff(s.result.u_after, -e * s.result.u_before), kRoundoff);
  EXPECT_NEAR(s.result.impulses[0], (1 + e) * M * u1 / k3, kRoundoff);
  EXPECT_GT(s.result.impulses[0], 0);
  EXPECT_NEAR(s.result.kinetic_energy_after, e * e * s.result.kinetic_energy_before, kRoundoff);
}

TEST_F(SliderCrank, ExitVelocitiesKeepTheLoopClosed) {
  EXPECT_LT(s.result.constraint_residual, kRoundoff);
  // Physically: the rod's ends move with the crank pin and with the slider; the slider stays on
  // the x axis.
  EXPECT_LT((s.v_after("A") - s.v_after("Ar")).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_LT((s.v_after("B") - s.v_after("S")).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_NEAR(s.v_after("S").y(), 0, kRoundoff);
  // And by hand, the time derivatives of the four pin constraints.
  const Eigen::VectorXd& u = s.result.u_after;
  const double L1 = s.p("L1"), L2 = s.p("L2"), q1 = s.q("q1"), q2 = s.q("q2");
  EXPECT_NEAR(u[1] + L2 / 2 * std::sin(q2) * u[3] + L1 * std::sin(q1) * u[0], 0, kRoundoff);
  EXPECT_NEAR(u[2] - L2 / 2 * std::cos(q2) * u[3] - L1 * std::cos(q1) * u[0], 0, kRoundoff);
  EXPECT_NEAR(u[1] - L2 / 2 * std::sin(q2) * u[3] - u[4], 0, kRoundoff);
  EXPECT_NEAR(u[2] + L2 / 2 * std::cos(q2) * u[3], 0, kRoundoff);
  // Newton's law at the stop.
  EXPECT_NEAR(s.v_after("S").x(), -0.5 * s.v_before("S").x(), kRoundoff);
}

TEST_F(SliderCrank, SliderSpeedIndependentGivesSameAnswer) {
  // The crank speed dependent, the slider speed independent (possible away from dead centers).
  const std::string text = variant(
      read_text(example("slider_crank.yaml")),
      {{"dependent: [u2, u3, u4, u5]", "dependent: [u1, u2, u3, u4]"}, {"speeds: {u1: -4.0}", "speeds: {u5: 0.7}"}});
  Solved other(io::load_model_from_string(text, "slider-variant.yaml"), &s.state);
  ASSERT_EQ(other.system->independent(), std::vector<std::size_t>{4});
  EXPECT_LT(max_diff(other.result.u_after, s.result.u_after), kRoundoff);
  EXPECT_NEAR(other.result.impulses[0], s.result.impulses[0], kRoundoff);
}

TEST_F(SliderCrank, MinimalMethodAgrees) {
  Solved mn(with_method(load_example("slider_crank.yaml"), impulse::Method::minimal));
  EXPECT_LT(max_diff(mn.result.u_after, s.result.u_after), kMethods);
  EXPECT_LT(max_diff(mn.result.impulses, s.result.impulses), kMethods);
}

TEST_F(SliderCrank, ElasticImpactConservesEnergy) {
  Solved el(with_restitution(load_example("slider_crank.yaml"), 1.0));
  EXPECT_NEAR(el.result.kinetic_energy_after, el.result.kinetic_energy_before,
              kRoundoff * el.result.kinetic_energy_before);
  EXPECT_LT(max_diff(el.result.u_after, -el.result.u_before), kRoundoff);
}

}  // namespace
}  // namespace kanedyn::mech
