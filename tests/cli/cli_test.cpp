// End to end through the kanedyn program: exit codes, stderr messages, JSON keys.
#include "../support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <regex>
#include <string>

namespace {

using kanedyn::testing_support::CliRun;
CliRun run(const std::string& args) { return kanedyn::testing_support::run_cli(args); }

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

TEST(Cli, ImpulseJsonHasTheStableKeys) {
  CliRun r = run("impulse " + kFourbar + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"model", "method", "coordinates", "speeds_before", "speeds_after", "impulses",
                          "kinetic_energy", "T", "E", "constraint_residual"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_NEAR(j["speeds_after"]["u1"].get<double>(), 3.92894, 1e-5);  // Note, Eq. (63)
  EXPECT_NEAR(j["impulses"]["R"].get<double>(), 5.14938, 1e-5);
  EXPECT_NEAR(j["kinetic_energy"]["before"].get<double>(), 12.5, 1e-12);
  EXPECT_EQ(j["method"], "nonminimal");
}

TEST(Cli, TableShowsTheExitSpeeds) {
  CliRun r = run("impulse " + kFourbar);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("3.9289369"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("5.1493803"), std::string::npos) << r.out;
}

TEST(Cli, SetAndMethodOptions) {
  CliRun r = run("impulse " + kFourbar + " --json --method minimal --set u4=10");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"], "minimal");
  EXPECT_NEAR(j["speeds_after"]["u1"].get<double>(), 2 * 3.9289368555850874, 1e-9);  // linear in entry speed
}

TEST(Cli, EquationsPrintTheConstraintMatrices) {
  CliRun r = run("equations " + kFourbar);
  ASSERT_EQ(r.status, 0) << r.out;
  const std::regex kinematics("q1' = (L1\\^\\(-1\\)\\*u1|u1\\*L1\\^\\(-1\\))");  // Eq. (33), either order
  EXPECT_TRUE(std::regex_search(r.out, kinematics)) << r.out;
  EXPECT_NE(r.out.find("Q[u1,u1] = m1"), std::string::npos) << r.out;  // Eq. (41): Q = diag(m1, m2, m2)
  EXPECT_NE(r.out.find("Q[u2,u2] = m2"), std::string::npos) << r.out;
  // Eq. (44) differentiated: 2 q2 u2 + 2 q3 u3 = 0. GiNaC orders factors and terms by hashes
  // that vary from run to run, so accept any order.
  const std::string row = r.out.substr(r.out.find("holonomic[1]:"),
                                       r.out.find('\n', r.out.find("holonomic[1]:")) - r.out.find("holonomic[1]:"));
  const std::regex term2("2\\*(u2\\*q2|q2\\*u2)"), term3("2\\*(u3\\*q3|q3\\*u3)");
  EXPECT_TRUE(std::regex_search(row, term2)) << row;
  EXPECT_TRUE(std::regex_search(row, term3)) << row;
  EXPECT_NE(r.out.find("A[u2,u1] = "), std::string::npos) << r.out;
  CliRun tex = run("equations " + kFourbar + " --latex");
  ASSERT_EQ(tex.status, 0);
  EXPECT_NE(tex.out.find("\\begin{align*}"), std::string::npos);
  EXPECT_NE(tex.out.find("\\dot{q1}"), std::string::npos) << tex.out;
}

TEST(Cli, ErrorsExitNonZeroWithFileAndLine) {
  const std::string path = testing::TempDir() + "/bad.yaml";
  {
    std::ifstream in(kFourbar);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    text.replace(text.find("restitution: 0.8"), 16, "restitution: -0.1");
    std::ofstream(path) << text;
  }
  CliRun r = run("impulse " + path);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find(path + ":42:20: error: impact 'R': restitution must lie in [0, 1], got -0.1"), std::string::npos)
      << r.out;
  CliRun missing = run("impulse /nonexistent.yaml");
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.out.find("cannot open model file"), std::string::npos);
  CliRun bad_set = run("impulse " + kFourbar + " --set m3");
  EXPECT_EQ(bad_set.status, 1);
  EXPECT_NE(bad_set.out.find("--set expects NAME=VALUE, got 'm3'"), std::string::npos) << bad_set.out;
  CliRun usage = run("impulse");
  EXPECT_NE(usage.status, 0);
}

}  // namespace
