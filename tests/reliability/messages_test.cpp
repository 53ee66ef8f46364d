// The newcomer's friction list of issue 12: messages that misled a user writing mechanisms from the
// docs alone. Each must say where the problem is and what to write instead.
#include "../support/run_cli.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace kanedyn;

const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";

// The error message of loading (and compiling) yaml, or "" if it loads.
std::string load_error(const std::string& yaml) {
  try {
    (void)loads(yaml, "model.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// A pendulum of length l; `extra` is appended (definitions, bodies, ...), `position` is P's.
std::string pendulum(const std::string& extra, const std::string& position = "[l*sin(q1), -l*cos(q1), 0]") {
  return "kanedyn: 1\nparameters: {l: 1.0, m: 1.0}\ncoordinates: [q1]\nspeeds: {u1: q1'}\nframes: {N: inertial}\n"
         "points:\n  O: {fixed_in: N}\n  P: {from: O, position: " +
         position + ", frame: N}\nparticles:\n  P: {mass: m}\n" + extra;
}

TEST(Messages, DefinitionUsedBeforeItIsDefinedSaysSo) {
  const std::string err = load_error(pendulum("definitions:\n  a: 2*b\n  b: l/2\n"));
  EXPECT_NE(err.find("model.yaml:12:8: error: definition 'a' uses 'b', which is defined after it (model.yaml:13:3); "
                     "definitions are read in order: move 'b' above 'a'"),
            std::string::npos)
      << err;
}

TEST(Messages, ATabInTheIndentationIsNamed) {
  std::string yaml = pendulum("");
  yaml.replace(yaml.find("  P: {from"), 2, "\t");
  const std::string err = load_error(yaml);
  EXPECT_NE(err.find("model.yaml:8:1: error: YAML syntax: a tab in the indentation (YAML indents with spaces only)"),
            std::string::npos)
      << err;
}

TEST(Messages, AnUnquotedCommaInAFlowSequenceSaysQuoteIt) {
  const std::string err = load_error(pendulum("", "[atan2(q1, 1), 0, 0]"));
  EXPECT_NE(err.find("model.yaml:8:27: error: point 'P' position has 4 components; 'atan2(q1' looks like"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("'atan2(q1' looks like part of an expression that YAML split at a comma"), std::string::npos)
      << err;
  EXPECT_NE(err.find("quote the whole expression"), std::string::npos) << err;
}

TEST(Messages, AnUnquotedCommaInAFlowMappingIsNotAnUnknownKey) {
  std::string yaml = pendulum("");
  yaml.replace(yaml.find("frames: {N: inertial}"), 21,
               "frames: {N: inertial, A: {parent: N, rotation: {axis: [0, 0, 1], angle: atan2(q1, 1)}}}");
  const std::string err = load_error(yaml);
  EXPECT_NE(err.find("unknown key '1)'"), std::string::npos) << err;
  EXPECT_NE(err.find("looks like part of an expression that YAML split at a comma"), std::string::npos) << err;
  EXPECT_EQ(err.find("did you mean"), std::string::npos) << err;
}

TEST(Messages, PlanarInertiaGetsTheLaminaHint) {
  const std::string err =
      load_error(pendulum("bodies:\n  rod: {frame: N, mass_center: P, mass: m, inertia: [0, 0, 0.5, 0, 0, 0]}\n"));
  EXPECT_NE(err.find("is not positive definite"), std::string::npos) << err;
  EXPECT_NE(err.find("For a planar body that turns about z only Izz matters"), std::string::npos) << err;
  EXPECT_NE(err.find("[0.25, 0.25, 0.5]"), std::string::npos) << err;
  const std::string three =
      load_error(pendulum("bodies:\n  rod: {frame: N, mass_center: P, mass: m, inertia: [0, 0, 0.5]}\n"));
  EXPECT_NE(three.find("inertia of body 'rod' has 3 entries; give the products of inertia too: [0, 0, 0.5, 0, 0, 0]"),
            std::string::npos)
      << three;
  // The suggestion is itself accepted (a lamina: Izz = Ixx + Iyy).
  EXPECT_EQ(load_error(pendulum("bodies:\n  rod: {frame: N, mass_center: P, mass: m, inertia: [0.25, 0.25, 0.5, 0, "
                                "0, 0]}\n")),
            "");
}

TEST(Messages, QuaternionNormPrintsEnoughDigits) {
  const auto r = testing_support::run_cli("simulate " + kExamples + "spinning_body.yaml --set e0=0.999999998");
  EXPECT_EQ(r.status, 1) << r.out;
  // 17 digits (the double nearest 1 - 2e-9, as sqrt rounds it) and the deviation itself.
  EXPECT_NE(r.out.find("spinning_body.yaml:16:28: error: frame 'B': the quaternion has norm 0.999999997999999"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("(|q| - 1 = -2e-09)"), std::string::npos) << r.out;
}

TEST(Messages, JsonNamesTheColumnsOfT) {
  const auto r = testing_support::run_cli("impulse " + kExamples + "fourbar.yaml --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["T_columns"], nlohmann::json({"u1", "u2", "u3", "u4"}));  // the order of speeds:
  EXPECT_EQ(j["T"][0].size(), 4u);
}

TEST(Messages, AConstraintThatDoesWorkIsNotCalledUnphysical) {
  // A particle at rest caught by a belt moving at v = 2 m/s (u1 - v = 0 activates): it gains
  // 1/2 m v^2 = 2 J from the belt's work, which is physical; only an impact that gains energy is
  // suspect.
  const std::string yaml = R"(kanedyn: 1
parameters: {m: 1.0, v: 2.0}
coordinates: [x]
speeds: {u1: x'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [x, 0, 0], frame: N}
particles:
  P: {mass: m}
state:
  coordinates: {x: 0}
  speeds: {u1: 0}
impulse:
  activate: {nonholonomic: ["u1 - v"], dependent: [u1]}
)";
  const CompiledModel m = loads(yaml, "belt.yaml");
  const impulse::Result r = solve_impulse(m, file_state(m));
  EXPECT_NEAR(r.kinetic_energy_after, 2.0, 1e-12);  // the belt's speed, to round-off
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
}

TEST(Messages, AStateWithoutSpeedsIsAWarning) {
  const std::string path = ::testing::TempDir() + "no_speeds.yaml";
  std::ofstream(path) << pendulum("state:\n  coordinates: {q1: 0.5}\nsimulate: {duration: 0.1}\n");
  const auto r = testing_support::run_cli("simulate " + path);
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("kanedyn: warning: " + path +
                       ":12:3: the state gives no speeds, so every speed starts at 0 (write state: speeds: {u1: ...}"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find("-0.0"), std::string::npos) << r.out;  // never a negative zero
  std::ofstream(path) << pendulum("state:\n  coordinates: {q1: 0.5}\n  speeds: {u1: 0}\nsimulate: {duration: 0.1}\n");
  EXPECT_EQ(testing_support::run_cli("simulate " + path).out.find("warning"), std::string::npos);
}

TEST(Messages, RestitutionMayBeAParameterSoSetReachesIt) {
  const std::string yaml = pendulum(
      "impulse:\n  impacts: [{name: R, points: [P, O], normal: [0, 1, 0], restitution: e}]\n"
      "simulate:\n  duration: 1\n  contacts: [{name: floor, point: P, gap: q1, normal: [1, 0, 0], "
      "restitution: e/2}]\n");
  std::string with_e = yaml;
  with_e.replace(with_e.find("m: 1.0}"), 7, "m: 1.0, e: 0.6}");
  const CompiledModel m = loads(with_e, "model.yaml", {{"e", 0.5}});
  EXPECT_EQ(m.description().impulse->impacts[0].restitution.text, "e");
  EXPECT_EQ(m.description().simulate->contacts[0].restitution.text, "e/2");
  // Out of range through the parameter: the message shows the expression and its value.
  try {
    (void)loads(with_e, "model.yaml", {{"e", 4}});
    ADD_FAILURE() << "restitution 4 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("restitution must lie in [0, 1], got e = 4"), std::string::npos) << e.what();
  }
}

// The impulse problem's own errors carry the model file's location: the activated constraint that
// does not hold, the redundant impacts, the redundant activated constraints.
std::string impulse_error(const std::string& yaml, const std::string& name, const Overrides& overrides = {}) {
  try {
    const CompiledModel m = loads(yaml, name, overrides);
    (void)solve_impulse(m, file_state(m));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

std::string example(const std::string& name) {
  std::ifstream f(kExamples + name);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

TEST(Messages, AnActivatedConstraintThatDoesNotHoldIsLocated) {
  // joint_lock.yaml locks the elbow at q2 = qlock = 0.5; at q2 = 0.7 the lock cannot engage.
  const std::string yaml = example("joint_lock.yaml");
  EXPECT_EQ(impulse_error(yaml, "lock.yaml"), "");
  const std::string err = impulse_error(yaml, "lock.yaml", {{"q2", 0.7}});
  EXPECT_NE(err.find("lock.yaml:39:"), std::string::npos) << err;  // the line of {name: lock, expr: ...}
  EXPECT_NE(err.find("activated holonomic constraint 'lock' does not hold at the state (residual 0.2"),
            std::string::npos)
      << err;
}

TEST(Messages, RedundantImpactsAreLocated) {
  // A second impact on the same pair along the same normal: the two normal speeds are one.
  std::string yaml = example("fourbar.yaml");
  yaml.replace(yaml.find("      restitution: 0.8"), 22,
               "      restitution: 0.8\n    - {name: R2, points: [P1, P3], normal: [0, 1, 0], restitution: 0.8}");
  const std::string err = impulse_error(yaml, "two.yaml");
  EXPECT_NE(err.find("two.yaml:39:7: error: the impacts are redundant"), std::string::npos) << err;
  EXPECT_NE(err.find("(R, R2 at two.yaml:43:7)"), std::string::npos) << err;
}

TEST(Messages, RedundantActivatedConstraintsAreLocated) {
  // Two locks of the same elbow: their rows after the instant are proportional.
  std::string yaml = example("joint_lock.yaml");
  yaml.replace(yaml.find("    dependent: [u2]"), 19,
               "      - {name: lock2, expr: \"2*q2 - 2*qlock\"}\n    dependent: [u2, u1]");
  const std::string err = impulse_error(yaml, "locks.yaml");
  EXPECT_NE(err.find("locks.yaml:39:"), std::string::npos) << err;
  EXPECT_NE(err.find("the constraints are redundant at this configuration"), std::string::npos) << err;
  EXPECT_NE(err.find("with those activated"), std::string::npos) << err;
}

// Issue 30 (c) 1: a fixed number of 7 decimals in a column of 14 filled it from |x| >= 1e6 on
// (-1e7 was "-10000000.0000000298760.6027848" with its neighbour). Every row of the table splits
// at blanks into its name and numbers that read back whole.
void expect_columns_apart(const std::string& table) {
  std::istringstream lines(table);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::vector<std::string> w{std::istream_iterator<std::string>(words), {}};
    const bool speed_row = w.size() >= 3 && line.rfind("  u", 0) == 0;
    const bool matrix_row = !w.empty() && w.front() == "[";
    if (!speed_row && !matrix_row) continue;
    ++rows;
    for (std::size_t i = 1; i < w.size(); ++i) {
      if (w[i] == "dependent" || w[i] == "]") continue;
      char* end = nullptr;
      std::strtod(w[i].c_str(), &end);
      EXPECT_EQ(*end, '\0') << "'" << w[i] << "' is not one number in\n" << line;
    }
  }
  EXPECT_GT(rows, 0) << table;
}

TEST(Messages, TableColumnsStayApartAtLargeValues) {
  const auto r = testing_support::run_cli("impulse " + kExamples + "fourbar.yaml --set u4=-1e7");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("-1.000000e+07"), std::string::npos) << r.out;
  expect_columns_apart(r.out);
  const auto crank =
      testing_support::run_cli("impulse " + std::string(KANEDYN_SOURCE_DIR) +
                               "/tests/data/slider_crank_near_dead_centre.yaml --set q1=1e-9 --set xs=1.3");
  ASSERT_EQ(crank.status, 0) << crank.out;
  expect_columns_apart(crank.out);
}

// Issue 30 (c) 13: 1e-9 rad from the dead centre cond(T) is 8.75e9 and the constraint residual
// after the impact 7.75e-7; the solve passed without a word.
TEST(Messages, ANearlySingularTIsWarned) {
  const std::string file = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/slider_crank_near_dead_centre.yaml";
  const auto near = testing_support::run_cli("impulse " + file + " --set q1=1e-9 --set xs=1.3 --json");
  ASSERT_EQ(near.status, 0) << near.out;
  EXPECT_NE(near.out.find("T is nearly singular (pivot ratio 1.17e-09"), std::string::npos) << near.out;
  EXPECT_NE(near.out.find("close to one where the constraints or the mass matrix lose rank"), std::string::npos)
      << near.out;
  // The file's own state, half a radian from the dead centre, is well conditioned.
  const auto away = testing_support::run_cli("impulse " + file);
  ASSERT_EQ(away.status, 0) << away.out;
  EXPECT_EQ(away.out.find("nearly singular"), std::string::npos) << away.out;
}

}  // namespace
