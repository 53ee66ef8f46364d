// Kinematic constraint statements (velocity_zero, position_zero, disc_contact points) against the
// hand-written rows they replace, and their located errors.
#include "kanedyn/kane/system.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <random>
#include <sstream>

namespace kanedyn {
namespace {

std::string read(const std::string& rel) {
  std::ifstream in(std::string(KANEDYN_SOURCE_DIR) + "/" + rel);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// C and c of the model's own constraints at a random configuration (same for both models).
std::pair<Eigen::MatrixXd, Eigen::VectorXd> rows_at(const CompiledModel& m, unsigned seed) {
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::make_state(s);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> U(-1.2, 1.2);
  for (Eigen::Index i = 0; i < st.q.size(); ++i) st.q[i] = U(gen);
  kane::evaluate_kinematics(s, ws, st);
  return {kane::C(s, ws), kane::c(s, ws)};
}

// The sled's knife edge: "u2 + a*u3" (the speed of K along b2, by hand) and the statement that
// K's velocity along b2 vanishes derive the same row (b2 is a unit vector, so no scaling).
TEST(ConstraintStatements, KnifeEdgeMatchesHandWrittenRow) {
  const std::string sled = read("examples/sled_knife_edge.yaml");
  // The knife edge as one of the model's own constraints (u2 then follows from it).
  const std::string base = replaced(replaced(sled, "impulse:\n  activate:", "constraints:"), "u2: 0.8, ", "");
  const std::string& by_hand = base;
  const std::string stated = replaced(base, "- {name: knife, expr: \"u2 + a*u3\"}",
                                      "- {name: knife, velocity_zero: {point: K, along: [0, 1, 0], frame: B}}");
  const CompiledModel a = loads(by_hand, "hand.yaml"), b = loads(stated, "stated.yaml");
  for (unsigned seed : {1u, 2u, 3u}) {
    const auto [C1, c1] = rows_at(a, seed);
    const auto [C2, c2] = rows_at(b, seed);
    // Both are a few products of sines and cosines: equal to round-off.
    EXPECT_LT((C1 - C2).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-14);
  }
  // The same impulse through the activation written either way.
  const std::string act = replaced(sled, "- {name: knife, expr: \"u2 + a*u3\"}",
                                   "- {name: knife, velocity_zero: {point: K, along: [0, 1, 0], frame: B}}");
  const CompiledModel s1 = loads(sled, "sled.yaml"), s2 = loads(act, "sled2.yaml");
  const auto r1 = solve_impulse(s1, file_state(s1)), r2 = solve_impulse(s2, file_state(s2));
  EXPECT_LT((r1.u_after - r2.u_after).cwiseAbs().maxCoeff(), 1e-13);  // the same linear solve
}

// A thin disc rolling on the plane z = 0 (z up): contact (x, y), heading psi, lean phi, spin th.
// By hand, the material point at the contact moves with v = (x' - R th' cos psi, y' - R th' sin psi, 0).
std::string rolling_disc(const std::string& constraints, const std::string& contact) {
  return R"(kanedyn: 1
name: rolling disc
parameters: {R: 0.4, m: 2.0, g: 9.81}
coordinates: [x, y, psi, phi, th]
speeds: {ux: x', uy: y', upsi: psi', uphi: phi', uth: th'}
frames:
  N: inertial
  Y: {parent: N, rotation: {axis: [0, 0, 1], angle: psi}}
  L: {parent: Y, rotation: {axis: [1, 0, 0], angle: phi}}
  D: {parent: L, rotation: {axis: [0, 1, 0], angle: th}}
points:
  O: {fixed_in: N}
  C0: {from: O, position: [x, y, 0], frame: N}
  G: {from: C0, position: [0, 0, R], frame: L}
)" + contact +
         R"(
bodies:
  disc: {frame: D, mass_center: G, mass: m, inertia: [0.08, 0.16, 0.08, 0, 0, 0]}
constraints:
)" + constraints;
}

TEST(ConstraintStatements, RollingDiscMatchesHandWrittenRows) {
  const std::string contact =
      "  P: {disc_contact: {center: G, axis: [0, 1, 0], frame: D, radius: R, normal: [0, 0, 1]}}";
  const CompiledModel hand = loads(rolling_disc("  nonholonomic: [\"ux - R*uth*cos(psi)\", \"uy - R*uth*sin(psi)\"]\n"
                                                "  dependent: [ux, uy]\n",
                                                contact),
                                   "hand.yaml");
  const CompiledModel stated =
      loads(rolling_disc("  nonholonomic:\n"
                         "    - {name: roll, velocity_zero: {point: P, body: disc, along: [[1, 0, 0], [0, 1, 0]]}}\n"
                         "  dependent: [ux, uy]\n",
                         contact),
            "stated.yaml");
  EXPECT_EQ(stated.system().partition().row_names, (std::vector<std::string>{"roll.1", "roll.2"}));
  for (unsigned seed : {4u, 5u, 6u}) {
    const auto [C1, c1] = rows_at(hand, seed);
    const auto [C2, c2] = rows_at(stated, seed);
    // The geometric contact point goes through a normalization (sqrt): round-off of a few ulps.
    EXPECT_LT((C1 - C2).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_LT((c1 - c2).cwiseAbs().maxCoeff(), 1e-14);
  }
  // The disc's contact point lies on the plane in every configuration: position_zero holds
  // identically and its velocity row (the geometric point's, vertical) vanishes.
  const CompiledModel on_plane =
      loads(rolling_disc("  holonomic: [{name: ground, position_zero: {point: P, along: [0, 0, 1]}}]\n"
                         "  dependent: [uphi]\n",
                         contact),
            "plane.yaml");
  const auto [Ch, ch] = rows_at(on_plane, 7u);
  EXPECT_LT(Ch.cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT(ch.cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ConstraintStatements, ErrorsNameTheLine) {
  const std::string contact =
      "  P: {disc_contact: {center: G, axis: [0, 1, 0], frame: D, radius: R, normal: [0, 0, 1]}}";
  auto message = [&](const std::string& constraints, const std::string& pt) {
    try {
      loads(rolling_disc(constraints, pt), "disc.yaml");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("  nonholonomic: [{velocity_zero: {point: Q, body: disc}}]\n  dependent: [ux, uy, upsi]\n", contact)
                .find("disc.yaml:19:"),
            std::string::npos);
  EXPECT_NE(message("  nonholonomic: [{velocity_zero: {point: Q, body: disc}}]\n  dependent: [ux, uy, upsi]\n", contact)
                .find("unknown point 'Q'"),
            std::string::npos);
  EXPECT_NE(message("  nonholonomic: [{velocity_zero: {point: P, body: disk}}]\n  dependent: [ux, uy, upsi]\n", contact)
                .find("did you mean 'disc'"),
            std::string::npos);
  const std::string no_body =
      message("  nonholonomic: [{velocity_zero: {point: P, along: [1, 0, 0]}}]\n  dependent: [ux]\n", contact);
  EXPECT_NE(no_body.find("disc.yaml:19:"), std::string::npos) << no_body;
  EXPECT_NE(no_body.find("name the disc's body"), std::string::npos) << no_body;
  const std::string zero = message(
      "  nonholonomic: [{velocity_zero: {point: P, body: disc, along: [0, 0, 0]}}]\n  dependent: [ux]\n", contact);
  EXPECT_NE(zero.find("is zero"), std::string::npos) << zero;
  const std::string both =
      message("  nonholonomic: [{expr: ux, velocity_zero: {point: P, body: disc}}]\n  dependent: [ux]\n", contact);
  EXPECT_NE(both.find("not both"), std::string::npos) << both;
  const std::string no_radius =
      message("  nonholonomic: [ux]\n  dependent: [ux]\n",
              "  P: {disc_contact: {center: G, axis: [0, 1, 0], frame: D, normal: [0, 0, 1]}}");
  EXPECT_NE(no_radius.find("disc.yaml:15:"), std::string::npos) << no_radius;
  EXPECT_NE(no_radius.find("needs 'radius:'"), std::string::npos) << no_radius;
  const std::string count = message(
      "  nonholonomic: [{velocity_zero: {point: P, body: disc, along: [[1, 0, 0], [0, 1, 0]]}}]\n"
      "  dependent: [ux]\n",
      contact);
  EXPECT_NE(count.find("2 constraint(s) need exactly 2 dependent speed(s)"), std::string::npos) << count;
}

}  // namespace
}  // namespace kanedyn
