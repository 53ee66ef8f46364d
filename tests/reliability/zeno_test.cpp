// Accumulation of impacts (issue 12): a bouncing ball with restitution e < 1 meets infinitely many
// impacts in finite time. Whatever the rest speed, even 0, the run must end with the ball resting
// on the floor at the accumulation time, never falling through it.
#include "../support/run_cli.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

namespace {

using namespace kanedyn;

// A ball dropped from h0 = 1 m (e = 0.8, g = 9.81), atol 1e-12: examples/bouncing_ball.yaml with
// the rest speed given.
std::string ball(const std::string& rest_speed, const std::string& method = "bdf") {
  return R"(kanedyn: 1
parameters: {m: 1.0, g: 9.81}
coordinates: [y]
speeds: {v: y'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [0, y, 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {y: 1.0}
  speeds: {v: 0}
simulate:
  duration: 6
  output: 0.005
  integrator: )" +
         (method == "rk4" ? std::string("{method: rk4, step: 1e-4}")
                          : "{method: " + method + ", rtol: 1e-10, atol: 1e-12}") +
         R"(
  contacts:
    - {name: floor, point: P, gap: y, normal: [0, 1, 0], restitution: 0.8, rest_speed: )" +
         rest_speed + "}\n";
}

std::vector<const dynamics::EventRecord*> events(const dynamics::Result& r, const std::string& kind) {
  std::vector<const dynamics::EventRecord*> out;
  for (const auto& e : r.events)
    if (e.kind == kind) out.push_back(&e);
  return out;
}

// The rest speed, and the integrator (CVODE's BDF and Adams, ARKODE's explicit Runge–Kutta).
class Accumulation : public ::testing::TestWithParam<std::tuple<double, std::string>> {};

TEST_P(Accumulation, EndsRestingOnTheFloorAtTheZenoTime) {
  const auto& [rest_speed, method] = GetParam();
  const CompiledModel m = loads(ball(std::to_string(rest_speed), method), "ball.yaml");
  const dynamics::Result r = simulate(m);
  const double e = 0.8, g = 9.81, h0 = 1.0, atol = 1e-12;

  // The first impact at t0 = sqrt(2 h0 / g) and v0 = sqrt(2 g h0). Impact k + 1 follows impact k
  // after the flight 2 v_k / g with v_k = e^k v0 the rebound speed, so the impacts accumulate at
  //   t_Z = t0 + sum_{k>=1} 2 e^k v0 / g = t0 + (2 v0 / g) e / (1 - e).
  const double t0 = std::sqrt(2 * h0 / g), v0 = std::sqrt(2 * g * h0);
  const double t_Z = t0 + (2 * v0 / g) * e / (1 - e);

  const auto rest = events(r, "rest");
  ASSERT_EQ(rest.size(), 1u);
  EXPECT_TRUE(events(r, "release").empty());
  EXPECT_EQ(r.events.back().kind, "rest");  // the contact stays closed to the end
  // The run stops bouncing at the first impact whose rebound is slower than the rest speed or
  // lower than kUnresolvedHeight = 10 resolutions (atol here, the gap being y at y = 0):
  // v_cut = max(rest_speed, sqrt(2 g 10 atol)). The flights cut sum to at most
  // 2 v_cut / (g (1 - e)) before t_Z. The last flights above the cut rise only a few atol, so
  // their speeds (and durations) are known only to ~g atol / v: their sum, bounded by the same
  // series, is uncertain by as much again. Hence twice the cut series; the root location adds
  // ~1e-9 s (rtol 1e-10, ~60 flights).
  const double v_cut = std::max(rest_speed, std::sqrt(2 * g * 10 * atol));
  EXPECT_LE(rest[0]->time, t_Z + 1e-9);
  EXPECT_GE(rest[0]->time, t_Z - 2 * (2 * v_cut / (g * (1 - e))) - 1e-9);

  // Energy decreases across every impact (restitution < 1) and never rises between them.
  const auto hits = events(r, "impact");
  ASSERT_GT(hits.size(), 30u);  // at least the bounces above 1 cm: 20 + more below
  for (const auto* h : hits) EXPECT_LT(h->energy_after, h->energy_before) << h->time;
  // Between impacts energy is conserved up to rtol 1e-10 and the position's atol, worth m g atol.
  for (std::size_t i = 1; i < hits.size(); ++i)
    EXPECT_LE(hits[i]->energy_before, hits[i - 1]->energy_after * (1 + 1e-9) + 10 * g * atol) << hits[i]->time;
  // Each impact is Newton's law: the rebound is -e times the approach, to the impulse solve's round-off.
  for (const auto* h : hits) EXPECT_NEAR(h->u_after[0], -e * h->u_before[0], 1e-12 * std::abs(h->u_before[0]));

  // Never below the floor: every sample and the end within the resolution (atol), at rest.
  for (const auto& s : r.samples) ASSERT_GE(s.q[0], -10 * atol) << "t = " << s.t;
  EXPECT_DOUBLE_EQ(r.final.t, 6.0);
  EXPECT_NEAR(r.final.q[0], 0.0, 10 * atol);
  EXPECT_NEAR(r.final.u[0], 0.0, 1e-12);
  EXPECT_NEAR(r.energy_final, 0.0, 1e-9);  // m g y + m v^2 / 2 at rest on the floor
}

INSTANTIATE_TEST_SUITE_P(RestSpeeds, Accumulation,
                         ::testing::Combine(::testing::Values(0.0, 1e-6, 1e-3),
                                            ::testing::Values("bdf", "adams", "erk")));

TEST(Accumulation, TheReproducerNoLongerFallsThroughTheFloor) {
  // tests/data/regression/sim_ball_rs_1e-6.yaml: it used to end at y = -18.4 with exit status 0.
  const auto r = testing_support::run_cli("simulate " + std::string(KANEDYN_SOURCE_DIR) +
                                          "/tests/data/regression/sim_ball_rs_1e-6.yaml --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["final"]["coordinates"]["y"].get<double>(), 0.0, 1e-11);  // 10 atol
  EXPECT_EQ(j["final"]["speeds"]["v"].get<double>(), 0.0);
  EXPECT_EQ(j["events"].back()["kind"], "rest");
}

TEST(Accumulation, ASlidingBallKeepsSlidingAfterItsBouncesEnd) {
  // The ball also moves along the floor at 1 m/s (frictionless): the accumulation ends the vertical
  // motion only, and x = t stays exact through the impacts, the rest and after.
  std::string yaml = ball("0");
  yaml.replace(yaml.find("coordinates: [y]"), 16, "coordinates: [x, y]");
  yaml.replace(yaml.find("speeds: {v: y'}"), 15, "speeds: {w: x', v: y'}");
  yaml.replace(yaml.find("position: [0, y, 0]"), 19, "position: [x, y, 0]");
  yaml.replace(yaml.find("coordinates: {y: 1.0}"), 21, "coordinates: {x: 0, y: 1.0}");
  yaml.replace(yaml.find("speeds: {v: 0}"), 14, "speeds: {w: 1, v: 0}");
  const dynamics::Result r = simulate(loads(yaml, "ball.yaml"));
  ASSERT_EQ(events(r, "rest").size(), 1u);
  for (const auto& s : r.samples) {
    ASSERT_GE(s.q[1], -1e-11) << "t = " << s.t;
    // x' = 1 throughout: integrated to rtol 1e-10 over 6 s; impacts and the rest leave w alone.
    ASSERT_NEAR(s.q[0], s.t, 1e-8) << "t = " << s.t;
  }
  EXPECT_NEAR(r.final.u[0], 1.0, 1e-12);
  EXPECT_NEAR(r.final.u[1], 0.0, 1e-12);
}

TEST(Accumulation, APendulumFallingOntoAWallComesToRestOnIt) {
  // A pendulum released at q1 = 1.2 rad falls onto a wall through its pivot at 0.3 rad from the
  // vertical, restitution 0.5, rest speed 0. The gap is the bob's distance from the wall,
  // l sin(q1 - 0.3); the bob's acceleration towards the wall varies along the flights.
  const std::string yaml = R"(kanedyn: 1
parameters: {l: 1.0, m: 1.0, g: 9.81}
coordinates: [q1]
speeds: {u1: q1'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [l*sin(q1), -l*cos(q1), 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {q1: 1.2}
  speeds: {u1: 0}
simulate:
  duration: 6
  output: 0.005
  integrator: {method: bdf, rtol: 1e-10, atol: 1e-12}
  contacts:
    - {name: wall, point: P, gap: l*sin(q1 - 0.3), normal: [cos(0.3), sin(0.3), 0], restitution: 0.5, rest_speed: 0}
)";
  const dynamics::Result r = simulate(loads(yaml, "wall.yaml"));
  const auto hits = events(r, "impact");
  ASSERT_GT(hits.size(), 10u);
  ASSERT_EQ(events(r, "rest").size(), 1u);
  EXPECT_EQ(r.events.back().kind, "rest");
  for (const auto* h : hits) EXPECT_LT(h->energy_after, h->energy_before) << h->time;
  // Never through the wall (the gap is resolved to ~atol), at rest on it in the end, where the
  // energy is the potential -m g l cos(0.3).
  for (const auto& s : r.samples) ASSERT_GE(std::sin(s.q[0] - 0.3), -1e-10) << "t = " << s.t;
  EXPECT_NEAR(r.final.q[0], 0.3, 1e-10);
  EXPECT_NEAR(r.final.u[0], 0.0, 1e-12);
  EXPECT_NEAR(r.energy_final, -9.81 * std::cos(0.3), 1e-9);
}

TEST(Accumulation, FixedStepRk4AlsoEndsResting) {
  // RK4 with a step of 1e-4 s: the flights below a step are seen at the apexes of the gap.
  const CompiledModel m = loads(ball("0", "rk4"), "ball.yaml");
  const dynamics::Result r = simulate(m);
  ASSERT_EQ(events(r, "rest").size(), 1u);
  for (const auto& s : r.samples) ASSERT_GE(s.q[0], -1e-10) << "t = " << s.t;
  EXPECT_NEAR(r.final.q[0], 0.0, 1e-10);
}

TEST(Accumulation, RestingOnTheFloorAtTheStartStaysThere) {
  // Gap 0, speed 0, gravity pressing: no impact to find, the contact comes to rest at t = 0.
  std::string yaml = ball("0");
  yaml.replace(yaml.find("{y: 1.0}"), 8, "{y: 0.0}");
  const dynamics::Result r = simulate(loads(yaml, "ball.yaml"));
  ASSERT_EQ(events(r, "rest").size(), 1u);
  EXPECT_EQ(events(r, "rest")[0]->time, 0.0);
  for (const auto& s : r.samples) ASSERT_GE(s.q[0], -1e-11) << "t = " << s.t;
}

TEST(Accumulation, TwoBallsAccumulateIndependentlyAndBothRest) {
  // Two balls on one floor, dropped from h1 = 1 m (e1 = 0.8) and h2 = 0.5 m (e2 = 0.6), rest speed
  // 0: two contacts whose impact sequences interleave, the first at rest while the second still
  // bounces and the other way round never. Each ball moves alone, so each rests at its own
  //   t_Z = sqrt(2 h / g) + (2 sqrt(2 g h) / g) e / (1 - e)   (the single ball's series above).
  const std::string yaml = R"(kanedyn: 1
parameters: {m: 1.0, g: 9.81}
coordinates: [y1, y2]
speeds: {v1: y1', v2: y2'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P1: {from: O, position: [0, y1, 0], frame: N}
  P2: {from: O, position: [1, y2, 0], frame: N}
particles:
  P1: {mass: m}
  P2: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {y1: 1.0, y2: 0.5}
  speeds: {v1: 0, v2: 0}
simulate:
  duration: 6
  output: 0.005
  integrator: {method: bdf, rtol: 1e-10, atol: 1e-12}
  contacts:
    - {name: floor1, point: P1, gap: y1, normal: [0, 1, 0], restitution: 0.8, rest_speed: 0}
    - {name: floor2, point: P2, gap: y2, normal: [0, 1, 0], restitution: 0.6, rest_speed: 0}
)";
  const dynamics::Result r = simulate(loads(yaml, "two_balls.yaml"));
  const double g = 9.81, atol = 1e-12;
  const auto rest = events(r, "rest");
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_TRUE(events(r, "release").empty());
  struct Ball {
    std::string contact;
    double h, e;
  };
  for (const Ball& b : {Ball{"floor1", 1.0, 0.8}, Ball{"floor2", 0.5, 0.6}}) {
    const auto at = std::find_if(rest.begin(), rest.end(), [&](const auto* ev) { return ev->name == b.contact; });
    ASSERT_NE(at, rest.end()) << b.contact;
    const double t0 = std::sqrt(2 * b.h / g), v0 = std::sqrt(2 * g * b.h);
    const double t_Z = t0 + (2 * v0 / g) * b.e / (1 - b.e);
    // The cut series of the single ball (rest speed 0: v_cut from 10 resolutions of the gap).
    const double v_cut = std::sqrt(2 * g * 10 * atol);
    EXPECT_LE((*at)->time, t_Z + 1e-9) << b.contact;
    EXPECT_GE((*at)->time, t_Z - 2 * (2 * v_cut / (g * (1 - b.e))) - 1e-9) << b.contact;
  }
  // Energy falls at every impact; neither ball goes through the floor; both end at rest on it.
  // Each ball bounces until its rebound e^k v0 is below v_cut: k = log(v_cut / v0) / log(e), 56
  // and 24 impacts; a few fewer is a cut a little early, far fewer a run that stopped bouncing.
  const auto impacts = events(r, "impact");
  ASSERT_GT(impacts.size(), 60u);
  for (const auto* h : impacts) EXPECT_LT(h->energy_after, h->energy_before) << h->time;
  for (const auto& s : r.samples) {
    ASSERT_GE(s.q[0], -10 * atol) << "t = " << s.t;
    ASSERT_GE(s.q[1], -10 * atol) << "t = " << s.t;
  }
  EXPECT_NEAR(r.final.q[0], 0.0, 10 * atol);
  EXPECT_NEAR(r.final.q[1], 0.0, 10 * atol);
  EXPECT_NEAR(r.final.u.norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.energy_final, 0.0, 1e-9);
}

}  // namespace
