// Motion variables along skewed axes. Speeds that measure a body's angular velocity along three
// independent, non-orthogonal axes are a constant mix of its components, u = A w_B (A: the unit
// axes as rows). The derivation inverts them through the components (src/kane/derivation.cpp,
// unmix_motion_variables); these tests check the result against the definitions themselves and
// against the same body described with the coordinate axes.
#include "../support/mechanics.hpp"
#include "kanedyn/kane/configuration.hpp"

#include <gtest/gtest.h>

namespace kanedyn {
namespace {

// A free rigid body whose corner K strikes the ground (fuzz_model's find of the fourth campaign,
// cleaned: the skewed axes made its compile take 1 s in release and over 20 s under ASan).
std::string rigid_body(const std::string& u4, const std::string& u5, const std::string& u6) {
  return "kanedyn: 1\n"
         "parameters: {m: 2.0, Ixx: 0.30, Iyy: 0.40, Izz: 0.50, Ixy: -0.05, Iyz: 0.03, Izx: -0.02,\n"
         "             kx: 0.3, ky: -0.2, kz: -0.25}\n"
         "coordinates: [x, y, z, a1, a2, a3]\n"
         "speeds:\n"
         "  u1: x'\n  u2: y'\n  u3: z'\n"
         "  u4: " +
         u4 + "\n  u5: " + u5 + "\n  u6: " + u6 +
         "\n"
         "frames:\n  N: inertial\n  B: {parent: N, rotation: {sequence: body-123, angles: [a1, a2, a3]}}\n"
         "points:\n  O: {fixed_in: N}\n  G: {from: O, position: [x, y, z], frame: N}\n"
         "  K: {from: G, position: [kx, ky, kz], frame: B}\n  Ground: {fixed_in: N}\n"
         "bodies:\n  B: {frame: B, mass_center: G, mass: m, inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Izx]}\n"
         "state:\n  coordinates: {x: -0.42736723, y: -0.06531202, z: 0.07477692, a1: 0.3, a2: -0.4, a3: 0.7}\n"
         "impulse:\n  impacts:\n"
         "    - {name: ground, points: [K, Ground], normal: [0, 0, 1], restitution: 0.8}\n";
}

const std::string kSkewed4 = "{angular_velocity: B, frame: B, axis: [1, 5, 0]}";
const std::string kSkewed5 = "{angular_velocity: B, frame: B, axis: [0, 1, 10]}";
const std::string kSkewed6 = "{angular_velocity: B, frame: B, axis: [5, 0, 1]}";

// The unit axes of kSkewed4..6 as rows.
Eigen::Matrix3d skewed_axes() {
  Eigen::Matrix3d A;
  A << 1, 5, 0, 0, 1, 10, 5, 0, 1;
  return A.rowwise().normalized();
}

// w_NB_B at speeds u (the body's partial angular velocities and remainder, in the kinematics that
// the impulse solve evaluated at the file's configuration).
Eigen::Vector3d w_NB_B(const mech::Solved& s, const Eigen::VectorXd& u) {
  const kane::BodyLayout& b = s.system->bodies()[0];
  const double* kin = s.ws->kin.kin.data();
  Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(kin + b.Wb, 3,
                                                                static_cast<Eigen::Index>(s.system->nu()));
  return Wb * u + Eigen::Map<const Eigen::Vector3d>(kin + b.w_t);
}

kane::State with_speeds(const mech::Solved& s, const Eigen::VectorXd& u) {
  kane::State st = s.state;
  st.u = u;
  return st;
}

void expect_error(const std::string& text, const std::string& message, int line) {
  try {
    (void)compile_model(io::load_model_from_string(text, "m.yaml"));
    ADD_FAILURE() << "no error; expected: " << message;
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    EXPECT_EQ(e.where().line, line) << e.what();
  }
}

TEST(SkewedMotionVariables, TheSpeedsMeasureTheAngularVelocityAlongTheirAxes) {
  // The definitions themselves: u_i = a_i . w_NB_B for every speed vector. W = Y^-1 comes from a
  // 3x3 inverse and trigonometric terms of order 1, so round-off is ~1e-15; 1e-12 leaves margin.
  const mech::Solved s(io::load_model_from_string(rigid_body(kSkewed4, kSkewed5, kSkewed6), "skewed.yaml"));
  Eigen::VectorXd u(6);
  u << 0.5, -0.3, -2.0, 1.0, -2.0, 0.5;
  EXPECT_LT((skewed_axes() * w_NB_B(s, u) - u.tail<3>()).cwiseAbs().maxCoeff(), 1e-12);
  u << 0, 0, 0, -0.7, 0.2, 1.3;
  EXPECT_LT((skewed_axes() * w_NB_B(s, u) - u.tail<3>()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SkewedMotionVariables, TheImpactIsTheOneOfTheCoordinateAxes) {
  // Two descriptions of one body: with coordinate axes (u = [v; w_NB_B]) and with the skewed axes
  // (u = [v; A w_NB_B]). Entering with the same motion, they must give the same impulse and the
  // same exit motion, A times the other's exit angular velocity. Both solve a 6x6 system of order-1
  // entries: 1e-12.
  const std::string e1 = "{angular_velocity: B, frame: B, axis: [1, 0, 0]}";
  const std::string e2 = "{angular_velocity: B, frame: B, axis: [0, 1, 0]}";
  const std::string e3 = "{angular_velocity: B, frame: B, axis: [0, 0, 1]}";
  const mech::Solved plain0(io::load_model_from_string(rigid_body(e1, e2, e3), "plain.yaml"));
  const mech::Solved skewed0(io::load_model_from_string(rigid_body(kSkewed4, kSkewed5, kSkewed6), "skewed.yaml"));
  Eigen::VectorXd u_plain(6);
  u_plain << 0.5, -0.3, -2.0, 1.0, -2.0, 0.5;
  Eigen::VectorXd u_skewed = u_plain;
  u_skewed.tail<3>() = skewed_axes() * u_plain.tail<3>();
  const kane::State plain_state = with_speeds(plain0, u_plain), skewed_state = with_speeds(skewed0, u_skewed);
  const mech::Solved plain(plain0.description, &plain_state), skewed(skewed0.description, &skewed_state);
  ASSERT_GT(plain.result.impulses[0], 0.1);  // K does strike the ground
  EXPECT_NEAR(skewed.result.impulses[0], plain.result.impulses[0], 1e-12);
  EXPECT_LT((skewed.result.u_after.head<3>() - plain.result.u_after.head<3>()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((skewed.result.u_after.tail<3>() - skewed_axes() * plain.result.u_after.tail<3>()).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(SkewedMotionVariables, TwoSkewedAxesAndOneInAnotherFrame) {
  // Only two speeds measure w_NB_B in B, the third measures it in N: no constant mix of one field's
  // components, so Y is inverted as given. Check the definitions: u4, u5 = a . w_NB_B and
  // u6 = n3 . (R_NB w_NB_B).
  const std::string n3 = "{angular_velocity: B, axis: [0, 0, 1]}";
  const mech::Solved s(io::load_model_from_string(rigid_body(kSkewed4, kSkewed5, n3), "mixed.yaml"));
  Eigen::VectorXd u(6);
  u << 0, 0, 0, 1.0, -2.0, 0.5;
  const Eigen::Vector3d w = w_NB_B(s, u);
  const Eigen::Matrix3d A = skewed_axes();
  EXPECT_NEAR(A.row(0).dot(w), 1.0, 1e-12);
  EXPECT_NEAR(A.row(1).dot(w), -2.0, 1e-12);
  const double a1 = 0.3, a2 = -0.4, a3 = 0.7;  // body-123: R_NB = R1(a1) R2(a2) R3(a3)
  const Eigen::Matrix3d R_NB = mech::rot(0, a1) * mech::rot(1, a2) * mech::rot(2, a3);
  EXPECT_NEAR((R_NB * w)[2], 0.5, 1e-12);
}

TEST(SkewedMotionVariables, VelocitiesAlongSkewedAxesInNWithAndWithoutTheFrameNamed) {
  // The same unmixing for a point's velocity: G's velocity along three skewed axes of N, one of
  // them with `frame: N` written out (the same field and frame as none given). The definitions
  // hold: u_i = a_i . v_G, to round-off of a 3x3 numeric inverse (1e-12).
  std::string text = rigid_body(kSkewed4, kSkewed5, kSkewed6);
  text = mech::variant(text, {{"  u1: x'\n  u2: y'\n  u3: z'\n",
                               "  u1: {velocity: G, axis: [1, 5, 0]}\n  u2: {velocity: G, frame: N, axis: [0, 1, 10]}\n"
                               "  u3: {velocity: G, axis: [5, 0, 1]}\n"}});
  const mech::Solved s(io::load_model_from_string(text, "velocities.yaml"));
  Eigen::VectorXd u(6);
  u << 0.4, -1.1, 0.9, 1.0, -2.0, 0.5;
  EXPECT_LT((skewed_axes() * s.velocity("G", u) - u.head<3>()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((skewed_axes() * w_NB_B(s, u) - u.tail<3>()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SkewedMotionVariables, NearlyCoplanarAxesOfOneFieldAreAnError) {
  // Axes 1e-12 out of one plane: det A ~ 1e-12. Inverting them would give W of order 1e12.
  expect_error(
      rigid_body("{angular_velocity: B, frame: B, axis: [1, 0, 0]}", "{angular_velocity: B, frame: B, axis: [0, 1, 0]}",
                 "{angular_velocity: B, frame: B, axis: [1, 1, 1e-12]}"),
      "lie in one plane", 11);
}

TEST(SkewedMotionVariables, AxesInOnePlaneAreAnErrorAtTheThirdSpeed) {
  expect_error(
      rigid_body("{angular_velocity: B, frame: B, axis: [1, 0, 0]}", "{angular_velocity: B, frame: B, axis: [0, 1, 0]}",
                 "{angular_velocity: B, frame: B, axis: [1, 1, 0]}"),
      "the axes of speeds 'u4', 'u5' and 'u6' lie in one plane", 11);
}

std::string planar(const std::string& u1, const std::string& u2) {
  return "kanedyn: 1\ncoordinates: [x, y]\nspeeds:\n  u1: " + u1 + "\n  u2: " + u2 +
         "\nframes:\n  N: inertial\npoints:\n  O: {fixed_in: N}\n  P: {from: O, position: [x, y, 0], frame: N}\n"
         "particles:\n  P: {mass: 1}\n";
}

TEST(SpeedDefinitions, DependentSpeedsAreAnErrorAtTheSpeeds) {
  // Which speeds depend on which is not named (Y is symbolic): the error is at the first speed.
  expect_error(planar("x' + y'", "2*x' + 2*y'"), "check that no speed is a combination of the others", 4);
}

TEST(SpeedDefinitions, ASpeedWithoutRatesIsAnErrorAtItsLine) {
  expect_error(planar("x' + y'", "x"), "speed 'u2' does not involve any coordinate rate", 5);
}

TEST(SpeedDefinitions, CoupledSpeedsGiveTheRatesBack) {
  // u1 = x' + y', u2 = x' - 2 y' (a 2x2 block): x' = (2 u1 + u2) / 3, y' = (u1 - u2) / 3. The
  // velocity of P is (x', y'), exact to round-off.
  const CompiledModel m = compile_model(io::load_model_from_string(planar("x' + y'", "x' - 2*y'"), "coupled.yaml"));
  kane::KinematicsWorkspace ws(m.system());
  kane::State st = kane::prepare_state(m.system(), ws);
  st.u << 0.9, -0.6;
  kane::evaluate_kinematics(m.system(), ws, st);
  const Eigen::Vector3d v = kane::J(m.system(), ws, 1) * st.u + kane::v_t(m.system(), ws, 1);
  EXPECT_NEAR(v[0], (2 * 0.9 - 0.6) / 3, 1e-15);
  EXPECT_NEAR(v[1], (0.9 + 0.6) / 3, 1e-15);
}

}  // namespace
}  // namespace kanedyn
