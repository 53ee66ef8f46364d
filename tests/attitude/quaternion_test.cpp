// Conversions round-trip, and agree with an independent construction (matrix products).
#include "kanedyn/attitude/quaternion.hpp"
#include "kanedyn/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
constexpr double pi = std::numbers::pi;

Quaternion random_unit(std::mt19937_64& rng) {
  std::normal_distribution<double> n;
  Eigen::Vector4d g(n(rng), n(rng), n(rng), n(rng));
  g.normalize();
  return {g[0], g.tail<3>()};
}
// Same attitude: q = ±p.
double attitude_distance(const Quaternion& p, const Quaternion& q) {
  return std::min((Eigen::Vector4d(p.eta, p.eps.x(), p.eps.y(), p.eps.z()) -
                   Eigen::Vector4d(q.eta, q.eps.x(), q.eps.y(), q.eps.z()))
                      .norm(),
                  (Eigen::Vector4d(p.eta, p.eps.x(), p.eps.y(), p.eps.z()) +
                   Eigen::Vector4d(q.eta, q.eps.x(), q.eps.y(), q.eps.z()))
                      .norm());
}
Matrix3d elementary_matrix(int axis, double a) { return Eigen::AngleAxisd(a, Vector3d::Unit(axis)).toRotationMatrix(); }
}  // namespace

// Tolerances: every conversion is a few dozen flops on O(1) numbers, so 1e-12 leaves ~1e4 ulps.
TEST(Quaternion, HamiltonProductComposesRotationMatrices) {
  std::mt19937_64 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Quaternion p = random_unit(rng), q = random_unit(rng);
    EXPECT_LT((rotation_matrix(p * q) - rotation_matrix(p) * rotation_matrix(q)).norm(), 1e-12);
    // R(q) v equals the sandwich q ⊗ (0, v) ⊗ q*: the formula and the algebra agree.
    const Vector3d v(0.3, -1.2, 2.0);
    const Quaternion r = q * Quaternion{0, v} * conjugate(q);
    EXPECT_LT((r.eps - rotation_matrix(q) * v).norm(), 1e-12);
    EXPECT_NEAR(r.eta, 0, 1e-12);
  }
}

TEST(Quaternion, AgreesWithEigenAngleAxis) {
  // Eigen (scalar-last storage, same Hamilton convention) as an independent implementation.
  const Vector3d axis = Vector3d(1, -2, 0.5).normalized();
  const double angle = 2.3;
  EXPECT_LT((rotation_matrix(from_axis_angle(axis, angle)) - Eigen::AngleAxisd(angle, axis).toRotationMatrix()).norm(),
            1e-14);
}

TEST(Quaternion, RotationMatrixRoundTrip) {
  std::mt19937_64 rng(2);
  for (int k = 0; k < 200; ++k) {
    const Quaternion q = random_unit(rng);
    EXPECT_LT(attitude_distance(from_rotation_matrix(rotation_matrix(q)), q), 1e-12);
  }
  // The four pivots of Shepperd's method: near 0 and near π about each axis.
  for (int axis = 0; axis < 3; ++axis)
    for (double a : {1e-9, pi - 1e-9, pi}) {
      const Quaternion q = from_axis_angle(Vector3d::Unit(axis), a);
      EXPECT_LT(attitude_distance(from_rotation_matrix(rotation_matrix(q)), q), 1e-12);
    }
}

TEST(Quaternion, AxisAngleRoundTripAndPrincipalAngle) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) {
    const Quaternion q = random_unit(rng);
    const AxisAngle aa = to_axis_angle(q);
    EXPECT_GE(aa.angle, 0);
    EXPECT_LE(aa.angle, pi);
    EXPECT_LT(attitude_distance(from_axis_angle(aa.axis, aa.angle), q), 1e-12);
    EXPECT_NEAR(principal_angle(q), aa.angle, 1e-12);
    EXPECT_NEAR(principal_angle(Quaternion{-q.eta, -q.eps}), aa.angle, 1e-12);  // q and -q
  }
  EXPECT_THROW(from_axis_angle(Vector3d::Zero(), 1.0), kanedyn::Error);
}

TEST(Quaternion, MrpRoundTripWithShadowSwitching) {
  std::mt19937_64 rng(4);
  for (int k = 0; k < 200; ++k) {
    const Quaternion q = random_unit(rng);
    const Vector3d s = to_mrp(q);
    EXPECT_LE(s.norm(), 1 + 1e-15);  // shadow switching keeps |σ| ≤ 1
    EXPECT_LT(attitude_distance(from_mrp(s), q), 1e-12);
    // The shadow set is the same attitude.
    EXPECT_LT(attitude_distance(from_mrp(mrp_shadow(s)), q), 1e-10);
  }
  // A rotation by 350° (σ of q itself has |σ| = tan(350°/4) > 1) switches to the -10° set.
  const Quaternion q = from_axis_angle(Vector3d::UnitZ(), 350 * pi / 180);
  EXPECT_NEAR(to_mrp(q).z(), std::tan(-10 * pi / 180 / 4), 1e-14);
}

TEST(Quaternion, ScalarLastIsAnExplicitOption) {
  const Quaternion q = normalized({0.9, Vector3d(0.1, -0.3, 0.2)});
  const auto first = to_components(q, ScalarPosition::first), last = to_components(q, ScalarPosition::last);
  EXPECT_EQ(first[0], q.eta);
  EXPECT_EQ(last[3], q.eta);
  EXPECT_LT(attitude_distance(from_components(last, ScalarPosition::last), q), 1e-15);
  EXPECT_LT(attitude_distance(from_components(first, ScalarPosition::first), q), 1e-15);
  // Read the wrong way, the same four numbers are a different attitude: no silent guessing.
  EXPECT_GT(attitude_distance(from_components(last, ScalarPosition::first), q), 0.1);
  try {
    from_components({1, 0.1, 0, 0}, ScalarPosition::first);
    FAIL();
  } catch (const kanedyn::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unit norm"), std::string::npos) << e.what();
  }
}

TEST(Quaternion, AllTwelveEulerSequencesRoundTrip) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-pi, pi);
  ASSERT_EQ(euler_sequence_names().size(), 12u);
  for (const std::string& name : euler_sequence_names()) {
    const EulerSequence s = euler_sequence(name);
    for (int k = 0; k < 100; ++k) {
      Vector3d a(u(rng), u(rng), u(rng));
      a[1] = s.proper() ? std::abs(a[1]) : a[1] / 2;  // inside the principal range
      const Quaternion q = from_euler(s, a);
      // Independent construction: the product of elementary rotation matrices.
      const Matrix3d R =
          elementary_matrix(s.axes[0], a[0]) * elementary_matrix(s.axes[1], a[1]) * elementary_matrix(s.axes[2], a[2]);
      EXPECT_LT((rotation_matrix(q) - R).norm(), 1e-12) << name;
      EXPECT_LT((to_euler(q, s) - a).norm(), 1e-9) << name << " " << a.transpose();
      // From an arbitrary attitude: to_euler then from_euler reproduces it.
      const Quaternion r = random_unit(rng);
      EXPECT_LT(attitude_distance(from_euler(s, to_euler(r, s)), r), 1e-10) << name;
    }
    // Gimbal lock: the attitude is still reproduced (a2 is set to 0).
    const double lock = s.proper() ? 0.0 : pi / 2;
    const Quaternion q = from_euler(s, Vector3d(0.4, lock, -0.3));
    const Vector3d a = to_euler(q, s);
    EXPECT_EQ(a[2], 0) << name;
    EXPECT_LT(attitude_distance(from_euler(s, a), q), 1e-7) << name;
  }
  EXPECT_THROW(euler_sequence("xxy"), kanedyn::Error);
  EXPECT_EQ(name_of(euler_sequence("ZYX")), "zyx");
}
