// Pendulums striking a wall: a single pendulum (closed form), the double pendulum of
// examples/double_pendulum_wall.yaml (relative angles, closed form from its hand-derived mass
// matrix) and the same pendulum in Cartesian coordinates with two rod constraints
// (examples/double_pendulum_cartesian.yaml), which must give the bobs the same velocities.
#include "../support/mechanics.hpp"

namespace kanedyn::mech {
namespace {

using impulse::Method;

// Tolerances. The speeds and impulses here are O(1) and the linear systems have condition numbers
// of at most ~1e2 (cond(T) = 20 for the angle model, 2 for the Cartesian one; printed by the CLI),
// so two computations of the same quantity by different sequences of floating-point operations
// agree to ~1e2 * 1e-16 * (a few) ~ 1e-13. kRoundoff = 1e-12 leaves an order of magnitude.
constexpr double kRoundoff = 1e-12;
// Between different models of the same mechanism (Cartesian vs angles) the state of the Cartesian
// model comes from Newton on its rod constraints (stopped at |f| <= 1e-13 relative), so positions
// agree to ~1e-13 and exit velocities to cond * 1e-13 ~ 1e-12; the issue's acceptance figure
// for such comparisons is 1e-10, used here.
constexpr double kModels = 1e-10;
// The two methods (nonminimal T of size nu, minimal Q~ of size p) solve different linear systems;
// the issue asks for agreement to 1e-10 (actual differences are ~1e-15).
constexpr double kMethods = 1e-10;

const char* kSinglePendulum = R"(
kanedyn: 1
name: single pendulum at a wall
parameters: {L: 1.3, m: 2.0}
coordinates: [q]
speeds: {u: q'}
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q}}
points:
  O: {fixed_in: N}
  P: {from: O, position: [0, -L, 0], frame: A}
  W: {from: O, position: [0.3, -1.2, 0], frame: N}
particles:
  P: {mass: m}
state:
  coordinates: {q: 0.25}
  speeds: {u: 2.0}
impulse:
  impacts:
    - {name: wall, points: [P, W], normal: [-1, 0, 0], restitution: 0.6}
)";

TEST(SinglePendulum, ExitSpeedIsMinusETimesEntry) {
  // One degree of freedom: the bob's normal speed is L cos q * u, so Newton's law
  // v_n(after) = -e v_n(before) gives u(after) = -e u(before). The impulse: the generalized
  // impulse of -lambda i at P is -lambda L cos q, and m L^2 (u2 - u1) = -lambda L cos q, so
  // lambda = (1 + e) m L u1 / cos q.
  Solved s(io::load_model_from_string(kSinglePendulum, "single.yaml"));
  const double e = 0.6, u1 = 2.0, q = 0.25, m = 2.0, L = 1.3;
  EXPECT_NEAR(s.u_after("u"), -e * u1, kRoundoff);
  ASSERT_EQ(s.result.impulses.size(), 1);
  EXPECT_NEAR(s.result.impulses[0], (1 + e) * m * L * u1 / std::cos(q), kRoundoff);
  // Energy: (1 DOF) KE scales by e^2.
  EXPECT_NEAR(s.result.kinetic_energy_after, e * e * s.result.kinetic_energy_before, kRoundoff);
}

// The double pendulum by hand: P1 = L1 (s1, -c1), P2 = P1 + L2 (s12, -c12), u = (q1', q2').
struct HandDoublePendulum {
  Eigen::Matrix<double, 2, 2> J1, J2, M;  // x, y rows of the bob velocities; mass matrix
  HandDoublePendulum(double L1, double L2, double m1, double m2, double q1, double q2) {
    const double c1 = std::cos(q1), s1 = std::sin(q1), c12 = std::cos(q1 + q2), s12 = std::sin(q1 + q2);
    J1 << L1 * c1, 0, L1 * s1, 0;
    J2 << L1 * c1 + L2 * c12, L2 * c12, L1 * s1 + L2 * s12, L2 * s12;
    M = m1 * J1.transpose() * J1 + m2 * J2.transpose() * J2;
  }
};

class DoublePendulumWall : public ::testing::Test {
 protected:
  Solved s{load_example("double_pendulum_wall.yaml")};
};

TEST_F(DoublePendulumWall, MatchesClosedForm) {
  // Impact at P2 along n = i: the generalized impulse is -lambda j^T with j = n^T J2 (row x of J2).
  // M (u2 - u1) = -lambda j^T and j u2 = -e j u1 give
  //   lambda = (1 + e) (j u1) / (j M^-1 j^T),   u2 = u1 - M^-1 j^T lambda.
  HandDoublePendulum h(s.p("L1"), s.p("L2"), s.p("m1"), s.p("m2"), s.q("q1"), s.q("q2"));
  const Eigen::Vector2d u1 = s.result.u_before;
  ASSERT_DOUBLE_EQ(u1[0], 1.2);  // the file's state, read back
  const Eigen::RowVector2d j = h.J2.row(0);
  const double e = 0.7;
  const Eigen::Vector2d Minv_jT = h.M.ldlt().solve(j.transpose());
  const double lambda = (1 + e) * j.dot(u1) / j.dot(Minv_jT);
  const Eigen::Vector2d u2 = u1 - Minv_jT * lambda;
  EXPECT_GT(lambda, 0);
  EXPECT_NEAR(s.result.impulses[0], lambda, kRoundoff);
  EXPECT_LT(max_diff(s.result.u_after, u2), kRoundoff);
  // The engine's point velocities agree with the hand kinematics.
  EXPECT_LT((s.v_after("P2").head<2>() - h.J2 * u2).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_LT((s.v_after("P1").head<2>() - h.J1 * u2).cwiseAbs().maxCoeff(), kRoundoff);
  // Newton's law on the physical velocities, and energy lost (e < 1).
  EXPECT_NEAR(s.v_after("P2").x(), -e * s.v_before("P2").x(), kRoundoff);
  EXPECT_LT(s.result.kinetic_energy_after, s.result.kinetic_energy_before);
  // The mass matrix the engine assembled is the hand one.
  EXPECT_LT((s.ws->kin.Q - h.M).cwiseAbs().maxCoeff(), kRoundoff);
}

TEST_F(DoublePendulumWall, ElasticImpactConservesEnergy) {
  Solved el(with_restitution(load_example("double_pendulum_wall.yaml"), 1.0));
  // KE ~ 5 J; round-off on a sum of O(1) squares: 1e-12 relative.
  EXPECT_NEAR(el.result.kinetic_energy_after, el.result.kinetic_energy_before,
              kRoundoff * el.result.kinetic_energy_before);
  EXPECT_NEAR(el.v_after("P2").x(), -el.v_before("P2").x(), kRoundoff);
  // e = 0.7 loses energy; e = 1 does not: the test above can fail.
  EXPECT_GT(s.result.kinetic_energy_before - s.result.kinetic_energy_after, 0.1);
}

TEST_F(DoublePendulumWall, MinimalMethodAgrees) {
  Solved mn(with_method(load_example("double_pendulum_wall.yaml"), impulse::Method::minimal));
  EXPECT_EQ(mn.result.method, impulse::Method::minimal);
  EXPECT_LT(max_diff(mn.result.u_after, s.result.u_after), kMethods);
  EXPECT_LT(max_diff(mn.result.impulses, s.result.impulses), kMethods);
}

class CartesianPendulum : public ::testing::Test {
 protected:
  Solved angles{load_example("double_pendulum_wall.yaml")};

  // The Cartesian model at exactly the angle model's state: bob x positions and x velocities
  // from the angle model (the y's follow from the rod constraints by Newton, y1', y2' from the
  // constraints), given through --set style overrides.
  io::Overrides same_state() const {
    const double L1 = angles.p("L1"), L2 = angles.p("L2"), q1 = angles.q("q1"), q2 = angles.q("q2");
    const double x1 = L1 * std::sin(q1), x2 = x1 + L2 * std::sin(q1 + q2);
    return {{"x1", x1}, {"x2", x2}, {"u1", angles.v_before("P1").x()}, {"u3", angles.v_before("P2").x()}};
  }
};

TEST_F(CartesianPendulum, SameBobVelocitiesAfterImpact) {
  Solved cart(load_example("double_pendulum_cartesian.yaml", same_state()));
  // Same instant: the bobs coincide and move alike before (checks Newton's branch and y1', y2').
  const double L1 = angles.p("L1"), L2 = angles.p("L2"), q1 = angles.q("q1"), q2 = angles.q("q2");
  EXPECT_NEAR(cart.q("y1"), -L1 * std::cos(q1), kModels);
  EXPECT_NEAR(cart.q("y2"), -L1 * std::cos(q1) - L2 * std::cos(q1 + q2), kModels);
  for (const char* P : {"P1", "P2"}) {
    EXPECT_LT((cart.v_before(P) - angles.v_before(P)).cwiseAbs().maxCoeff(), kModels) << P;
    EXPECT_LT((cart.v_after(P) - angles.v_after(P)).cwiseAbs().maxCoeff(), kModels) << P;
  }
  EXPECT_NEAR(cart.result.impulses[0], angles.result.impulses[0], kModels);
  EXPECT_NEAR(cart.result.kinetic_energy_after, angles.result.kinetic_energy_after, kModels);
  // The exit velocities are not the entry ones (the comparison above is not vacuous).
  EXPECT_GT((angles.v_after("P2") - angles.v_before("P2")).norm(), 1.0);
}

TEST_F(CartesianPendulum, ExitSpeedsSatisfyRodConstraints) {
  Solved cart(load_example("double_pendulum_cartesian.yaml", same_state()));
  EXPECT_LT(cart.result.constraint_residual, kRoundoff);
  // Independently: d/dt of x1^2 + y1^2 - L1^2 and (x2-x1)^2 + (y2-y1)^2 - L2^2, halved.
  const Eigen::VectorXd& u = cart.result.u_after;
  const double x1 = cart.q("x1"), y1 = cart.q("y1"), x2 = cart.q("x2"), y2 = cart.q("y2");
  EXPECT_NEAR(x1 * u[0] + y1 * u[1], 0, kRoundoff);
  EXPECT_NEAR((x2 - x1) * (u[2] - u[0]) + (y2 - y1) * (u[3] - u[1]), 0, kRoundoff);
  // Rod lengths keep: the relative velocity of the bobs is perpendicular to the rod.
  const Eigen::Vector3d rod = Eigen::Vector3d(x2 - x1, y2 - y1, 0);
  EXPECT_NEAR(rod.dot(cart.v_after("P2") - cart.v_after("P1")), 0, kRoundoff);
}

TEST_F(CartesianPendulum, OtherDependentSpeedsGiveSameAnswer) {
  const model::Description base_d = load_example("double_pendulum_cartesian.yaml", same_state());
  Solved base(base_d);
  // x1', x2' dependent instead of y1', y2' (the rods are not vertical, so this is solvable). The
  // variant's state section must then list y1', y2'; its values are unused: the variant starts from
  // the base model's full state.
  const std::string text = variant(read_text(example("double_pendulum_cartesian.yaml")),
                                   {{"dependent: [u2, u4]", "dependent: [u1, u3]"},
                                    {"speeds: {u1: 1.14640379, u3: 2.19070853}", "speeds: {u2: 0, u4: 0}"}});
  Solved other(io::load_model_from_string(text, "cartesian-variant.yaml"), &base.state);
  ASSERT_NE(other.system->dependent(), base.system->dependent());
  EXPECT_LT(max_diff(other.result.u_after, base.result.u_after), kRoundoff);
  EXPECT_NEAR(other.result.impulses[0], base.result.impulses[0], kRoundoff);
  // The T matrices differ (different rows), the answer does not.
  EXPECT_GT((other.result.T - base.result.T).cwiseAbs().maxCoeff(), 0.1);
}

TEST_F(CartesianPendulum, MethodsAgreeAndElasticConservesEnergy) {
  const model::Description d = load_example("double_pendulum_cartesian.yaml", same_state());
  Solved nm(d), mn(with_method(d, impulse::Method::minimal)), el(with_restitution(d, 1.0));
  EXPECT_LT(max_diff(mn.result.u_after, nm.result.u_after), kMethods);
  EXPECT_LT(max_diff(mn.result.impulses, nm.result.impulses), kMethods);
  EXPECT_NEAR(el.result.kinetic_energy_after, el.result.kinetic_energy_before,
              kRoundoff * el.result.kinetic_energy_before);
}

}  // namespace
}  // namespace kanedyn::mech
