// The sensitivity, sweep and optimize commands end to end.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct CliRun {
  int status;
  std::string out;
};

// Runs the CLI with `args`, standard error merged into the output.
CliRun run(const std::string& args) {
  const std::string cmd = std::string(KANEDYN_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

TEST(Cli, SensitivityJsonHasTheStableKeys) {
  const CliRun r = run("sensitivity " + kFourbar + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* speed : {"u1", "u2", "u3", "u4"})
    for (const char* var : {"u1", "u4", "q1", "y3", "L1", "m3", "x3", "restitution:R"})
      EXPECT_TRUE(j["d_speeds_after"][speed].contains(var)) << speed << " " << var;
  EXPECT_TRUE(j["d_impulses"]["R"].contains("q1"));
  // Solved coordinates and dependent speeds are not variables.
  EXPECT_FALSE(j["d_speeds_after"]["u1"].contains("q2"));
  EXPECT_FALSE(j["d_speeds_after"]["u1"].contains("u2"));
  // Linear in the speed before the strike: u4 only moves the striker, d R / d u4 = R / u4
  // (u1 = u2 = u3 = 0 before, R = 5.14938 at u4 = 5).
  EXPECT_NEAR(j["d_impulses"]["R"]["u4"].get<double>(), 5.14938 / 5, 1e-5);
}

TEST(Cli, SweepWritesCsvAndPlot) {
  const std::string csv = testing::TempDir() + "sweep.csv", svg = testing::TempDir() + "sweep.svg";
  const CliRun r = run("sweep " + kFourbar + " --vary q1=0:1.2:61 --csv " + csv + " --plot " + svg);
  ASSERT_EQ(r.status, 0) << r.out;
  std::ifstream f(csv);
  std::string header, line;
  std::getline(f, header);
  EXPECT_EQ(header, "q1,q2,q3,y3,u1_after,u2_after,u3_after,u4_after,R,KE_before,KE_after,energy_lost");
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 61);
  EXPECT_TRUE(std::ifstream(svg).good());
}

TEST(Cli, OptimizeReportsOptimumAndGradient) {
  const CliRun r = run("optimize " + kFourbar + " --maximize u3 --over q1=0:1.2 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  // The sweep's best point (tests/sensitivity/sweep_test.cpp) within its grid step 3e-4.
  EXPECT_NEAR(j["optimum"]["q1"].get<double>(), 0.65765, 3e-4);
  EXPECT_LT(j["gradient_norm"].get<double>(), 1e-6);
}

TEST(Cli, BadInputGetsAClearErrorAndExitStatus1) {
  const struct {
    std::string args, message;
  } cases[] = {
      {"sweep " + kFourbar + " --vary q9=0:1:10", "--vary: unknown variable 'q9'; did you mean 'q1'?"},
      {"sweep " + kFourbar + " --vary q1=0:1",
       "--vary q1=0:1: wrong number of ':'-separated fields; expected NAME=FROM:TO:COUNT"},
      {"sweep " + kFourbar + " --vary q1=1:0:5", "FROM must be less than TO"},
      {"sweep " + kFourbar + " --vary q3=0:1:5", "'q3' is solved from the holonomic constraints"},
      {"optimize " + kFourbar + " --maximize 'u3 + KE' --over q1=0:1", "--maximize: error: unknown name 'KE'"},
      {"optimize " + kFourbar + " --over q1=0:1", "give exactly one of --maximize EXPR or --minimize EXPR"},
      {"optimize " + kFourbar + " --maximize u3 --over q1=0:1 --over q1=0:2", "'q1' is given twice"},
      {"sensitivity " + std::string(KANEDYN_SOURCE_DIR) + "/tests/data/missing.yaml", "missing.yaml"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.status, 1) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.args << "\n" << r.out;
  }
}

}  // namespace
