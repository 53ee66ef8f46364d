// The free rigid body of examples/rigid_body_ground.yaml (body-123 angles, body-frame angular
// velocity components as speeds, full non-diagonal central inertia) whose corner K strikes the
// ground: closed-form solution, momentum invariants computed by hand, the same body described with
// a quaternion and `kinematics:`, and a free rod struck at its end (textbook figures).
#include "../support/mechanics.hpp"

namespace kanedyn::mech {
namespace {

using impulse::Method;

// Speeds O(1), impulse ~2, inertia ~0.3-0.5, cond(T) = 7 (block diag(m, I_B)): round-off on any
// of the quantities compared is ~1e-15; 1e-12 leaves three orders of magnitude.
constexpr double kRoundoff = 1e-12;
constexpr double kMethods = 1e-10;  // the issue's figure for the two methods

// The body by hand from the model's definitions: R_NB = R1(a1) R2(a2) R3(a3) (body-123), speeds
// u1..u3 = velocity of G in N, u4..u6 = angular velocity in B components.
struct HandBody {
  double m;
  Eigen::Matrix3d R, I_B, I_N;
  Eigen::Vector3d r;  // from G to K, N components
  HandBody(const Solved& s) {
    m = s.p("m");
    R = rot(0, s.q("a1")) * rot(1, s.q("a2")) * rot(2, s.q("a3"));
    // [Ixx, Iyy, Izz, Ixy, Iyz, Izx] are matrix entries (Ixy = -int x y dm).
    I_B << s.p("Ixx"), s.p("Ixy"), s.p("Izx"), s.p("Ixy"), s.p("Iyy"), s.p("Iyz"), s.p("Izx"), s.p("Iyz"), s.p("Izz");
    I_N = R * I_B * R.transpose();
    r = R * Eigen::Vector3d(s.p("kx"), s.p("ky"), s.p("kz"));
  }
  Eigen::Vector3d v_G(const Eigen::VectorXd& u) const { return u.head<3>(); }
  Eigen::Vector3d w_N(const Eigen::VectorXd& u) const { return R * u.segment<3>(3); }
  Eigen::Vector3d v_K(const Eigen::VectorXd& u) const { return v_G(u) + w_N(u).cross(r); }
  Eigen::Vector3d p(const Eigen::VectorXd& u) const { return m * v_G(u); }
  // Angular momentum about the point of N where K is at the instant: I w + (G - K) x m v_G.
  Eigen::Vector3d H_K(const Eigen::VectorXd& u) const { return I_N * w_N(u) + (-r).cross(m * v_G(u)); }
  double KE(const Eigen::VectorXd& u) const { return 0.5 * m * v_G(u).squaredNorm() + 0.5 * w_N(u).dot(I_N * w_N(u)); }
};

class RigidBodyGround : public ::testing::Test {
 protected:
  Solved s{load_example("rigid_body_ground.yaml")};
};

TEST_F(RigidBodyGround, MassMatrixIsBlockDiagonalWithTheGivenInertia) {
  // With v_G (N) and w (B components) as speeds, Q = diag(m I3, I_B): checks the inertia
  // convention (products as matrix entries) and the motion-variable speeds.
  HandBody h(s);
  Eigen::MatrixXd Q = Eigen::MatrixXd::Zero(6, 6);
  Q.topLeftCorner<3, 3>() = h.m * Eigen::Matrix3d::Identity();
  Q.bottomRightCorner<3, 3>() = h.I_B;
  EXPECT_LT((s.ws->kin.Q - Q).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_NEAR(s.result.kinetic_energy_before, h.KE(s.result.u_before), kRoundoff);
  // K touches the ground at the state (G was placed so), and the engine's K velocity is the hand one.
  EXPECT_LT((Eigen::Vector3d(s.q("x"), s.q("y"), s.q("z")) + h.r).cwiseAbs().maxCoeff(), 1e-8);  // file: 8 decimals
  EXPECT_LT((s.v_before("K") - h.v_K(s.result.u_before)).cwiseAbs().maxCoeff(), kRoundoff);
}

TEST_F(RigidBodyGround, MatchesClosedForm) {
  // K receives -lambda n (n = -k, so +lambda k). With c = r x n:
  //   dv_G = -lambda n / m,  dw = -lambda I_N^-1 c,  n . dv_K = -lambda (1/m + c . I_N^-1 c),
  // and Newton's law n . v_K(after) = -e n . v_K(before) gives
  //   lambda = (1 + e) (n . v_K(before)) / (1/m + c . I_N^-1 c).
  HandBody h(s);
  const Eigen::Vector3d n(0, 0, -1);
  const double e = 0.8;
  const Eigen::VectorXd& u1 = s.result.u_before;
  const double vn = n.dot(h.v_K(u1));
  ASSERT_GT(vn, 0);  // closing
  const Eigen::Vector3d c = h.r.cross(n), Iinv_c = h.I_N.ldlt().solve(c);
  const double lambda = (1 + e) * vn / (1 / h.m + c.dot(Iinv_c));
  Eigen::VectorXd u2(6);
  u2.head<3>() = h.v_G(u1) - lambda * n / h.m;
  u2.tail<3>() = h.R.transpose() * (h.w_N(u1) - lambda * Iinv_c);
  EXPECT_NEAR(s.result.impulses[0], lambda, kRoundoff);
  EXPECT_LT(max_diff(s.result.u_after, u2), kRoundoff);
  EXPECT_NEAR(n.dot(h.v_K(s.result.u_after)), -e * vn, kRoundoff);
}

TEST_F(RigidBodyGround, MomentumChangesOnlyAlongTheNormal) {
  HandBody h(s);
  const Eigen::VectorXd &u1 = s.result.u_before, &u2 = s.result.u_after;
  const double lambda = s.result.impulses[0];
  // Linear momentum: p(after) - p(before) = lambda k exactly (the only external impulse).
  EXPECT_LT((h.p(u2) - h.p(u1) - lambda * Eigen::Vector3d::UnitZ()).cwiseAbs().maxCoeff(), kRoundoff);
  // Angular momentum about the contact point: the impulse has no moment about it.
  EXPECT_LT((h.H_K(u2) - h.H_K(u1)).cwiseAbs().maxCoeff(), kRoundoff);
  // ... while about G it does change (so the check above is not vacuous).
  EXPECT_GT((h.I_N * (h.w_N(u2) - h.w_N(u1))).norm(), 0.1);
  // KE from the hand formula agrees with the engine's after the impact, and e < 1 loses energy.
  EXPECT_NEAR(s.result.kinetic_energy_after, h.KE(u2), kRoundoff);
  EXPECT_LT(s.result.kinetic_energy_after, s.result.kinetic_energy_before);
}

TEST_F(RigidBodyGround, ElasticImpactConservesEnergyAndMomentumAboutContact) {
  Solved el(with_restitution(load_example("rigid_body_ground.yaml"), 1.0));
  HandBody h(el);
  EXPECT_NEAR(el.result.kinetic_energy_after, el.result.kinetic_energy_before,
              kRoundoff * el.result.kinetic_energy_before);
  EXPECT_NEAR(h.KE(el.result.u_after), h.KE(el.result.u_before), kRoundoff * el.result.kinetic_energy_before);
  EXPECT_LT((h.H_K(el.result.u_after) - h.H_K(el.result.u_before)).cwiseAbs().maxCoeff(), kRoundoff);
}

TEST_F(RigidBodyGround, MinimalMethodAgrees) {
  Solved mn(with_method(load_example("rigid_body_ground.yaml"), impulse::Method::minimal));
  EXPECT_LT(max_diff(mn.result.u_after, s.result.u_after), kMethods);
  EXPECT_LT(max_diff(mn.result.impulses, s.result.impulses), kMethods);
}

// The same body with a unit quaternion (scalar first, Hamilton) and q' = W(q) u with W 7 x 6:
// e' = 1/2 e (x) (0, w_B).
const char* kQuaternionBody = R"(
kanedyn: 1
name: free rigid body, quaternion
parameters: {m: 2.0, Ixx: 0.30, Iyy: 0.40, Izz: 0.50, Ixy: -0.05, Iyz: 0.03, Izx: -0.02,
             kx: 0.3, ky: -0.2, kz: -0.25}
coordinates: [x, y, z, e0, e1, e2, e3]
speeds: [u1, u2, u3, u4, u5, u6]
kinematics:
  x': u1
  y': u2
  z': u3
  e0': "-(e1*u4 + e2*u5 + e3*u6)/2"
  e1': "(e0*u4 - e3*u5 + e2*u6)/2"
  e2': "(e3*u4 + e0*u5 - e1*u6)/2"
  e3': "(-e2*u4 + e1*u5 + e0*u6)/2"
frames:
  N: inertial
  B: {parent: N, rotation: {quaternion: [e0, e1, e2, e3]}}
points:
  O: {fixed_in: N}
  G: {from: O, position: [x, y, z], frame: N}
  K: {from: G, position: [kx, ky, kz], frame: B}
  Ground: {fixed_in: N}
bodies:
  B: {frame: B, mass_center: G, mass: m, inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Izx]}
state:
  coordinates: {x: 0, y: 0, z: 0, e0: 1, e1: 0, e2: 0, e3: 0}
  speeds: {u1: 0, u2: 0, u3: 0, u4: 0, u5: 0, u6: 0}
impulse:
  impacts:
    - {name: ground, points: [K, Ground], normal: [0, 0, 1], restitution: 0.8}
)";

TEST_F(RigidBodyGround, QuaternionDescriptionGivesSameExitSpeeds) {
  // The body-123 orientation as a quaternion: R1(a1) R2(a2) R3(a3) = rotation of qx qy qz.
  const Eigen::Quaterniond e = Eigen::Quaterniond(Eigen::AngleAxisd(s.q("a1"), Eigen::Vector3d::UnitX())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(s.q("a2"), Eigen::Vector3d::UnitY())) *
                               Eigen::Quaterniond(Eigen::AngleAxisd(s.q("a3"), Eigen::Vector3d::UnitZ()));
  io::Overrides o{{"x", s.q("x")}, {"y", s.q("y")}, {"z", s.q("z")}, {"e0", e.w()},
                  {"e1", e.x()},   {"e2", e.y()},   {"e3", e.z()}};
  for (int i = 0; i < 6; ++i) o.emplace_back("u" + std::to_string(i + 1), s.result.u_before[i]);
  Solved quat(io::load_model_from_string(kQuaternionBody, "quaternion.yaml", o));
  ASSERT_EQ(quat.system->nq(), 7u);
  ASSERT_EQ(quat.system->nu(), 6u);
  // Same physical state before (K's velocity), same speeds after. The quaternion from trig has unit
  // norm to 1e-16, so the two descriptions agree to round-off; kRoundoff again.
  EXPECT_LT((quat.v_before("K") - s.v_before("K")).cwiseAbs().maxCoeff(), kRoundoff);
  EXPECT_LT(max_diff(quat.result.u_after, s.result.u_after), kRoundoff);
  EXPECT_NEAR(quat.result.impulses[0], s.result.impulses[0], kRoundoff);
  Solved quat_min(
      with_method(io::load_model_from_string(kQuaternionBody, "quaternion.yaml", o), impulse::Method::minimal));
  EXPECT_LT(max_diff(quat_min.result.u_after, s.result.u_after), kMethods);
}

TEST(FreeRod, StruckAtItsEndMatchesTextbook) {
  // rigid_body_ground.yaml turned by --set into a uniform rod of length L along b1, horizontal,
  // falling with speed v, its end K = G + (L/2) b1 hitting the ground. Textbook (e.g. Meriam):
  // 1/m + (L/2)^2 / (m L^2/12) = 4/m, so lambda = (1 + e) m v / 4; v_G(after) = -v + lambda/m;
  // the moment of lambda k at r = (L/2) i is -(L/2) lambda j, so w_y = -6 lambda / (m L).
  const double L = 0.8, m = 2.0, v = 3.0, e = 0.8, I = m * L * L / 12;
  io::Overrides o{{"Ixx", 1e-3}, {"Iyy", I}, {"Izz", I},    {"Ixy", 0}, {"Iyz", 0}, {"Izx", 0}, {"kx", L / 2},
                  {"ky", 0},     {"kz", 0},  {"x", -L / 2}, {"y", 0},   {"z", 0},   {"a1", 0},  {"a2", 0},
                  {"a3", 0},     {"u1", 0},  {"u2", 0},     {"u3", -v}, {"u4", 0},  {"u5", 0},  {"u6", 0}};
  Solved rod(load_example("rigid_body_ground.yaml", o));
  const double lambda = (1 + e) * m * v / 4;
  EXPECT_NEAR(rod.result.impulses[0], lambda, kRoundoff);
  EXPECT_NEAR(rod.u_after("u3"), -v + lambda / m, kRoundoff);
  EXPECT_NEAR(rod.u_after("u5"), -6 * lambda / (m * L), kRoundoff);
  for (const char* u : {"u1", "u2", "u4", "u6"}) EXPECT_NEAR(rod.u_after(u), 0, kRoundoff) << u;
  // The struck end bounces with -e times its entry speed.
  EXPECT_NEAR(rod.v_after("K").z(), e * v, kRoundoff);
}

}  // namespace
}  // namespace kanedyn::mech
