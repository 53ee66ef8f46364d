// kanedyn::attitude_monte_carlo, the one Monte Carlo pipeline of the CLI and Python: the report's
// conditions are the scenario's, its runs and seed the options', and its cases those of the stage
// function run on the scenario's plant with the settling resolution.
#include "kanedyn/api/attitude_tasks.hpp"
#include "kanedyn/io/attitude_report.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/io/attitude_readers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <optional>
#include <string>

namespace {

using namespace kanedyn;

const std::string kFlight = R"(kanedyn: 1
name: sampled and saturated
attitude:
  inertia: [[20, 1.2, 0.9], [1.2, 17, 1.4], [0.9, 1.4, 15]]
  initial: {axis: [1, 1, 1], angle: 2.0}
  saturation: [0.2, 0.3, 0.4]
  duration: 100
  step: 0.1
  sampling: {rate: 10, noise_arcsec: 5, seed: 4}
  controllers:
    - {name: pd, type: velocity-free-pd, kp: 1, kd: 10, a: 1, b: 1}
    - {name: pi, type: velocity-free-pi, kp: 1, kd: 10, ki: 0.05, a: 1, b: 1}
  monte_carlo: {principal_moments: [10, 30], rates: 0.05, disturbance: 0.005}
)";

TEST(AttitudeMonteCarlo, ReportsTheScenariosConditionsAndTheOptionsRuns) {
  const attitude::Scenario sc = io::load_scenario_from_string(kFlight, "flight.yaml");
  int calls = 0;
  const attitude::MonteCarloSummary mc = attitude_monte_carlo(sc, {3, 9, nullptr, [&] { ++calls; }});
  EXPECT_EQ(calls, 2);  // once per controller
  EXPECT_EQ(mc.spec.runs, 3);
  EXPECT_EQ(mc.spec.seed, 9u);
  EXPECT_EQ(mc.spec.principal_moments, (std::array<double, 2>{10, 30}));
  // The conditions the cases ran under, which the Python binding used to drop.
  EXPECT_EQ(mc.conditions.sampling.rate, 10);
  EXPECT_EQ(mc.conditions.sampling.noise, sc.integrator.sampling.noise);
  EXPECT_GT(mc.conditions.sampling.noise, 0);
  ASSERT_TRUE(mc.conditions.torque_limit_B.has_value());
  EXPECT_EQ(*mc.conditions.torque_limit_B, Eigen::Vector3d(0.2, 0.3, 0.4));
  const nlohmann::json j = io::monte_carlo_json(mc)["monte_carlo"];
  EXPECT_EQ(j["torque_limit"], nlohmann::json({0.2, 0.3, 0.4}));
  EXPECT_EQ(j["sampling"]["rate"], 10);
  EXPECT_EQ(j["sampling"]["seed"], 4);

  // Each controller's cases are the stage function's on the same plant, spec and integrator
  // (the output step raised to duration / 1000 = 0.1 s, here the step itself): bit for bit.
  ASSERT_EQ(mc.reports.size(), 2u);
  attitude::IntegratorOptions integrator = sc.integrator;
  integrator.output_step = std::max(integrator.output_step, sc.integrator.duration / 1000);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto direct =
        attitude::monte_carlo(sc.plant, sc.controllers[i].law, integrator, sc.settling, mc.spec, nullptr);
    const io::MonteCarloReport& r = mc.reports[i];
    EXPECT_EQ(r.name, sc.controllers[i].name);
    ASSERT_EQ(r.samples.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_EQ(r.samples[k].metrics.steady_state_error_deg, direct[k].metrics.steady_state_error_deg) << k;
      EXPECT_EQ(r.samples[k].metrics.peak_torque, direct[k].metrics.peak_torque) << k;
      EXPECT_EQ(r.samples[k].lambda_max, direct[k].lambda_max) << k;
    }
    // No axis ever commands more than its limit; random attitudes (up to 180 deg off) ask up to
    // kp |eps_i| ~ 1 N m of an axis, so the wheels saturate: at least the smallest limit is reached.
    EXPECT_LE(r.stats.peak_torque_max, 0.4);
    EXPECT_GE(r.stats.peak_torque_max, 0.2);
    EXPECT_EQ(r.stats.runs, 3);
  }
}

// The PI law's bound J_max = (a kp + ki)(a b kd / 2 - ki) / (2 a^3 ki) (docs/attitude.md) is
// 51.975 kg m^2 for kp = 1, kd = 10, ki = 0.05, a = b = 1, above the sampled moments (up to 30);
// with ki = 0.2 it is 1.2 * 4.8 / 0.4 = 14.4, below them and below the scenario's own lambda_max
// (above its largest diagonal element, 20): both the Monte Carlo and the study warn, for that law only.
TEST(AttitudeTasks, WarningsComeFromTheStageForEveryDoor) {
  std::string text = kFlight;
  text.replace(text.find("ki: 0.05"), 8, "ki: 0.2");
  const attitude::Scenario sc = io::load_scenario_from_string(text, "flight.yaml");
  const std::optional<double> bound = attitude::inertia_bound_formula(sc.controllers[1].law);
  ASSERT_TRUE(bound.has_value());
  EXPECT_NEAR(*bound, 14.4, 1e-12);

  const attitude::MonteCarloSummary mc = attitude_monte_carlo(sc, {1, 1});
  ASSERT_EQ(mc.warnings.size(), 1u);
  EXPECT_EQ(mc.warnings[0].rfind("controller 'pi' (velocity-free-pi): the sampled principal moments reach 30", 0), 0u)
      << mc.warnings[0];

  const std::vector<attitude::Study> studies = attitude_studies(sc);
  ASSERT_EQ(studies.size(), 2u);
  EXPECT_TRUE(studies[0].warnings.empty());  // law 3 has no bound
  ASSERT_EQ(studies[1].warnings.size(), 1u);
  EXPECT_NE(studies[1].warnings[0].find("is not below its inertia bound J_max = 14.4 kg m^2"), std::string::npos)
      << studies[1].warnings[0];
}

TEST(AttitudeTasks, RunCountsOutsideTheLimitAreRefused) {
  const attitude::Scenario sc = io::load_scenario_from_string(kFlight, "flight.yaml");
  for (long runs : {0L, -3L, kMaxMonteCarloRuns + 1}) {
    try {
      attitude_monte_carlo(sc, {runs, 1});
      FAIL() << runs << " runs were accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.message(), "Monte Carlo runs: " + std::to_string(runs) +
                                 " given, expected 1 to 100000 per controller (the limit of docs/reliability.md)");
    }
  }
}

}  // namespace
