// Sweeps and optimization over configurations, on the four-bar of the Note.
#include "kanedyn/sensitivity/sweep.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/move.hpp"
#include "kanedyn/sensitivity/optimize.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace kanedyn {
namespace {

DesignStudy fourbar() { return design_study(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml"); }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Sweep, FourBarIsSmoothAndPassesThroughTheNotesPoint) {
  const DesignStudy s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "--vary");
  const sensitivity::Range range{"q1", 0.0, 1.2, 241};  // step 0.005: q1 = 0.2 is point 40
  const auto r = sensitivity::sweep(s.system, s.problem, s.tangents, s.state, q1, range, 2, true);
  // The Note's values (docs: checked independently, rounded to 1e-5).
  EXPECT_NEAR(r.values[40], 0.2, 1e-15);
  EXPECT_NEAR(r.u_after(40, 0), 3.92894, 1e-5);
  EXPECT_NEAR(r.u_after(40, 1), -1.32878, 1e-5);
  EXPECT_NEAR(r.u_after(40, 2), 1.62052, 1e-5);
  EXPECT_NEAR(r.impulses(40, 0), 5.14938, 1e-5);
  // Smooth, and on one assembly branch: the central difference of neighbouring grid points equals
  // the analytic derivative up to its truncation error h^2/6 |y'''|. With h = 0.005 and |y'''| < 60
  // on this range (the exit speeds vary on the scale of q1 ~ 0.3), that is < 2.5e-4; a jump to
  // another branch or a kink would be O(1) here.
  const double h = r.values[1] - r.values[0];
  for (Eigen::Index i = 1; i + 1 < r.values.size(); ++i) {
    for (Eigen::Index j = 0; j < r.u_after.cols(); ++j)
      EXPECT_NEAR((r.u_after(i + 1, j) - r.u_after(i - 1, j)) / (2 * h), r.d_u_after(i, j), 2.5e-4)
          << "q1 = " << r.values[i];
    EXPECT_NEAR((r.impulses(i + 1, 0) - r.impulses(i - 1, 0)) / (2 * h), r.d_impulses(i, 0), 2.5e-4);
  }
  // Every point satisfies the linkage constraints (Newton's tolerance).
  for (Eigen::Index i = 0; i < r.values.size(); ++i)
    EXPECT_NEAR(r.q(i, 1) * r.q(i, 1) + r.q(i, 2) * r.q(i, 2), 2.5 * 2.5, 1e-12);
  // Each point ends the same sequence of Newton solves however the threads share the grid: the
  // same numbers, bit for bit.
  for (const std::size_t threads : {1, 3}) {
    const auto other = sensitivity::sweep(s.system, s.problem, s.tangents, s.state, q1, range, threads, true);
    EXPECT_EQ(other.q, r.q) << threads << " threads";
    EXPECT_EQ(other.u_after, r.u_after) << threads << " threads";
    EXPECT_EQ(other.impulses, r.impulses) << threads << " threads";
    EXPECT_EQ(other.d_u_after, r.d_u_after) << threads << " threads";
  }
}

TEST(Sweep, FourBarStrikerPositionDoesNotEnterTheImpulse) {
  // x3 (the striker's x) is a parameter: P3's partial velocities do not contain it and the normal
  // is j, so keeping the striker under P1 (x3 = L1 cos q1) changes nothing in the impulse.
  const DesignStudy s = fourbar();
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, s.variables.size());
  sensitivity::Jacobians J;
  sensitivity::jacobians(s.system, ws, s.state, s.problem, s.tangents, s.variables, J);
  const auto j = std::find_if(s.variables.begin(), s.variables.end(), [](const auto& v) { return v.name == "x3"; }) -
                 s.variables.begin();
  EXPECT_EQ(J.d_speeds_after.col(j).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(J.d_impulses.col(j).cwiseAbs().maxCoeff(), 0.0);
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "--vary");
  const auto& x3 = sensitivity::state_variable(s.system, s.tangents, s.variables, "x3", "--vary");
  kane::State a = s.state, b = s.state;
  const double at = 0.7, under = std::cos(0.7);
  sensitivity::move_state(s.system, ws, a, s.tangents, {&q1, 1}, {&at, 1});
  b = a;
  sensitivity::move_state(s.system, ws, b, s.tangents, {&x3, 1}, {&under, 1});
  impulse::Result ra, rb;
  impulse::solve(s.system, ws.impulse, a, s.problem, ra);
  impulse::solve(s.system, ws.impulse, b, s.problem, rb);
  EXPECT_EQ((ra.u_after - rb.u_after).cwiseAbs().maxCoeff(), 0.0);
}

// The optimizer's optimum against the best point of a dense sweep of the same objective.
void expect_optimum_matches_sweep(const std::string& text, bool maximize, double from, double to) {
  const DesignStudy s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "--over");
  const sensitivity::Objective objective(s.system, s.problem, text, "--objective");
  sensitivity::OptimizeOptions o;
  o.maximize = maximize;
  for (const std::string algorithm : {"slsqp", "mma"}) {
    o.algorithm = algorithm;
    const auto r = sensitivity::optimize(s.system, s.problem, s.tangents, s.state, objective, {{q1, from, to}}, o);
    const sensitivity::Range range{"q1", from, to, 4001};
    const auto grid = sensitivity::sweep(s.system, s.problem, s.tangents, s.state, q1, range, 2, false);
    sensitivity::ObjectiveScratch scratch(objective);
    double best = maximize ? -INFINITY : INFINITY, best_x = 0;
    for (Eigen::Index i = 0; i < grid.values.size(); ++i) {
      const double f =
          sensitivity::objective_value(objective, scratch, grid.u_after.row(i).transpose(),
                                       grid.impulses.row(i).transpose(), grid.energy(i, 0), grid.energy(i, 1));
      if (maximize ? f > best : f < best) best = f, best_x = grid.values[i];
    }
    const double h = (to - from) / 4000;
    // Interior optimum: within one grid step of the best grid point, at least as good as every
    // grid point (to round-off), and a stationary point.
    EXPECT_NEAR(r.x[0], best_x, h) << algorithm << ": " << text;
    EXPECT_GT(r.x[0], from + 10 * h);
    EXPECT_LT(r.x[0], to - 10 * h);
    EXPECT_GE(maximize ? r.objective - best : best - r.objective, -1e-12) << algorithm << ": " << text;
    EXPECT_LT(r.gradient_norm, 1e-6) << algorithm << ": " << text;
  }
}

TEST(Optimize, CrankAngleMaximizingU3MatchesADenseSweep) { expect_optimum_matches_sweep("u3", true, 0.0, 1.2); }

TEST(Optimize, CrankAngleMinimizingEnergyLostMatchesADenseSweep) {
  expect_optimum_matches_sweep("energy_lost", false, -1.0, 1.2);
}

TEST(Optimize, ObjectiveOfImpulseAndEnergiesHasTheChainRuleGradient) {
  // A composite objective: its gradient from the Jacobians equals a central difference of its
  // values along q1 (step 1e-4: truncation ~1e-9, Newton round-off ~1e-9).
  const DesignStudy s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "--over");
  const sensitivity::Objective objective(s.system, s.problem, "R^2/KE_after + sin(u1)*energy_lost", "--maximize");
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, 1);
  sensitivity::ObjectiveScratch scratch(objective);
  sensitivity::Jacobians J;
  Eigen::VectorXd g(1);
  auto at = [&](double x) {
    kane::State st = s.state;
    sensitivity::move_state(s.system, ws, st, s.tangents, {&q1, 1}, {&x, 1});
    sensitivity::jacobians(s.system, ws, st, s.problem, s.tangents, {&q1, 1}, J);
    return sensitivity::objective_gradient(objective, scratch, J, g);
  };
  const double h = 1e-4, fd = (at(0.5 + h) - at(0.5 - h)) / (2 * h);
  at(0.5);
  EXPECT_NEAR(g[0], fd, 1e-7 * std::max(1.0, std::abs(fd)));
  EXPECT_GT(std::abs(g[0]), 0.1);
}

// A fuzz find (fuzz_options): an integer power beyond the int range made the tape builder's
// exponent conversion throw CLN's exception, which ended the program. It compiles as pow(x, n).
TEST(Errors, IntegerPowersBeyondTheIntRangeCompile) {
  const DesignStudy s = fourbar();
  EXPECT_NO_THROW(sensitivity::Objective(s.system, s.problem, "KE_after - KE_before + R^555555555551", "--minimize"));
  EXPECT_NO_THROW(sensitivity::Objective(s.system, s.problem, "u3^(-2147483649)", "--minimize"));
}

TEST(Errors, RangesVariablesAndObjectivesSayWhatIsExpected) {
  const DesignStudy s = fourbar();
  auto range = [](const std::string& t, bool count) { return [=] { sensitivity::parse_range(t, "--vary", count); }; };
  EXPECT_NE(error_of(range("q1=0:1.2", true))
                .find("--vary q1=0:1.2: wrong number of ':'-separated fields; expected NAME=FROM:TO:COUNT"),
            std::string::npos);
  EXPECT_NE(error_of(range("q1=1:0:10", true)).find("FROM must be less than TO"), std::string::npos);
  EXPECT_NE(error_of(range("q1=0:x:10", true)).find("TO 'x' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of(range("q1=0:1:1", true)).find("COUNT must be a whole number of grid points, at least 2"),
            std::string::npos);
  EXPECT_NE(error_of(range("q1=0:1:2.5", true)).find("COUNT must be a whole number"), std::string::npos);
  EXPECT_NE(error_of(range("0:1:5", true)).find("no variable name before '='"), std::string::npos);
  auto var = [&](const std::string& name) {
    return [&s, name] { sensitivity::state_variable(s.system, s.tangents, s.variables, name, "--vary"); };
  };
  EXPECT_NE(error_of(var("q5")).find("--vary: unknown variable 'q5'; did you mean 'q1'?"), std::string::npos);
  EXPECT_NE(error_of(var("q2")).find("'q2' is solved from the holonomic constraints"), std::string::npos);
  EXPECT_NE(error_of(var("u2")).find("speed 'u2' is dependent"), std::string::npos);
  EXPECT_NE(error_of(var("restitution:R")).find("belongs to the impulse problem"), std::string::npos);
  const std::string objective = error_of([&] { sensitivity::Objective(s.system, s.problem, "u3 + Rr", "--maximize"); });
  EXPECT_NE(objective.find("--maximize: error: unknown name 'Rr'; did you mean 'R'?"), std::string::npos) << objective;
  EXPECT_NE(objective.find("u1, u2, u3, u4, R, KE_before, KE_after, energy_lost"), std::string::npos) << objective;
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "--over");
  const sensitivity::Objective u3(s.system, s.problem, "u3", "--maximize");
  sensitivity::OptimizeOptions o;
  o.algorithm = "bfgs";
  EXPECT_NE(error_of([&] {
              sensitivity::optimize(s.system, s.problem, s.tangents, s.state, u3, {{q1, 0, 1}}, o);
            }).find("unknown algorithm 'bfgs'; expected slsqp or mma"),
            std::string::npos);
  // No assembly exists with a rocker this long (L3 = 8 > L1 + L2 + L4): the sweep says where.
  const auto& L3 = sensitivity::state_variable(s.system, s.tangents, s.variables, "L3", "--vary");
  const sensitivity::Range far{"L3", 8.0, 9.0, 5};
  const std::string no_assembly =
      error_of([&] { sensitivity::sweep(s.system, s.problem, s.tangents, s.state, L3, far, 1, false); });
  EXPECT_NE(no_assembly.find("sweep at point 0 (L3 = "), std::string::npos) << no_assembly;
  EXPECT_NE(no_assembly.find("could not be solved for [q2, q3]"), std::string::npos) << no_assembly;
}

}  // namespace
}  // namespace kanedyn
