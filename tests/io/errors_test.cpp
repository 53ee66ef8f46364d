// Every user error the loader and the state preparation report: message, location, and that
// nothing else escapes (no crash, no foreign exception type).
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace kanedyn {
namespace {

std::string fourbar() {
  std::ifstream in(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(const std::string& from, const std::string& to) {
  std::string text = fourbar();
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Loads, derives, prepares the state and solves the impulse: the whole path a user runs.
void run(const std::string& text, const io::Overrides& overrides = {}) {
  const CompiledModel m = loads(text, "model.yaml", overrides);
  const kane::State state = file_state(m);
  if (m.has_impulse()) solve_impulse(m, state);
}

struct Expected {
  std::string message;  // a substring of the message
  int line;             // 0: not checked
};

Error error_of(const std::string& text, const io::Overrides& overrides = {}) {
  try {
    run(text, overrides);
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return Error("none");
}

void expect_error(const std::string& text, const Expected& want, const io::Overrides& overrides = {}) {
  const Error e = error_of(text, overrides);
  EXPECT_NE(std::string(e.what()).find(want.message), std::string::npos)
      << "message: " << e.what() << "\nwanted: " << want.message;
  if (want.line) {
    EXPECT_EQ(e.where().line, want.line) << e.what();
    EXPECT_EQ(e.where().file, "model.yaml") << e.what();
  }
}

// Lines below refer to examples/fourbar.yaml (the acceptance file, verbatim from the format).
TEST(LoaderErrors, YamlSyntax) {
  expect_error(replaced("frames:\n  N: inertial", "frames:\n  N: [inertial"), {"YAML syntax", 0});
}

TEST(LoaderErrors, UnknownSymbolNamesTheNearestOne) {
  expect_error(replaced("- q2^2 + q3^2 - L3^2", "- q2^2 + q3^2 - L33^2"),
               {"unknown name 'L33'; did you mean 'L3'?", 28});
  const Error e = error_of(replaced("- q2^2 + q3^2 - L3^2", "- q2^2 + q3^2 - L33^2"));
  EXPECT_EQ(e.where().column, 7 + 14);  // the item starts at column 7; 'L33' is 14 characters in
}

TEST(LoaderErrors, UnknownFunction) {
  expect_error(replaced("sqrt(L2^2", "sqr(L2^2"), {"unknown function 'sqr'; did you mean 'sqrt'?", 29});
}

TEST(LoaderErrors, UnknownKeyNamesTheNearestKey) {
  expect_error(replaced("particles:", "partcles:"),
               {"unknown key 'partcles' in the model; did you mean 'particles'?", 21});
}

TEST(LoaderErrors, SpeedNotLinearInRates) {
  expect_error(replaced("u1: L1*q1'", "u1: L1*q1'^2"), {"speed 'u1' must be linear in the coordinate rates", 7});
}

TEST(LoaderErrors, RatesAreNotAllowedInPositions) {
  expect_error(replaced("[q2, q3, 0]", "[q2', q3, 0]"), {"may not use coordinate rate 'q2''", 18});
}

TEST(LoaderErrors, DependentSpeedsTheConstraintsCannotBeSolvedFor) {
  // u4 (the striker) appears in no constraint: C_D is singular and a working choice is offered.
  std::string text = replaced("dependent: [u2, u3]", "dependent: [u2, u4]");
  text.replace(text.find("speeds: {u1: 0, u4: 5}"), 22, "speeds: {u1: 0, u3: 0}");
  expect_error(text, {"cannot be solved for the dependent speeds [u2, u4]", 27});
  EXPECT_NE(std::string(error_of(text).what()).find("a choice that works here is ["), std::string::npos);
}

TEST(LoaderErrors, RedundantConstraintsAreNamed) {
  std::string text = replaced("  dependent: [u2, u3]", "    - 2*q2^2 + 2*q3^2 - 2*L3^2\n  dependent: [u1, u2, u3]");
  text.replace(text.find("solve: [q2, q3]"), 15, "solve: [q1, q2, q3]");
  text.replace(text.find("speeds: {u1: 0, u4: 5}"), 22, "speeds: {u4: 5}");
  expect_error(text, {"the holonomic constraints are redundant at this configuration", 34});
  // holonomic[3] is twice holonomic[1]: either one may be named as the dependent one.
  const std::string message = error_of(text).what();
  EXPECT_TRUE(message.find("holonomic[3]") != std::string::npos || message.find("holonomic[1]") != std::string::npos)
      << message;
}

TEST(LoaderErrors, NegativeMass) {
  expect_error(replaced("P2: {mass: m2}", "P2: {mass: -m2}"), {"mass of particle 'P2' must be positive", 23});
}

TEST(LoaderErrors, InertiaNotPositiveDefinite) {
  const std::string body =
      "bodies:\n  B: {frame: N, mass_center: P2, mass: 1, inertia: [1, 2, 2, 3, 0, 0]}\n\nconstraints:";
  expect_error(replaced("constraints:", body), {"inertia of body 'B' is not positive definite", 27});
}

TEST(LoaderErrors, InertiaViolatingTheTriangleInequality) {
  // Positive definite, but no mass distribution has principal moments (1, 1, 3): 3 > 1 + 1.
  const std::string body =
      "bodies:\n  B: {frame: N, mass_center: P2, mass: 1, inertia: [1, 1, 3, 0, 0, 0]}\n\nconstraints:";
  expect_error(replaced("constraints:", body), {"violate the triangle inequality", 27});
}

TEST(LoaderErrors, InertiaNotSymmetric) {
  const std::string body =
      "bodies:\n  B: {frame: N, mass_center: P2, mass: 1, inertia: [[2, 0.1, 0], [0, 2, 0], [0, 0, 2]]}\n\nconstraints:";
  expect_error(replaced("constraints:", body), {"is not symmetric: Ixy = 0.100000 but Iyx = 0.000000", 27});
}

TEST(LoaderErrors, RestitutionOutsideUnitInterval) {
  expect_error(replaced("restitution: 0.8", "restitution: 1.5"), {"restitution must lie in [0, 1], got 1.5", 42});
}

TEST(LoaderErrors, StateViolatingTheHolonomicConstraintsReportsTheResidual) {
  std::string text = replaced("  solve: [q2, q3]", "");
  expect_error(text, {"state violates holonomic constraint 'holonomic[2]' (residual", 33});
}

TEST(LoaderErrors, NewtonFailureSaysWhy) {
  // With L2 = 0.5 the coupler cannot reach: no assembly exists at q1 = 0.2.
  expect_error(fourbar(), {"the holonomic constraints could not be solved for [q2, q3]", 33}, {{"L2", 0.5}});
}

TEST(LoaderErrors, SetOfAnUnknownName) {
  expect_error(fourbar(), {"--set m4: no parameter, coordinate, speed or 'time' of that name", 0}, {{"m4", 1.0}});
}

TEST(LoaderErrors, MissingFile) {
  try {
    io::load_model("/nonexistent/model.yaml");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open model file '/nonexistent/model.yaml'"), std::string::npos);
  }
}

TEST(LoaderErrors, QuaternionMustBeUnitAtTheState) {
  const std::string text = R"(kanedyn: 1
parameters: {m: 1}
coordinates: [e0, e1, e2, e3]
speeds: [w1, w2, w3]
kinematics:
  e0': -0.5*(e1*w1 + e2*w2 + e3*w3)
  e1': 0.5*(e0*w1 - e3*w2 + e2*w3)
  e2': 0.5*(e3*w1 + e0*w2 - e1*w3)
  e3': 0.5*(-e2*w1 + e1*w2 + e0*w3)
frames:
  N: inertial
  B: {parent: N, rotation: {quaternion: [e0, e1, e2, e3]}}
points:
  O: {fixed_in: N}
bodies:
  body: {frame: B, mass_center: O, mass: m, inertia: [1, 2, 3, 0, 0, 0]}
state:
  coordinates: {e0: 1, e1: 0.1, e2: 0, e3: 0}
)";
  expect_error(text, {"frame 'B': the quaternion has norm 1.004987562112089 (|q| - 1 = 0.00499)", 12});  // sqrt(1.01)
}

TEST(LoaderErrors, DependentSpeedCountMustMatch) {
  expect_error(replaced("dependent: [u2, u3]", "dependent: [u2]"),
               {"2 constraint(s) need exactly 2 dependent speed(s), got 1", 30});
}

TEST(LoaderErrors, ActivatedHolonomicConstraintMustHold) {
  const std::string text = replaced("impulse:\n", "impulse:\n  activate: {holonomic: [\"y3 - 1\"], dependent: [u4]}\n");
  expect_error(text, {"activated holonomic constraint 'holonomic[3]' does not hold at the state", 0});
}

// A corpus of damaged versions of the acceptance file: every one either loads or fails with a
// kanedyn::Error; nothing else may escape, nothing may crash.
TEST(LoaderRobustness, DamagedFilesNeverEscapeAsAnythingButError) {
  const std::string base = fourbar();
  std::vector<std::string> corpus;
  std::istringstream lines(base);
  std::vector<std::string> all;
  for (std::string l; std::getline(lines, l);) all.push_back(l);
  for (std::size_t skip = 0; skip < all.size(); ++skip) {  // each line deleted in turn
    std::string t;
    for (std::size_t i = 0; i < all.size(); ++i)
      if (i != skip) t += all[i] + "\n";
    corpus.push_back(t);
  }
  for (std::size_t cut = 0; cut < base.size(); cut += 37) corpus.push_back(base.substr(0, cut));  // truncations
  const std::string junk[] = {"[", "]", "{", ":", "-", "'", "\"", "*", "^", "(", ")", "0", "nan", "1e999", "~", "!!"};
  for (std::size_t pos = 5, k = 0; pos < base.size(); pos += 23, ++k) {  // single-character damage
    std::string t = base;
    t.replace(pos, 1, junk[k % std::size(junk)]);
    corpus.push_back(t);
  }
  int errors = 0, loaded = 0;
  for (const auto& text : corpus) {
    try {
      run(text);
      ++loaded;
    } catch (const Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "foreign exception " << e.what() << " for:\n" << text;
    }
  }
  EXPECT_GT(errors, static_cast<int>(corpus.size()) / 2);  // most damage must be detected
  EXPECT_GT(loaded, 0);                                    // comment-only damage still loads
}

}  // namespace
}  // namespace kanedyn
