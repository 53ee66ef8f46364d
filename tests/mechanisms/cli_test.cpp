// End to end: `kanedyn impulse FILE --json` on every example mechanism, its JSON (the stable keys of
// docs/model-format.md) checked against the public API's solve of the same file.
#include "../support/mechanics.hpp"

#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <cstdio>

namespace kanedyn::mech {
namespace {

struct CliRun {
  int status = -1;
  std::string out;
};

CliRun run(const std::string& args) {
  CliRun r;
  const std::string cmd = std::string(KANEDYN_CLI) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// The CLI runs the same code on the same file and nlohmann prints doubles so that they read back
// exactly; only the CLI's own path (options, printing) can make a difference, so agreement is to
// round-off: 1e-12 on O(1) numbers.
constexpr double kSame = 1e-12;

void expect_matches(const nlohmann::json& j, const Solved& s) {
  for (const char* key : {"model", "method", "coordinates", "speeds_before", "speeds_after", "impulses",
                          "kinetic_energy", "T", "E", "constraint_residual", "constraint_impulses"})
    EXPECT_TRUE(j.contains(key)) << key;
  const auto& d = s.description;
  EXPECT_EQ(j["model"].get<std::string>(), d.name);
  for (std::size_t i = 0; i < d.speed_names.size(); ++i) {
    EXPECT_NEAR(j["speeds_before"][d.speed_names[i]].get<double>(), s.result.u_before[i], kSame) << d.speed_names[i];
    EXPECT_NEAR(j["speeds_after"][d.speed_names[i]].get<double>(), s.result.u_after[i], kSame) << d.speed_names[i];
  }
  for (std::size_t i = 0; i < d.coordinate_names.size(); ++i)
    EXPECT_NEAR(j["coordinates"][d.coordinate_names[i]].get<double>(), s.state.q[i], kSame);
  for (std::size_t c = 0; c < s.problem->impacts().size(); ++c)
    EXPECT_NEAR(j["impulses"][s.problem->impacts()[c].name].get<double>(), s.result.impulses[c], kSame);
  EXPECT_EQ(j["constraint_impulses"].size(), static_cast<std::size_t>(s.result.constraint_impulses.size()));
  EXPECT_NEAR(j["kinetic_energy"]["after"].get<double>(), s.result.kinetic_energy_after, kSame);
  EXPECT_LT(j["constraint_residual"].get<double>(), 1e-12);  // see each mechanism's test
  EXPECT_EQ(j["T"].size(), static_cast<std::size_t>(s.result.T.rows()));
}

class EveryExample : public ::testing::TestWithParam<const char*> {};

TEST_P(EveryExample, JsonMatchesApi) {
  const CliRun r = run("impulse " + example(GetParam()) + " --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  Solved s(load_example(GetParam()));
  expect_matches(j, s);
  EXPECT_EQ(j["method"].get<std::string>(), "nonminimal");
}

TEST_P(EveryExample, MinimalThroughCliAgrees) {
  const CliRun r = run("impulse " + example(GetParam()) + " --json --method minimal");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["method"].get<std::string>(), "minimal");
  Solved s(load_example(GetParam()));
  // Different method: the 1e-10.
  for (std::size_t i = 0; i < s.description.speed_names.size(); ++i)
    EXPECT_NEAR(j["speeds_after"][s.description.speed_names[i]].get<double>(), s.result.u_after[i], 1e-10);
}

INSTANTIATE_TEST_SUITE_P(Mechanisms, EveryExample,
                         ::testing::Values("double_pendulum_wall.yaml", "double_pendulum_cartesian.yaml",
                                           "slider_crank.yaml", "rigid_body_ground.yaml", "joint_lock.yaml",
                                           "sled_knife_edge.yaml"));

TEST(CliSet, OverridesReachTheSolve) {
  // --set on a state speed and a parameter, compared with the API given the same overrides, and
  // different from the file's own answer.
  const CliRun r = run("impulse " + example("rigid_body_ground.yaml") + " --json --set u3=-1.0 --set Izx=0.01");
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  Solved s(load_example("rigid_body_ground.yaml", {{"u3", -1.0}, {"Izx", 0.01}}));
  expect_matches(j, s);
  Solved plain(load_example("rigid_body_ground.yaml"));
  EXPECT_GT(std::abs(j["impulses"]["ground"].get<double>() - plain.result.impulses[0]), 0.1);
}

TEST(CliSet, ViolatedLockFailsCleanly) {
  const CliRun r = run("impulse " + example("joint_lock.yaml") + " --json --set q2=0.6");
  EXPECT_GT(r.status, 0);    // an error exit ...
  EXPECT_LT(r.status, 128);  // ... not a crash (the shell reports a signal as 128 + n)
}

// The four-bar's dependent speeds before the impact complete to an exact -0 (u_D = A u_I + B with
// u_I = 0, B = -0): the table and the JSON print it as 0.
TEST(CliOutput, NoNegativeZeroInTheImpulseTable) {
  for (const std::string flags : {"", " --json"}) {
    const CliRun r = run("impulse " + example("fourbar.yaml") + flags);
    ASSERT_EQ(r.status, 0) << flags;
    EXPECT_EQ(r.out.find("-0.0000000"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("-0.0,"), std::string::npos) << r.out;
  }
}

}  // namespace
}  // namespace kanedyn::mech
