// The acceptance example: the four-bar linkage struck by a particle, Bajodah, Hodges & Chen,
// "Nonminimal Generalized Kane's Impulse-Momentum Relations", JGCD 27(6), 2004, Eq. (44)-(72).
#include "../support/mechanics.hpp"

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace kanedyn {
namespace {

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

using mech::Solved;

class FourBar : public ::testing::Test {
 protected:
  Solved s{io::load_model(kFourbar)};
};

// The Note prints 7 decimals (truncated): agreement to 1e-7 is all its figures can show.
constexpr double kNoteDigits = 1e-7;

TEST_F(FourBar, ConfigurationMatchesEq49And50) {
  EXPECT_NEAR(s.state.q[1], -1.9331973, kNoteDigits);
  EXPECT_NEAR(s.state.q[2], -1.5851649, kNoteDigits);
  auto [residual, which] = kane::holonomic_residual(*s.system, *s.kws, s.state);
  EXPECT_LT(residual, 1e-13);  // Newton stops at 1e-13
}

TEST_F(FourBar, ConstraintMatrixMatchesEq46To51) {
  const double q1 = s.state.q[0], q2 = s.state.q[1], q3 = s.state.q[2], L1 = 1, L2 = 3;
  // Eq. (48)
  const double X = (q2 - L1 * std::cos(q1)) / std::sqrt(L2 * L2 - std::pow(q2 - L1 * std::cos(q1), 2));
  EXPECT_NEAR(X, -4.067863, 1e-6);  // the Note prints X with 6 decimals
  // Eq. (46): A = (cos q1 - X sin q1) / (q2 - X q3) [-q3; q2], derived by hand in the Note; the
  // engine differentiates the constraints itself, so agreement to round-off checks both.
  const double k = (std::cos(q1) - X * std::sin(q1)) / (q2 - X * q3);
  const Eigen::MatrixXd& A = s.ws->partition.A;  // rows u2, u3; columns u1, u4
  ASSERT_EQ(A.rows(), 2);
  ASSERT_EQ(A.cols(), 2);
  EXPECT_NEAR(A(0, 0), -k * q3, 1e-13);
  EXPECT_NEAR(A(1, 0), k * q2, 1e-13);
  EXPECT_EQ(A(0, 1), 0.0);  // the striker's speed u4 is not constrained
  EXPECT_EQ(A(1, 1), 0.0);
  // Eq. (51)
  EXPECT_NEAR(A(0, 0), -0.3382039, kNoteDigits);
  EXPECT_NEAR(A(1, 0), 0.4124586, kNoteDigits);
  EXPECT_NEAR(s.ws->partition.B.norm(), 0.0, 1e-15);  // Eq. (47): scleronomic
}

TEST_F(FourBar, LinkageBlockOfTMatchesEq56) {
  // Rows: A1 rows of u2, u3, then the A2 Q row of u1; columns u1, u2, u3 (the linkage's speeds).
  const double expected[3][3] = {{0.3382039, 1, 0}, {-0.4124586, 0, 1}, {1, -0.3382039, 0.4124586}};
  const Eigen::MatrixXd& T = s.result.T;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(T(i, j), expected[i][j], kNoteDigits) << "T(" << i << "," << j << ")";
  // The striker's row and column decouple: m3 on the diagonal.
  EXPECT_EQ(T(3, 3), 1.0);
  // T u(t2) = E holds for the reported E (which includes the solved impact impulse), Eq. (30).
  EXPECT_LT((T * s.result.u_after - s.result.E).cwiseAbs().maxCoeff(), 1e-14);
  // Eq. (57): E = [0; 0; cos(q1) R] for the linkage rows.
  EXPECT_NEAR(s.result.E[2], std::cos(0.2) * s.result.impulses[0], 1e-14);
}

TEST_F(FourBar, ExitSpeedsAndImpulseMatchTheNote) {
  // The Note prints 3.9290 and 5.1492 after rounding cos q1 to 0.9801; with cos(0.2) exact the
  // solution is 3.92894, -1.32878, 1.62052, R = 5.14938 (reference README, checked independently).
  EXPECT_NEAR(s.result.u_after[0], 3.92894, 1e-5);
  EXPECT_NEAR(s.result.u_after[1], -1.32878, 1e-5);
  EXPECT_NEAR(s.result.u_after[2], 1.62052, 1e-5);
  EXPECT_NEAR(s.result.impulses[0], 5.14938, 1e-5);
  // Closed form from Eq. (61) and (72): R = (1 + e) 5 - cos(q1) u1 and Q~ u1 = cos(q1) R with
  // Q~ = m1 + m2 |A|^2 (Eq. 70), so u1 = 9 cos q1 / (Q~ + cos^2 q1). Exact arithmetic: 1e-12.
  const double c = std::cos(0.2), A1 = s.ws->partition.A(0, 0), A2 = s.ws->partition.A(1, 0);
  const double Qt = 1 + A1 * A1 + A2 * A2;
  const double u1 = 9 * c / (Qt + c * c);
  EXPECT_NEAR(s.result.u_after[0], u1, 1e-12);
  EXPECT_NEAR(s.result.impulses[0], 9 - c * u1, 1e-12);
  EXPECT_NEAR(s.result.u_after[3], 5 - s.result.impulses[0], 1e-12);  // Eq. (60)
  EXPECT_TRUE(s.result.warnings.empty());
}

TEST_F(FourBar, EnergyAndConstraintsAfterImpact) {
  EXPECT_DOUBLE_EQ(s.result.kinetic_energy_before, 12.5);                    // m3 5^2 / 2
  EXPECT_LT(s.result.kinetic_energy_after, s.result.kinetic_energy_before);  // e < 1 dissipates
  EXPECT_LT(s.result.constraint_residual, 1e-14);
  // Newton's law at the contact: u4 - cos(q1) u1 = -e (5 - 0), Eq. (59).
  EXPECT_NEAR(s.result.u_after[3] - std::cos(0.2) * s.result.u_after[0], -4.0, 1e-13);
}

TEST(FourBarMinimal, AgreesWithNonminimalAndGivesEq72) {
  model::Description d = io::load_model(kFourbar);
  Solved nonminimal(d);
  d.impulse->method = impulse::Method::minimal;
  Solved minimal(d);
  // Two independent paths (T = [A1; A2 Q] vs nonholonomic partial velocities): round-off only.
  EXPECT_LT((minimal.result.u_after - nonminimal.result.u_after).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(minimal.result.impulses[0], nonminimal.result.impulses[0], 1e-10);
  // Eq. (72): 1.2845 u1(t2) = 0.9801 R; the Note prints 4 decimals.
  EXPECT_NEAR(minimal.result.T(0, 0), 1.2845, 5e-5);
  EXPECT_NEAR(minimal.result.E[0], std::cos(0.2) * minimal.result.impulses[0], 1e-12);
}

TEST(FourBarElastic, RestitutionOneConservesKineticEnergy) {
  std::string text = read_file(kFourbar);
  text.replace(text.find("restitution: 0.8"), 16, "restitution: 1.0");
  Solved s(io::load_model_from_string(text, "fourbar-elastic.yaml"));
  EXPECT_NEAR(s.result.kinetic_energy_after, s.result.kinetic_energy_before, 1e-12 * 12.5);
}

TEST(FourBarChoice, AnotherChoiceOfDependentSpeedsGivesTheSameAnswer) {
  std::string text = read_file(kFourbar);
  text.replace(text.find("dependent: [u2, u3]"), 19, "dependent: [u1, u3]");
  text.replace(text.find("speeds: {u1: 0, u4: 5}"), 22, "speeds: {u2: 0, u4: 5}");
  Solved other(io::load_model_from_string(text, "fourbar-u2.yaml"));
  Solved base(io::load_model(kFourbar));
  // Different A, A1, A2 and T; the same physics. Round-off of two LU solves: 1e-12.
  EXPECT_LT((other.result.u_after - base.result.u_after).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(other.result.impulses[0], base.result.impulses[0], 1e-12);
}

TEST(FourBarOverrides, SetChangesParametersAndState) {
  // m3 = 2: the heavier striker transfers more: u1 = 9 cos q1 m3... from Eq. (59)-(61) with m3:
  // R = m3 (5 - u4), u4 = cos q1 u1 - 4  =>  R = m3 (9 - cos q1 u1); Q~ u1 = cos q1 R.
  model::Description d = io::load_model(kFourbar, {{"m3", 2.0}});
  Solved s(d);
  const double c = std::cos(0.2), A1 = s.ws->partition.A(0, 0), A2 = s.ws->partition.A(1, 0);
  const double Qt = 1 + A1 * A1 + A2 * A2;
  EXPECT_NEAR(s.result.u_after[0], 2 * 9 * c / (Qt + 2 * c * c), 1e-12);
  model::Description moved = io::load_model(kFourbar, {{"u4", 3.0}});
  Solved s3(moved);
  EXPECT_NEAR(s3.result.u_after[0], 3.0 / 5.0 * 3.9289368555850874, 1e-9);  // linear in the entry speed
}

}  // namespace
}  // namespace kanedyn

namespace kanedyn {
namespace {

// The README's first model: a bob hanging straight down strikes a wall normal to its velocity.
// Its speed reverses scaled by e (u1 = -0.5 * 2) and the wall takes the momentum change
// m (|v1| + e |v1|) = 1 * (2 + 1) = 3.
TEST(PendulumWall, ReadmeExample) {
  Solved s(io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/examples/pendulum_wall.yaml"));
  EXPECT_NEAR(s.result.u_after[0], -1.0, 1e-14);
  EXPECT_NEAR(s.result.impulses[0], 3.0, 1e-14);
}

}  // namespace
}  // namespace kanedyn

namespace kanedyn {
namespace {

// Newton on a mechanism 1000 times larger: the configuration scales with the lengths (the
// constraints are homogeneous in L and q2, q3), though the residual's round-off floor rises with
// the squared lengths, above the absolute tolerance.
TEST(FourBarScaled, NewtonConvergesAtTheRoundOffFloorOfLargeMechanisms) {
  const double k = 1000;
  const mech::Solved s(io::load_model(
      kFourbar, {{"L1", k}, {"L2", 3 * k}, {"L3", 2.5 * k}, {"L4", 2.5 * k}, {"q2", -1.9 * k}, {"q3", -1.6 * k}}));
  EXPECT_NEAR(s.state.q[1] / k, -1.9331973485199516, 1e-12);
  EXPECT_NEAR(s.state.q[2] / k, -1.585164979324054, 1e-12);
}

}  // namespace
}  // namespace kanedyn
