// Scenario files: the example loads; every kind of bad input gets file:line, the offending name
// and what was expected.
#include "kanedyn/attitude/scenario.hpp"
#include "kanedyn/io/attitude_readers.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace kanedyn::attitude;

namespace {
const std::string kHeader = "kanedyn: 1\nname: test\nattitude:\n";
const std::string kGood =
    "  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]\n"
    "  initial: {axis: [1, 1, 1], angle: 2.0, rates: [0.05, -0.05, 0.02]}\n"
    "  disturbance: {constant: [0.005, -0.003, 0.004]}\n"
    "  duration: 300\n"
    "  step: 0.01\n"
    "  controllers:\n"
    "    - {name: vfpd, type: velocity-free-pd, kp: 1, kd: 10, a: 1, b: 1}\n"
    "    - {name: vfpi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}\n";

// Loads `body` (the attitude section) and returns the error message, or "" if it loaded.
std::string error_of(const std::string& body) {
  try {
    kanedyn::io::load_scenario_from_string(kHeader + body, "case.yaml");
  } catch (const kanedyn::Error& e) {
    return e.what();
  }
  return "";
}
void expect_error(const std::string& body, const std::string& where, const std::vector<std::string>& parts) {
  const std::string msg = error_of(body);
  ASSERT_FALSE(msg.empty()) << "no error for:\n" << body;
  EXPECT_EQ(msg.rfind(where, 0), 0u) << msg;  // starts with file:line:column
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "missing '" << p << "' in: " << msg;
}
std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto i = s.find(from);
  EXPECT_NE(i, std::string::npos) << from;
  return s.replace(i, from.size(), to);
}
}  // namespace

TEST(Scenario, ExampleLoads) {
  const Scenario s = kanedyn::io::load_scenario(std::string(KANEDYN_SOURCE_DIR) + "/examples/attitude/pd_vs_pi.yaml");
  EXPECT_EQ(s.name, "PD vs PI under a constant disturbance");
  ASSERT_EQ(s.controllers.size(), 2u);
  EXPECT_EQ(s.controllers[1].name, "vfpi");
  EXPECT_TRUE(std::holds_alternative<VelocityFreePi>(s.controllers[1].law));
  EXPECT_EQ(s.integrator.method, Method::rk4);
  EXPECT_DOUBLE_EQ(s.integrator.step, 0.01);
  EXPECT_DOUBLE_EQ(s.plant.body.J_B(0, 1), 1.2);
  EXPECT_NEAR(s.q0_NB.eta, std::cos(1.0), 1e-15);
  EXPECT_NEAR(s.q0_NB.eps.x(), std::sin(1.0) / std::sqrt(3.0), 1e-15);
  EXPECT_DOUBLE_EQ(s.plant.disturbance.constant.y(), -0.003);
}

TEST(Scenario, AttitudeForms) {
  // The same attitude (90° about z) four ways; scalar-last only when asked for.
  const std::string rest =
      "  duration: 1\n  controllers: [{type: full-state-pd, kp: 1, kd: 1}]\n  inertia: [1, 2, 3]\n";
  const char* forms[] = {
      "{axis: [0, 0, 1], angle: 1.5707963267948966}", "{quaternion: [0.7071067811865476, 0, 0, 0.7071067811865476]}",
      "{quaternion: [0, 0, 0.7071067811865476, 0.7071067811865476], scalar: last}",
      "{mrp: [0, 0, 0.41421356237309503]}", "{euler: {sequence: zyx, angles: [1.5707963267948966, 0, 0]}}"};
  for (const char* f : forms) {
    const Scenario s = kanedyn::io::load_scenario_from_string(kHeader + "  initial: " + f + "\n" + rest, "forms.yaml");
    EXPECT_NEAR(s.q0_NB.eta, std::sqrt(0.5), 1e-15) << f;
    EXPECT_NEAR(s.q0_NB.eps.z(), std::sqrt(0.5), 1e-15) << f;
  }
  const Scenario cv = kanedyn::io::load_scenario_from_string(kHeader + "  tolerance: 1e-8\n" + rest, "cvode.yaml");
  EXPECT_EQ(cv.integrator.method, Method::bdf);
}

TEST(Scenario, ErrorsNameLineKeyAndExpectation) {
  expect_error(replace(kGood, "  step: 0.01", "  stpe: 0.01"), "case.yaml:8:3",
               {"unknown key 'stpe'", "did you mean 'step'"});
  expect_error(replace(kGood, "kd: 10, a: 1, b: 1}\n    - {name: vfpi", "kd: 10, a: 1}\n    - {name: vfpi"),
               "case.yaml:10:7", {"controller 'vfpd'", "missing gain 'b'"});
  expect_error(replace(kGood, "ki: 0.05", "ki: 6"), "case.yaml:11:", {"controller 'vfpi'", "ki = 6", "a b kd / 2 = 5"});
  expect_error(replace(kGood, "kp: 1, kd: 10, a", "kp: -1, kd: 10, a"), "case.yaml:10:", {"gain kp must be positive"});
  expect_error(replace(kGood, "type: velocity-free-pd", "type: velocity-free-p"),
               "case.yaml:10:", {"unknown controller type", "did you mean 'velocity-free-pd'"});
  expect_error(replace(kGood, "kd: 10, a: 1, b: 1}", "kd: 10, ki: 1, a: 1, b: 1}"),
               "case.yaml:10:", {"unknown key 'ki'", "velocity-free-pd"});
  expect_error(replace(kGood, "name: vfpi", "name: vfpd"), "case.yaml:11:", {"'vfpd' is used twice"});
  expect_error(replace(kGood, "[0.9, 1.4, 15]]", "[0.9, 1.4, -15]]"), "case.yaml:4:", {"positive definite"});
  expect_error(replace(kGood, "[1.2, 17, 1.4]", "[1.3, 17, 1.4]"), "case.yaml:4:", {"symmetric"});
  expect_error(replace(kGood, "angle: 2.0", "angle: two"), "case.yaml:5:", {"initial.angle", "'two'"});
  expect_error(replace(kGood, "{axis: [1, 1, 1], angle: 2.0,", "{quaternion: [1, 0.1, 0, 0],"),
               "case.yaml:5:", {"unit norm"});
  expect_error(replace(kGood, "{axis: [1, 1, 1], angle: 2.0,", "{quaternion: [1, 0, 0, 0], scalar: end,"),
               "case.yaml:5:", {"initial.scalar", "'first'", "'last'"});
  expect_error(replace(kGood, "{constant: [0.005, -0.003, 0.004]}", "{expression: [\"0.01*sin(w*t)\", 0, 0]}"),
               "case.yaml:6:", {"'w'"});
  expect_error(replace(kGood, "  step: 0.01", "  step: 0.01\n  tolerance: 1e-9"),
               "case.yaml:9:", {"either 'step'", "not both"});
  expect_error(replace(kGood, "  duration: 300\n", ""), "case.yaml:4:", {"missing 'duration'"});
  expect_error(replace(kGood, "[1.2, 17, 1.4]", "[1.2, 17]"), "case.yaml:4:", {"inertia row 2", "3 numbers"});
  const std::string e = error_of("  inertia: [1, 2\n");
  EXPECT_NE(e.find("case.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML syntax"), std::string::npos) << e;
  try {
    kanedyn::io::load_scenario("/nonexistent/x.yaml");
    FAIL();
  } catch (const kanedyn::Error& err) {
    EXPECT_NE(std::string(err.what()).find("/nonexistent/x.yaml"), std::string::npos);
  }
}

TEST(Scenario, SamplingKeys) {
  const Scenario s = kanedyn::io::load_scenario_from_string(
      kHeader + kGood + "  sampling: {rate: 10, noise_arcsec: 5, seed: 4}\n", "case.yaml");
  EXPECT_EQ(s.integrator.sampling.rate, 10);
  EXPECT_NEAR(s.integrator.sampling.noise, 5 * M_PI / (180 * 3600), 1e-18);
  EXPECT_EQ(s.integrator.sampling.seed, 4u);
  expect_error(kGood + "  sampling: {noise_arcsec: 5}\n", "case.yaml:12:13:", {"sampling needs 'rate'"});
  expect_error(kGood + "  sampling: {rate: -1}\n", "case.yaml:12:20:", {"sampling.rate", "positive"});
  expect_error(kGood + "  sampling: {rate: 10, noise_arcsec: -2}\n", "case.yaml:12:38:", {"noise_arcsec", "negative"});
  expect_error(kGood + "  sampling: {rate: 10, seed: 1.5}\n", "case.yaml:12:30:", {"sampling.seed", "integer"});
  expect_error(kGood + "  sampling: {rate: 10, jitter: 1}\n", "case.yaml:12:", {"jitter"});
}
