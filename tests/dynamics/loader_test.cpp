// loads: and simulate: in model files: what they parse to, and the errors a user gets (file:line,
// the offending name, what was expected), also end to end through `kanedyn simulate`.
#include "../support/run_cli.hpp"
#include "kanedyn/io/model_loader.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <fstream>

namespace {

using namespace kanedyn;

const std::string kBall = R"(kanedyn: 1
parameters: {m: 1, g: 9.81}
coordinates: [y]
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [0, y, 0], frame: N}
particles:
  P: {mass: m}
)";

std::string error_of(const std::string& yaml) {
  try {
    io::load_model_from_string(yaml, "model.yaml");
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(DynamicsLoader, ParsesLoadsAndSimulate) {
  const model::Description d = io::load_model_from_string(kBall + R"(loads:
  gravity: [0, -g, 0]
  forces: [{point: P, force: [0, "-0.1*u1", 0]}]
  springs: [{between: [O, P], stiffness: 10, length: 0.5, damping: 0.2}]
simulate:
  duration: 2
  integrator: {method: rk4, step: 0.001}
  contacts: [{name: floor, point: P, gap: y, normal: [0, 1, 0], restitution: 0.5}]
  events: [{name: top, when: u1, direction: falling, terminal: true}]
)",
                                                          "model.yaml");
  ASSERT_TRUE(d.loads.gravity);
  EXPECT_EQ(d.loads.forces.size(), 1u);
  EXPECT_EQ(d.loads.springs[0].point_b, "P");
  ASSERT_TRUE(d.simulate);
  EXPECT_EQ(d.simulate->method, std::optional(integrate::Method::rk4));
  EXPECT_DOUBLE_EQ(d.simulate->step, 0.001);
  EXPECT_DOUBLE_EQ(d.simulate->output, 0.002);      // duration / 1000 by default
  EXPECT_EQ(d.simulate->contacts[0].point_b, "O");  // a one-point contact strikes the fixed point
  EXPECT_DOUBLE_EQ(d.simulate->contacts[0].rest_speed, 1e-3);
  EXPECT_EQ(d.simulate->events[0].direction, model::EventDirection::falling);
  EXPECT_TRUE(d.simulate->events[0].terminal);
}

TEST(DynamicsLoader, ErrorsNameTheLineTheItemAndWhatWasExpected) {
  struct Case {
    std::string tail, expected;
  };
  const std::vector<Case> cases = {
      {"simulate: {duration: 1, integrater: {method: bdf}}\n",
       "model.yaml:10:25: error: unknown key 'integrater' in simulate; did you mean 'integrator'?"},
      {"simulate: {duration: 1, integrator: {method: euler}}\n",
       "model.yaml:10:46: error: integrator method 'euler': expected 'erk', 'bdf', 'adams' or 'rk4'"},
      {"simulate: {duration: -1}\n", "model.yaml:10:22: error: simulate duration must be positive, got -1"},
      {"simulate: {duration: 1, integrator: {method: bdf, step: 0.1}}\n",
       "integrator step: only the fixed-step method rk4 takes 'step:'"},
      {"simulate:\n  duration: 1\n  contacts: [{name: floor, point: P, gap: y, normal: [0, 1, 0], restitution: 1.5}]\n",
       "model.yaml:12:78: error: contact 'floor': restitution must lie in [0, 1], got 1.5"},
      {"simulate:\n  duration: 1\n  contacts: [{name: floor, point: Q, gap: y, normal: [0, 1, 0], restitution: 0.5}]\n",
       "contact 'floor': unknown point 'Q'; did you mean 'O'?"},
      {"simulate:\n  duration: 1\n  contacts: [{name: floor, point: P, gap: yy, normal: [0, 1, 0], restitution: 0.5}]\n",
       "unknown name 'yy'"},
      {"simulate:\n  duration: 1\n  events: [{name: e, when: u1, deactivate: [lokc]}]\n",
       "model.yaml:12:45: error: event 'e': cannot deactivate 'lokc': it is not a named constraint"},
      {"simulate:\n  duration: 1\n  active: [lokc]\n  events: [{name: e, when: y, activate: {holonomic: [{name: lock, expr: y}], dependent: [u1]}}]\n",
       "model.yaml:12:12: error: simulate active: 'lokc' is not a named constraint of any event's activate:; did you mean 'lock'?"},
      {"simulate:\n  duration: 1\n  events: [{name: e, when: y, direction: up}]\n",
       "event 'e': direction 'up': expected 'rising', 'falling' or 'any'"},
      {"loads: {gravity: [0, -y, 0]}\n", "model.yaml:10:23: error: gravity component 2 may not use coordinate 'y'"},
      {"loads: {forces: [{point: R, force: [0, 1, 0]}]}\n",
       "model.yaml:10:26: error: force: unknown point 'R'; did you mean 'O'?"},
      {"loads: {torques: [{body: B, torque: [0, 0, 1]}]}\n", "torque: unknown body 'B'"},
      {"loads: {springs: [{between: [P], stiffness: 1}]}\n", "spring 'between:' must be [P, Q], two points"},
      {"loads: {gravty: [0, -g, 0]}\n", "unknown key 'gravty' in loads; did you mean 'gravity'?"},
  };
  for (const auto& c : cases)
    EXPECT_NE(error_of(kBall + c.tail).find(c.expected), std::string::npos)
        << c.tail << "\n got: " << error_of(kBall + c.tail);
}

using kanedyn::testing_support::CliRun;
CliRun cli(const std::string& args) { return kanedyn::testing_support::run_cli(args); }

const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";

TEST(DynamicsCli, SimulateJsonHasTheStableKeys) {
  const std::string csv = testing::TempDir() + "ball.csv";
  const CliRun r = cli("simulate " + kExamples + "bouncing_ball.yaml --json --csv " + csv + " --set duration_unused=1");
  EXPECT_EQ(r.status, 1);  // an override must name something that exists
  EXPECT_NE(r.out.find("--set duration_unused: no parameter, coordinate, speed or 'time'"), std::string::npos) << r.out;

  const CliRun ok = cli("simulate " + kExamples + "bouncing_ball.yaml --json --csv " + csv);
  ASSERT_EQ(ok.status, 0) << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  for (const char* key : {"final", "events", "energy", "max_constraint_residual"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["final"]["time"].get<double>(), 6.0);
  EXPECT_TRUE(j["final"]["coordinates"].contains("y"));
  EXPECT_TRUE(j["final"]["speeds"].contains("v"));
  EXPECT_EQ(j["events"][0]["name"], "floor");
  EXPECT_EQ(j["events"][0]["kind"], "impact");
  EXPECT_NEAR(j["events"][0]["time"].get<double>(), std::sqrt(2 / 9.81), 1e-9);  // fall from 1 m
  EXPECT_NEAR(j["energy"]["initial"].get<double>(), 9.81, 1e-12);                // m g h
  std::ifstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,y,v,energy,residual_position,residual_velocity");
}

TEST(DynamicsCli, ErrorsExitNonZeroWithAMessage) {
  const CliRun none = cli("simulate " + kExamples + "fourbar.yaml");
  EXPECT_EQ(none.status, 1);
  EXPECT_NE(none.out.find("has no 'simulate:' section"), std::string::npos) << none.out;
  const CliRun signal =
      cli("simulate " + kExamples + "pendulum.yaml --plot " + testing::TempDir() + "p.svg --signals q2");
  EXPECT_EQ(signal.status, 1);
  EXPECT_NE(signal.out.find("--signals: no signal 'q2'"), std::string::npos) << signal.out;
}

TEST(DynamicsCli, PlotsThroughGnuplot) {
  // A missing gnuplot fails the test (as tests/attitude/plot_test.cpp), never skips it.
  ASSERT_EQ(std::system("command -v gnuplot > /dev/null 2>&1"), 0)
      << "gnuplot is not installed (Debian: apt-get install gnuplot-nox)";
  const std::string svg = testing::TempDir() + "ball.svg";
  std::remove(svg.c_str());
  const CliRun r = cli("simulate " + kExamples + "bouncing_ball.yaml --plot " + svg + " --signals y,energy");
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream in(svg);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos);
}

TEST(DynamicsCli, EquationsPrintTheNonminimalForm) {
  const CliRun r = cli("equations " + kExamples + "pendulum.yaml");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("[A1; A2 Q] u' = [B' - A1' u; A2 (F - L)]"), std::string::npos) << r.out;
  // F = -m g l sin(q1) for u1 = q1'; L = 0 (no velocity-dependent inertia terms).
  // (GiNaC orders the factors of a product by symbol creation, so check the factors, not one spelling.)
  const auto at = r.out.find("F[u1] = -");
  ASSERT_NE(at, std::string::npos) << r.out;
  const std::string F = r.out.substr(at, r.out.find('\n', at) - at);
  for (const char* factor : {"sin(q1)", "l", "m", "g"}) EXPECT_NE(F.find(factor), std::string::npos) << F;
  EXPECT_EQ(F.find('+'), std::string::npos) << F;
  EXPECT_NE(r.out.find("L[u1] = 0"), std::string::npos) << r.out;
}

}  // namespace
