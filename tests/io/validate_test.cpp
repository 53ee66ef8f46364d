// The one physical validation of mass properties and impact laws, shared by model files and
// attitude scenarios: accepted and rejected values follow from the physics (a box and a lamina are
// real bodies; the triangle inequality and positive definiteness are necessary for any mass
// distribution), and both readers report the same broken rule.
#include "kanedyn/model/validate.hpp"
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/impulse/law.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/io/model_loader.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <string>

namespace kanedyn {
namespace {

// Central inertia of a uniform box of mass m and sides a, b, c (a real body).
Eigen::Matrix3d box(double m, double a, double b, double c) {
  return (m / 12 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b)).asDiagonal();
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(Validate, RealBodiesAreAccepted) {
  EXPECT_EQ(model::inertia_problem(box(2, 0.3, 0.5, 0.7)), "");
  // A box turned about a skew axis is the same body: R I R^T is accepted too.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Matrix3d I = R * box(2, 0.3, 0.5, 0.7) * R.transpose();
  EXPECT_EQ(model::inertia_problem(0.5 * (I + I.transpose())), "");
  // A thin plate (c -> 0) meets the triangle inequality with equality (perpendicular axis theorem
  // Izz = Ixx + Iyy); it is a real body, so the bound must not reject it for round-off.
  EXPECT_EQ(model::inertia_problem(box(1, 0.4, 0.9, 0)), "");
}

TEST(Validate, ImpossibleInertiasNameTheirRule) {
  const std::string triangle = model::inertia_problem(Eigen::Vector3d(1, 1, 3).asDiagonal());
  EXPECT_TRUE(contains(triangle, "violate the triangle inequality")) << triangle;
  EXPECT_TRUE(contains(triangle, "(1, 1, 3)")) << triangle;
  Eigen::Matrix3d not_pd;
  not_pd << 1, 2, 0, 2, 2, 0, 0, 0, 3;  // principal moments 1.5 -+ sqrt(4.25) and 3: one negative
  EXPECT_TRUE(contains(model::inertia_problem(not_pd), " is not positive definite (principal moments "));
  Eigen::Matrix3d asymmetric = box(2, 0.3, 0.5, 0.7);
  asymmetric(0, 1) = 0.01;
  EXPECT_EQ(model::inertia_problem(asymmetric), " is not symmetric: Ixy = 0.010000 but Iyx = 0.000000");
}

TEST(Validate, MassAndRestitution) {
  EXPECT_EQ(model::mass_problem(0.1), "");
  EXPECT_EQ(model::mass_problem(0), " must be positive");
  EXPECT_EQ(model::mass_problem(-1), " must be positive");
  EXPECT_EQ(model::mass_problem(std::numeric_limits<double>::quiet_NaN()), " must be positive");
  // 0 (plastic) and 1 (elastic) are the limits of Newton's law of restitution.
  const impulse::ImpactLaw newton;
  for (double e : {0.0, 0.5, 1.0}) EXPECT_EQ(impulse::restitution_problem(newton, e), "") << e;
  for (double e : {-0.1, 1.1, std::numeric_limits<double>::quiet_NaN()})
    EXPECT_EQ(impulse::restitution_problem(newton, e), ": restitution must lie in [0, 1]") << e;
}

std::string model_error(const std::string& inertia) {
  const std::string text =
      "kanedyn: 1\ncoordinates: [q1]\nframes: {N: inertial, B: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}}\n"
      "points: {O: {fixed_in: N}}\nbodies:\n  B: {frame: B, mass_center: O, mass: 1, inertia: " +
      inertia + "}\n";
  try {
    io::load_model_from_string(text, "model.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string scenario_error(const std::string& inertia) {
  const std::string text = "kanedyn: 1\nattitude:\n  inertia: " + inertia +
                           "\n  duration: 1\n  step: 0.01\n  controllers: [{type: full-state-pd, kp: 1, kd: 1}]\n";
  try {
    io::load_scenario_from_string(text, "case.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Validate, ModelFilesAndScenariosShareTheRules) {
  // Principal moments (1, 1, 3): positive definite, but no mass distribution has them.
  const std::string m = model_error("[1, 1, 3, 0, 0, 0]"), s = scenario_error("[1, 1, 3]");
  EXPECT_TRUE(contains(m, "model.yaml:6:") &&
              contains(m, "inertia of body 'B': principal moments (1, 1, 3) violate the triangle inequality"))
      << m;
  EXPECT_TRUE(contains(s, "case.yaml:3:") &&
              contains(s, "inertia: principal moments (1, 1, 3) violate the triangle inequality"))
      << s;
  EXPECT_TRUE(contains(model_error("[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]"),
                       "is not symmetric: Ixy = 0.500000 but Iyx = 0.000000"));
  EXPECT_TRUE(contains(scenario_error("[[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]"),
                       "is not symmetric: Ixy = 0.500000 but Iyx = 0.000000"));
  EXPECT_EQ(model_error("[0.3, 0.4, 0.5, 0, 0, 0]"), "");
  EXPECT_EQ(scenario_error("[0.3, 0.4, 0.5]"), "");
}

}  // namespace
}  // namespace kanedyn
