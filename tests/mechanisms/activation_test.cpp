// Sudden activation of constraints: the elbow of examples/joint_lock.yaml locks (holonomic
// q2 - qlock, or its velocity form u2 = 0 as a nonholonomic constraint), and the knife edge of the
// Chaplygin sled of examples/sled_knife_edge.yaml bites (nonholonomic u2 + a u3 = 0).
#include "../support/mechanics.hpp"

namespace kanedyn::mech {
namespace {

using impulse::Method;

// O(1) speeds, momenta and inertias; cond(T) = 3 (lock) and 7 (sled): round-off ~1e-15, so 1e-12
// leaves three orders of magnitude.
constexpr double kRoundoff = 1e-12;
constexpr double kMethods = 1e-10;  // the issue's figure for the two methods

double cross_z(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return a.x() * b.y() - a.y() * b.x(); }

class JointLock : public ::testing::Test {
 protected:
  Solved s{load_example("joint_lock.yaml")};

  // Hand kinematics: G1 = (L1/2)(s1, -c1), E = L1 (s1, -c1), G2 = E + (L2/2)(s12, -c12);
  // bar 1 turns at u1, bar 2 at u1 + u2.
  struct Hand {
    double m1, m2, I1, I2;
    Eigen::Vector3d G1, E, G2, a1, a2;  // a = d(position)/d(angle) directions
    double H_O(const Eigen::VectorXd& u) const {
      const Eigen::Vector3d v1 = G1.norm() * a1 * u[0];
      const Eigen::Vector3d v2 = E.norm() * a1 * u[0] + (G2 - E).norm() * a2 * (u[0] + u[1]);
      return I1 * u[0] + m1 * cross_z(G1, v1) + I2 * (u[0] + u[1]) + m2 * cross_z(G2, v2);
    }
    // Angular momentum of bar 2 alone about the elbow E.
    double H2_E(const Eigen::VectorXd& u) const {
      const Eigen::Vector3d v2 = E.norm() * a1 * u[0] + (G2 - E).norm() * a2 * (u[0] + u[1]);
      return I2 * (u[0] + u[1]) + m2 * cross_z(G2 - E, v2);
    }
    double I_O_locked() const { return I1 + m1 * G1.squaredNorm() + I2 + m2 * G2.squaredNorm(); }
  };
  Hand hand() const {
    const double L1 = s.p("L1"), L2 = s.p("L2"), q1 = s.q("q1"), q12 = s.q("q1") + s.q("q2");
    Hand h;
    h.m1 = s.p("m1");
    h.m2 = s.p("m2");
    h.I1 = h.m1 * L1 * L1 / 12;
    h.I2 = h.m2 * L2 * L2 / 12;
    h.G1 = L1 / 2 * Eigen::Vector3d(std::sin(q1), -std::cos(q1), 0);
    h.E = 2 * h.G1;
    h.G2 = h.E + L2 / 2 * Eigen::Vector3d(std::sin(q12), -std::cos(q12), 0);
    h.a1 = Eigen::Vector3d(std::cos(q1), std::sin(q1), 0);
    h.a2 = Eigen::Vector3d(std::cos(q12), std::sin(q12), 0);
    return h;
  }
};

TEST_F(JointLock, LockedPairTurnsWithTheAngularMomentumItHad) {
  // The pivot reaction at O has no moment about O, and the lock's torque impulse acts and reacts
  // inside the pair: H_O is conserved. Locked, both bars turn at Omega with H_O = I_O Omega,
  // I_O = sum (I_c + m |OG|^2) of the locked shape.
  const Hand h = hand();
  const double H = h.H_O(s.result.u_before);
  EXPECT_NEAR(h.H_O(s.result.u_after), H, kRoundoff);
  EXPECT_NEAR(s.u_after("u1"), H / h.I_O_locked(), kRoundoff);
  EXPECT_NEAR(s.u_after("u2"), 0, kRoundoff);
  // The same from the engine's point velocities and the bodies' central inertia (bars turn at
  // u1 and u1 + u2 about z).
  auto H_engine = [&](const Eigen::VectorXd& u) {
    return h.I1 * u[0] + h.m1 * cross_z(h.G1, s.velocity("G1", u)) + h.I2 * (u[0] + u[1]) +
           h.m2 * cross_z(h.G2, s.velocity("G2", u));
  };
  EXPECT_NEAR(H_engine(s.result.u_after), H_engine(s.result.u_before), kRoundoff);
  EXPECT_NEAR(H_engine(s.result.u_before), H, kRoundoff);
  // A plastic event: energy is lost (the elbow was moving at 3 rad/s).
  EXPECT_GT(s.result.kinetic_energy_before - s.result.kinetic_energy_after, 0.1);
}

TEST_F(JointLock, ConstraintImpulseIsTheTorqueImpulseOnBarTwo) {
  // The elbow pin's force impulse passes through E, so the change of bar 2's angular momentum
  // about E is the lock's torque impulse: the multiplier of the row u2 = 0.
  const Hand h = hand();
  ASSERT_EQ(s.result.constraint_impulses.size(), 1);
  EXPECT_NEAR(s.result.constraint_impulses[0], h.H2_E(s.result.u_after) - h.H2_E(s.result.u_before), kRoundoff);
  EXPECT_LT(s.result.constraint_impulses[0], 0);  // it stops an opening elbow
}

TEST_F(JointLock, ExitSpeedsSatisfyTheLock) {
  EXPECT_LT(s.result.constraint_residual, kRoundoff);
  EXPECT_NEAR(s.result.u_after[1], 0, kRoundoff);  // d/dt (q2 - qlock) = u2, by hand
  // The bars now move as one body: the velocity of G2 is that of a point of bar 1's rigid
  // extension turning at u1 about O.
  const Hand h = hand();
  const Eigen::Vector3d v = s.u_after("u1") * Eigen::Vector3d::UnitZ().cross(h.G2);
  EXPECT_LT((s.v_after("G2") - v).cwiseAbs().maxCoeff(), kRoundoff);
}

TEST_F(JointLock, VelocityFormAsNonholonomicGivesSameAnswer) {
  const std::string text =
      variant(read_text(example("joint_lock.yaml")), {{"holonomic:\n      - {name: lock, expr: \"q2 - qlock\"}",
                                                       "nonholonomic:\n      - {name: lock, expr: \"u2\"}"}});
  Solved nh(io::load_model_from_string(text, "lock-nonholonomic.yaml"));
  for (const auto& row : nh.problem->activated()) EXPECT_FALSE(row.f) << row.name << " is holonomic";
  EXPECT_LT(max_diff(nh.result.u_after, s.result.u_after), kRoundoff);
  EXPECT_LT(max_diff(nh.result.constraint_impulses, s.result.constraint_impulses), kRoundoff);
}

TEST_F(JointLock, MinimalMethodAgrees) {
  Solved mn(with_method(load_example("joint_lock.yaml"), impulse::Method::minimal));
  EXPECT_LT(max_diff(mn.result.u_after, s.result.u_after), kMethods);
}

TEST_F(JointLock, LockCannotEngageWhereItDoesNotHold) {
  // --set q2=0.6 while qlock = 0.5: the activated holonomic constraint is violated at the state.
  try {
    Solved bad(load_example("joint_lock.yaml", {{"q2", 0.6}}));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("lock"), std::string::npos) << e.what();
  }
}

// The same two bars, free in the plane (no pivot): the lock's impulse is internal, so the total
// linear momentum and the angular momentum about any fixed point are conserved exactly.
const char* kFreeBars = R"(
kanedyn: 1
name: two free bars whose joint locks
parameters: {L1: 1.0, L2: 0.7, m1: 2.0, m2: 1.2, qlock: 0.5}
coordinates: [x, y, q1, q2]            # speeds omitted: u1..u4 = x', y', q1', q2'
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: q2}}
points:
  O:  {fixed_in: N}
  G1: {from: O, position: [x, y, 0], frame: N}
  E:  {from: G1, position: [0, -L1/2, 0], frame: A}
  G2: {from: E, position: [0, -L2/2, 0], frame: B}
bodies:
  bar1: {frame: A, mass_center: G1, mass: m1, inertia: [m1*L1^2/12, 1e-4, m1*L1^2/12, 0, 0, 0]}
  bar2: {frame: B, mass_center: G2, mass: m2, inertia: [m2*L2^2/12, 1e-4, m2*L2^2/12, 0, 0, 0]}
state:
  coordinates: {x: 0.3, y: 0.2, q1: 0.2, q2: 0.5}
  speeds: {u1: 0.4, u2: -0.7, u3: 1.0, u4: 3.0}
impulse:
  activate:
    holonomic: [{name: lock, expr: "q2 - qlock"}]
    dependent: [u4]
)";

TEST(FreeBars, LockConservesLinearAndAngularMomentum) {
  Solved s(io::load_model_from_string(kFreeBars, "free-bars.yaml"));
  const double L1 = s.p("L1"), L2 = s.p("L2"), m1 = s.p("m1"), m2 = s.p("m2");
  const double I1 = m1 * L1 * L1 / 12, I2 = m2 * L2 * L2 / 12, q1 = s.q("q1"), q12 = q1 + s.q("q2");
  const Eigen::Vector3d G1(s.q("x"), s.q("y"), 0);
  const Eigen::Vector3d G2 = G1 + L1 / 2 * Eigen::Vector3d(std::sin(q1), -std::cos(q1), 0) +
                             L2 / 2 * Eigen::Vector3d(std::sin(q12), -std::cos(q12), 0);
  auto p = [&](const Eigen::VectorXd& u) {
    return Eigen::Vector3d(m1 * s.velocity("G1", u) + m2 * s.velocity("G2", u));
  };
  // About the fixed origin O of N; bar 1 turns at u3, bar 2 at u3 + u4.
  auto H_O = [&](const Eigen::VectorXd& u) {
    return I1 * u[2] + m1 * cross_z(G1, s.velocity("G1", u)) + I2 * (u[2] + u[3]) +
           m2 * cross_z(G2, s.velocity("G2", u));
  };
  const Eigen::VectorXd &u1 = s.result.u_before, &u2 = s.result.u_after;
  EXPECT_LT((p(u2) - p(u1)).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_NEAR(H_O(u2), H_O(u1), kRoundoff);
  EXPECT_NEAR(u2[3], 0, kRoundoff);  // locked
  EXPECT_LT(s.result.constraint_residual, kRoundoff);
  // The bars' own momenta did change (the conservation is not vacuous).
  EXPECT_GT((m1 * (s.velocity("G1", u2) - s.velocity("G1", u1))).norm(), 0.1);
  Solved mn(with_method(io::load_model_from_string(kFreeBars, "free-bars.yaml"), impulse::Method::minimal));
  EXPECT_LT(max_diff(mn.result.u_after, u2), kMethods);
}

class Sled : public ::testing::Test {
 protected:
  Solved s{load_example("sled_knife_edge.yaml")};
};

TEST_F(Sled, MatchesClosedForm) {
  // The edge's impulse lambda b2 at K = G + a b1: m du2 = lambda, I du3 = a lambda (a b1 x b2 =
  // a k), du1 = 0. The constraint after, u2 + a u3 = 0, gives lambda = -s / (1/m + a^2/I) with
  // s = u2 + a u3 before; the energy lost is lambda^2 (1/m + a^2/I) / 2 = s^2 / (2 (1/m + a^2/I)).
  const double m = s.p("m"), I = s.p("Izz"), a = s.p("a");
  const double u1 = s.u_before("u1"), u2 = s.u_before("u2"), u3 = s.u_before("u3");
  const double k = 1 / m + a * a / I, sr = u2 + a * u3, lambda = -sr / k;
  EXPECT_NEAR(s.u_after("u1"), u1, kRoundoff);
  EXPECT_NEAR(s.u_after("u2"), u2 + lambda / m, kRoundoff);
  EXPECT_NEAR(s.u_after("u3"), u3 + a * lambda / I, kRoundoff);
  ASSERT_EQ(s.result.constraint_impulses.size(), 1);
  EXPECT_NEAR(s.result.constraint_impulses[0], lambda, kRoundoff);
  EXPECT_NEAR(s.result.kinetic_energy_before - s.result.kinetic_energy_after, sr * sr / (2 * k), kRoundoff);
}

TEST_F(Sled, MomentumChangesOnlyAcrossTheBlade) {
  // A free body before; the only impulse is the edge's, along b2 at K. In N: m dv_G = lambda b2
  // (nothing along the blade b1), and the angular momentum about K is conserved.
  const double m = s.p("m"), I = s.p("Izz"), a = s.p("a"), th = s.q("theta");
  const Eigen::Vector3d b1(std::cos(th), std::sin(th), 0), b2(-std::sin(th), std::cos(th), 0);
  const Eigen::Vector3d dp = m * (s.v_after("G") - s.v_before("G"));
  EXPECT_NEAR(dp.dot(b1), 0, kRoundoff);
  EXPECT_NEAR(dp.dot(b2), s.result.constraint_impulses[0], kRoundoff);
  EXPECT_GT(std::abs(dp.dot(b2)), 0.1);  // something happened
  auto H_K = [&](const Eigen::VectorXd& u, const Eigen::Vector3d& vG) { return I * u[2] + m * cross_z(-a * b1, vG); };
  EXPECT_NEAR(H_K(s.result.u_after, s.v_after("G")), H_K(s.result.u_before, s.v_before("G")), kRoundoff);
  // The motion-variable speeds are what they say: u1, u2 = v_G . b1, v_G . b2.
  EXPECT_NEAR(s.v_after("G").dot(b1), s.u_after("u1"), kRoundoff);
  EXPECT_NEAR(s.v_after("G").dot(b2), s.u_after("u2"), kRoundoff);
}

TEST_F(Sled, KnifeEdgeHoldsAfter) {
  EXPECT_LT(s.result.constraint_residual, kRoundoff);
  // Independently: K's velocity has no component across the blade.
  const double th = s.q("theta");
  const Eigen::Vector3d b2(-std::sin(th), std::cos(th), 0);
  EXPECT_NEAR(s.v_after("K").dot(b2), 0, kRoundoff);
  EXPECT_GT(std::abs(s.v_before("K").dot(b2)), 0.1);  // it did slide before
}

TEST_F(Sled, OtherDependentSpeedGivesSameAnswer) {
  const std::string text =
      variant(read_text(example("sled_knife_edge.yaml")), {{"dependent: [u2]", "dependent: [u3]"}});
  Solved other(io::load_model_from_string(text, "sled-variant.yaml"));
  ASSERT_NE(other.problem->after().dependent, s.problem->after().dependent);
  EXPECT_LT(max_diff(other.result.u_after, s.result.u_after), kRoundoff);
  EXPECT_LT(max_diff(other.result.constraint_impulses, s.result.constraint_impulses), kRoundoff);
}

TEST_F(Sled, MinimalMethodAgrees) {
  Solved mn(with_method(load_example("sled_knife_edge.yaml"), impulse::Method::minimal));
  EXPECT_LT(max_diff(mn.result.u_after, s.result.u_after), kMethods);
  EXPECT_LT(max_diff(mn.result.constraint_impulses, s.result.constraint_impulses), kMethods);
}

}  // namespace
}  // namespace kanedyn::mech
