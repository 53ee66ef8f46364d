// Identical input gives identical bytes (docs/reliability.md), run to run and whatever the number
// of threads. The tapes' operation order once followed GiNaC's term order, which hashes addresses
// that address randomization moves: the last digits changed from one process to the next (the
// four-bar's impulse in 3 of 6 runs, the spinning body's simulation in 4 of 4). Separate processes
// are compared, with randomization on, and with a run without it where `setarch -R` is allowed;
// a difference that depends on addresses shows in a few runs (it cannot be excluded by any number).
#include "../support/run_cli.hpp"

#include <gtest/gtest.h>

#include <unistd.h>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

using kanedyn::testing_support::run_command;

const std::string kExamples = std::string(KANEDYN_SOURCE_DIR) + "/examples/";
constexpr int kRuns = 6;

// kanedyn ARGS run through `launcher` (empty, or a program that runs it); standard output only.
std::string output(const std::string& launcher, const std::string& args) {
  const auto r = run_command(launcher + KANEDYN_CLI + " " + args + " 2>/dev/null");
  EXPECT_EQ(r.status, 0) << args;
  EXPECT_FALSE(r.out.empty()) << args;
  return r.out;
}

// Some containers forbid the personality call behind setarch -R.
bool can_disable_randomization() { return run_command("setarch -R true 2>&1").status == 0; }

void expect_same_every_run(const std::string& args) {
  const std::string first = output("", args);
  for (int i = 1; i < kRuns; ++i) EXPECT_EQ(output("", args), first) << "run " << i << " of " << args;
  if (can_disable_randomization()) {
    EXPECT_EQ(output("setarch -R ", args), first) << "setarch -R " << args;
  }
}

TEST(Reproducible, FourBarImpulseJson) { expect_same_every_run("impulse " + kExamples + "fourbar.yaml --json"); }

TEST(Reproducible, SpinningBodySimulateJson) {
  expect_same_every_run("simulate " + kExamples + "spinning_body.yaml --json");
}

TEST(Reproducible, SweepDoesNotDependOnTheThreads) {
  // q1 moves the four-bar's solved coordinates: each point ends a Newton iteration whose start
  // must not depend on where the threads' chunks begin. The table has 10 digits; the numbers are
  // compared bit for bit in tests/sensitivity/sweep_test.cpp and tests/python/test_batch.py.
  const std::string args = "sweep " + kExamples + "fourbar.yaml --vary q1=0:1.2:241 --derivatives --threads ";
  const std::string one = output("", args + "1");
  EXPECT_EQ(output("", args + "2"), one);
  EXPECT_EQ(output("", args + "3"), one);
}

}  // namespace
