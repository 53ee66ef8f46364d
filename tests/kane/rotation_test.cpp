// Rotation conventions of the model format: every simple rotation, all 12 body- and space-fixed
// sequences and the quaternion give the rotation matrix the format specifies, and the angular
// velocity the derivation builds from closed forms equals the one obtained independently by
// differentiating that matrix numerically (w_B^x = R^T dR/dt).
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace kanedyn {
namespace {

Eigen::Matrix3d axis_rotation(int axis, double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

std::string model_with(const std::string& rotation, const std::string& coordinates, const std::string& values) {
  return "kanedyn: 1\ncoordinates: [" + coordinates +
         "]\nframes:\n  N: inertial\n  B: {parent: N, rotation: " + rotation +
         "}\npoints:\n  O: {fixed_in: N}\nbodies:\n  body: {frame: B, mass_center: O, mass: 1, inertia: [1, 2, 2.5, 0.1, 0.2, 0.3]}\n"
         "state:\n  coordinates: {" +
         values + "}\n";
}

struct Evaluated {
  Eigen::Matrix3d R;  // R_NB: columns are B's basis in N
  Eigen::Vector3d w_B;
};

Evaluated evaluate(const kane::System& s, kane::KinematicsWorkspace& ws, const kane::State& st) {
  kane::evaluate_kinematics(s, ws, st);
  const kane::BodyLayout& b = s.bodies()[0];
  Evaluated e;
  e.R = Eigen::Map<const Eigen::Matrix3d>(ws.kin.data() + b.R_NB);
  Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.data() + b.Wb, 3,
                                                                static_cast<Eigen::Index>(s.nu()));
  e.w_B = Wb * st.u + Eigen::Map<const Eigen::Vector3d>(ws.kin.data() + b.w_t);
  return e;
}

// Central difference of R along q' = u (speeds default to u = q'); h^2 truncation ~1e-10.
Eigen::Vector3d numeric_w_B(const kane::System& s, kane::KinematicsWorkspace& ws, const kane::State& st) {
  const double h = 1e-5;
  kane::State plus = st, minus = st;
  plus.q += h * st.u;
  minus.q -= h * st.u;
  const Eigen::Matrix3d dR = (evaluate(s, ws, plus).R - evaluate(s, ws, minus).R) / (2 * h);
  const Eigen::Matrix3d W = evaluate(s, ws, st).R.transpose() * dR;
  return {W(2, 1), W(0, 2), W(1, 0)};
}

struct Sequence {
  std::string name;
};

class Sequences : public ::testing::TestWithParam<std::string> {};

TEST_P(Sequences, MatrixAndAngularVelocity) {
  const std::string seq = GetParam();
  const bool space = seq.rfind("space-", 0) == 0;
  const std::string digits = seq.substr(space ? 6 : 5);
  const double a = 0.3, b = -0.7, c = 1.1;
  model::Description d = io::load_model_from_string(
      model_with("{sequence: " + seq + ", angles: [a, b, c]}", "a, b, c", "a: 0.3, b: -0.7, c: 1.1"), "rot.yaml");
  const CompiledModel m = compile_model(d);
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::prepare_state(s, ws);
  st.u << 0.4, -0.9, 0.25;
  const Eigen::Matrix3d R1 = axis_rotation(digits[0] - '1', a), R2 = axis_rotation(digits[1] - '1', b),
                        R3 = axis_rotation(digits[2] - '1', c);
  // Format: body-ijk = R_i(a) R_j(b) R_k(c); space-ijk = R_k(c) R_j(b) R_i(a) (parent to child).
  const Eigen::Matrix3d expected = space ? Eigen::Matrix3d(R3 * R2 * R1) : Eigen::Matrix3d(R1 * R2 * R3);
  const Evaluated e = evaluate(s, ws, st);
  EXPECT_LT((e.R - expected).cwiseAbs().maxCoeff(), 1e-14) << seq;
  EXPECT_LT((e.w_B - numeric_w_B(s, ws, st)).cwiseAbs().maxCoeff(), 1e-8) << seq;  // central difference error
}

INSTANTIATE_TEST_SUITE_P(All24, Sequences,
                         ::testing::Values("body-123", "body-132", "body-213", "body-231", "body-312", "body-321",
                                           "body-121", "body-131", "body-212", "body-232", "body-313", "body-323",
                                           "space-123", "space-132", "space-213", "space-231", "space-312", "space-321",
                                           "space-121", "space-131", "space-212", "space-232", "space-313",
                                           "space-323"),
                         [](const auto& test_param) {
                           std::string n = test_param.param;
                           n[n.find('-')] = '_';
                           return n;
                         });

TEST(Rotations, SimpleRotationAboutAnArbitraryAxis) {
  model::Description d =
      io::load_model_from_string(model_with("{axis: [1, 2, 2], angle: 2*th}", "th", "th: 0.4"), "rot.yaml");
  const CompiledModel m = compile_model(d);
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::prepare_state(s, ws);
  st.u << 0.7;
  const Evaluated e = evaluate(s, ws, st);
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 2, 2).normalized()).toRotationMatrix();
  EXPECT_LT((e.R - expected).cwiseAbs().maxCoeff(), 1e-14);
  // w = axis * d(2 th)/dt: the axis is fixed in both frames.
  EXPECT_LT((e.w_B - Eigen::Vector3d(1, 2, 2).normalized() * 1.4).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(Rotations, QuaternionEqualsAxisAngleAndItsRate) {
  // e0 = cos(angle/2), e = sin(angle/2) axis (Hamilton, scalar first).
  const Eigen::Vector3d k = Eigen::Vector3d(1, -1, 3).normalized();
  const double angle = 1.3;
  const Eigen::Vector4d e(std::cos(angle / 2), std::sin(angle / 2) * k[0], std::sin(angle / 2) * k[1],
                          std::sin(angle / 2) * k[2]);
  char values[256];
  std::snprintf(values, sizeof values, "e0: %.17g, e1: %.17g, e2: %.17g, e3: %.17g", e[0], e[1], e[2], e[3]);
  model::Description d =
      io::load_model_from_string(model_with("{quaternion: [e0, e1, e2, e3]}", "e0, e1, e2, e3", values), "rot.yaml");
  const CompiledModel m = compile_model(d);
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::prepare_state(s, ws);
  const Evaluated at_rest = evaluate(s, ws, st);
  EXPECT_LT((at_rest.R - Eigen::AngleAxisd(angle, k).toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-14);
  // A rate tangent to the unit sphere: e' = 1/2 e (x) (0, w_B) for a chosen body rate w_B.
  const Eigen::Vector3d w_B(0.3, -0.5, 0.8);
  const Eigen::Quaterniond q(e[0], e[1], e[2], e[3]);
  const Eigen::Quaterniond dq = q * Eigen::Quaterniond(0, w_B[0], w_B[1], w_B[2]);
  st.u << 0.5 * dq.w(), 0.5 * dq.x(), 0.5 * dq.y(), 0.5 * dq.z();
  const Evaluated moving = evaluate(s, ws, st);
  EXPECT_LT((moving.w_B - w_B).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((moving.w_B - numeric_w_B(s, ws, st)).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(Rotations, NestedFramesComposeAndTheirRatesAdd) {
  const std::string text = R"(kanedyn: 1
coordinates: [a, b]
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: a}}
  B: {parent: A, rotation: {axis: [1, 0, 0], angle: b}}
points:
  O: {fixed_in: N}
bodies:
  body: {frame: B, mass_center: O, mass: 1, inertia: [1, 2, 2.5, 0, 0, 0]}
state:
  coordinates: {a: 0.5, b: -0.2}
)";
  model::Description d = io::load_model_from_string(text, "nested.yaml");
  const CompiledModel m = compile_model(d);
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::prepare_state(s, ws);
  st.u << 0.6, 1.7;
  const Evaluated e = evaluate(s, ws, st);
  EXPECT_LT((e.R - axis_rotation(2, 0.5) * axis_rotation(0, -0.2)).cwiseAbs().maxCoeff(), 1e-14);
  // w_B = a' z_A + b' x_B; in B components: a' R_x(b)^T z + b' x.
  const Eigen::Vector3d expected =
      axis_rotation(0, -0.2).transpose() * Eigen::Vector3d(0, 0, 0.6) + Eigen::Vector3d(1.7, 0, 0);
  EXPECT_LT((e.w_B - expected).cwiseAbs().maxCoeff(), 1e-14);
}

}  // namespace
}  // namespace kanedyn
