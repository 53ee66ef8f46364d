// Contacts at the start of a simulation (issue 12): a ball on the floor moving down must get its
// impact at t = 0 (a root finder sees no sign change from a gap that is already 0), and a ball
// below the floor is an input error, not a silent run.
#include "../support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace {

const std::string kData = std::string(KANEDYN_SOURCE_DIR) + "/tests/data/regression/";

TEST(ContactStart, TouchingAndClosingGetsItsImpactAtTheStart) {
  // ball_at0.yaml: y = 0, v = -1 m/s, e = 0.8, g = 9.81. Closed form: the impact at t = 0 sends it
  // up at e*1 m/s; it lands again after the flight 2*e*1/g, at e*e m/s.
  const auto r = kanedyn::testing_support::run_cli("simulate " + kData + "ball_at0.yaml --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::vector<nlohmann::json> impacts;
  for (const auto& e : j["events"])
    if (e["kind"] == "impact") impacts.push_back(e);
  ASSERT_GE(impacts.size(), 2u);
  const double e = 0.8, g = 9.81;
  EXPECT_EQ(impacts[0]["time"].get<double>(), 0.0);
  // Speeds after an impact are exact up to the impulse solve (round-off): 1e-12.
  EXPECT_NEAR(impacts[0]["speeds_after"]["v"].get<double>(), e, 1e-12);
  // The second impact is a root located by BDF at rtol 1e-10: 1e-7 s is ample.
  EXPECT_NEAR(impacts[1]["time"].get<double>(), 2 * e / g, 1e-7);
  EXPECT_NEAR(impacts[1]["speeds_before"]["v"].get<double>(), -e, 1e-7);
  // It never falls through: the final height is the floor's, to the integrator's atol (1e-12)
  // times a margin for the projection at rest.
  EXPECT_GT(j["final"]["coordinates"]["y"].get<double>(), -1e-9);
}

TEST(ContactStart, PenetratingAtTheStartIsALocatedError) {
  const auto r = kanedyn::testing_support::run_cli("simulate " + kData + "ball_below.yaml");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("ball_below.yaml:26:7: error: contact 'floor' is violated at the start: gap = -1"),
            std::string::npos)
      << r.out;
}

}  // namespace
