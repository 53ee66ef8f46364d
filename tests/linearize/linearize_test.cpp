// kanedyn linearize against closed forms (pendulum), against central finite differences of the
// right-hand side along the constraint manifold, and on the benchmark bicycle of Meijaard,
// Papadopoulos, Ruina & Schwab, Proc. R. Soc. A 463:1955-1982 (2007).
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include "../support/run_cli.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>

namespace kanedyn {
namespace {

const std::string kPendulum = R"(kanedyn: 1
name: pendulum
parameters: {L: 0.7, m: 1.3, g: 9.81}
coordinates: [th]
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [L*sin(th), -L*cos(th), 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {th: 0}
)";

CompiledModel compiled(const std::string& path, const Overrides& o = {}) {
  return load(std::string(KANEDYN_SOURCE_DIR) + "/" + path, o, {.linearization = true});
}

TEST(Linearize, PendulumHangingOscillatesAtSqrtGOverL) {
  const CompiledModel m = loads(kPendulum, "pendulum.yaml", {}, {.linearization = true});
  const linearize::LinearModel lm = linearize_at(m, file_state(m), {});
  const double w = std::sqrt(9.81 / 0.7);
  ASSERT_EQ(lm.eigenvalues.size(), 2);
  // Exact derivatives of sin: the eigenvalues are +-i w to round-off.
  EXPECT_NEAR(lm.eigenvalues[0].real(), 0, 1e-14);
  EXPECT_NEAR(lm.eigenvalues[0].imag(), w, 1e-13);
  EXPECT_NEAR(lm.eigenvalues[1].imag(), -w, 1e-13);
  ASSERT_TRUE(lm.second_order);
  EXPECT_NEAR(lm.M(0, 0), 1.3 * 0.49, 1e-14);        // m L^2
  EXPECT_NEAR(lm.K(0, 0), 1.3 * 9.81 * 0.7, 1e-13);  // m g L
  EXPECT_NEAR(lm.C(0, 0), 0, 1e-14);
}

TEST(Linearize, InvertedPendulumHasThePositiveRoot) {
  const CompiledModel m = loads(kPendulum, "pendulum.yaml", {{"th", M_PI}}, {.linearization = true});
  const linearize::LinearModel lm = linearize_at(m, file_state(m), {});
  EXPECT_NEAR(lm.eigenvalues[0].real(), std::sqrt(9.81 / 0.7), 1e-13);
  EXPECT_NEAR(lm.eigenvalues[1].real(), -std::sqrt(9.81 / 0.7), 1e-13);
  EXPECT_NEAR(lm.eigenvalues[0].imag(), 0, 1e-14);
}

TEST(Linearize, ReportsAStateThatIsNotSteady) {
  const CompiledModel m = loads(kPendulum, "pendulum.yaml", {{"th", 0.3}}, {.linearization = true});
  const linearize::LinearModel lm = linearize_at(m, file_state(m), {});
  EXPECT_NEAR(lm.acceleration_residual, 9.81 / 0.7 * std::sin(0.3), 1e-12);  // |th''| = g/L sin th
  EXPECT_EQ(lm.kept_rate_worst, "u1");
}

TEST(Linearize, LocatedErrorsForTheSelection) {
  auto message = [](const std::string& text, const linearize::Selection& sel) {
    try {
      const CompiledModel m = loads(text, "pendulum.yaml", {}, {.linearization = true});
      linearize_at(m, file_state(m), sel);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string typo = message(kPendulum + "linearize: {inputs: [gg]}\n", {});
  EXPECT_NE(typo.find("pendulum.yaml:15:"), std::string::npos) << typo;
  EXPECT_NE(typo.find("did you mean 'g'"), std::string::npos) << typo;
  const std::string keep = message(kPendulum, {{"u2"}, {}});
  EXPECT_NE(keep.find("'u2' is not an independent coordinate or speed"), std::string::npos) << keep;
  EXPECT_NE(keep.find("independent: th, u1"), std::string::npos) << keep;
}

// A against central differences of the right-hand side: each independent state moved by +-h on
// the constraint manifold (solved coordinates by Newton, dependent speeds completed), the rates
// of the independent states differenced.
void expect_matches_finite_differences(const CompiledModel& m, const kane::State& state) {
  const dynamics::Equations& eq = m.equations();
  const std::vector<std::size_t> solved = solved_coordinates(m);
  linearize::Selection all;
  const linearize::LinearModel lm0 = linearize_at(m, state, {});
  // Keep every independent state (no dropping) for the comparison.
  {
    const kane::System& s = m.system();
    const model::Description& d = s.description();
    for (std::size_t j = 0; j < s.nq(); ++j)
      if (std::find(solved.begin(), solved.end(), j) == solved.end()) all.keep.push_back(d.coordinate_names[j]);
    for (std::size_t r : s.independent()) all.keep.push_back(d.speed_names[r]);
  }
  const linearize::LinearModel lm = linearize_at(m, state, all);
  dynamics::DynamicsWorkspace dws(eq);
  kane::KinematicsWorkspace kin(m.system());
  const model::Description& d = m.description();
  auto rates = [&](const kane::State& st) {
    dws.state.parameters = st.parameters;
    Eigen::VectorXd y(st.q.size() + st.u.size()), ydot(y.size());
    y << st.q, st.u;
    dynamics::evaluate_rhs(eq, dws, st.t, y.data(), ydot.data());
    Eigen::VectorXd z(static_cast<Eigen::Index>(lm.states.size()));
    for (std::size_t k = 0; k < lm.states.size(); ++k) {
      const int q = d.coordinate_index(lm.states[k]);
      z[static_cast<Eigen::Index>(k)] = q >= 0 ? ydot[q] : ydot[st.q.size() + d.speed_index(lm.states[k])];
    }
    return z;
  };
  const double h = 1e-5;
  for (std::size_t k = 0; k < lm.states.size(); ++k) {
    const std::string& name = lm.states[k];
    const int q = d.coordinate_index(name);
    const double x0 = q >= 0 ? state.q[q] : state.u[d.speed_index(name)];
    const Eigen::VectorXd fp = rates(linearize::with_value(m.system(), kin, state, solved, name, x0 + h, "test"));
    const Eigen::VectorXd fm = rates(linearize::with_value(m.system(), kin, state, solved, name, x0 - h, "test"));
    const Eigen::VectorXd fd = (fp - fm) / (2 * h);
    // Central differences: truncation h^2 |f'''| ~ 1e-10 and round-off eps |f| / h ~ 1e-11,
    // relative to A's scale; 1e-7 leaves a wide margin, far below any real error.
    const double scale = std::max(1.0, lm.A.cwiseAbs().maxCoeff());
    EXPECT_LT((fd - lm.A.col(static_cast<Eigen::Index>(k))).cwiseAbs().maxCoeff(), 1e-7 * scale) << name;
  }
  EXPECT_FALSE(lm0.states.empty());
}

TEST(Linearize, MatchesFiniteDifferencesOnAHolonomicLinkage) {
  const CompiledModel m = compiled("examples/fourbar_gravity.yaml", {{"u1", 1.3}});  // moving: velocity terms count
  expect_matches_finite_differences(m, file_state(m));
}

TEST(Linearize, MatchesFiniteDifferencesOnTheBicycleAwayFromUpright) {
  // Leaning, steered and pitched: no symmetry hides a wrong term.
  const CompiledModel m = compiled("examples/bicycle.yaml", {{"phi", 0.2}, {"delta", -0.3}, {"psi", 0.4}});
  expect_matches_finite_differences(m, file_state(m));
}

// Meijaard et al. 2007, Eq. (5.3) and Table 2 (the matrices to 14 digits), Section 6 (speeds).
TEST(Linearize, BenchmarkBicycleMatricesAndSpeeds) {
  const Eigen::Matrix2d M_ref{{80.81722, 2.31941332208709}, {2.31941332208709, 0.29784188199686}};
  const Eigen::Matrix2d C1_ref{{0, 33.86641391492494}, {-0.85035641456978, 1.68540397397560}};
  const Eigen::Matrix2d K0_ref{{-80.95, -2.59951685249872}, {-2.59951685249872, -0.80329488458618}};
  const Eigen::Matrix2d K2_ref{{0, 76.59734589573222}, {0, 2.65431523794604}};
  const CompiledModel m = compiled("examples/bicycle.yaml");
  const kane::State st = file_state(m);
  const std::vector<std::size_t> solved = solved_coordinates(m);
  kane::KinematicsWorkspace kin(m.system());
  const linearize::Selection sel = file_selection(m);
  // C = v C1 and K = g K0 + v^2 K2 exactly, so two speeds give C1, K0 and K2.
  const linearize::LinearModel at0 =
      linearize_at(m, linearize::with_value(m.system(), kin, st, solved, "v", 0, "v"), sel);
  const linearize::LinearModel at5 =
      linearize_at(m, linearize::with_value(m.system(), kin, st, solved, "v", 5, "v"), sel);
  ASSERT_TRUE(at5.second_order);
  ASSERT_EQ(at5.coordinates, (std::vector<std::string>{"phi", "delta"}));
  const Eigen::Matrix2d C1 = at5.C / 5, K0 = at0.K / 9.81, K2 = (at5.K - at0.K) / 25;
  auto relative = [](const Eigen::Matrix2d& a, const Eigen::Matrix2d& ref) {
    return (a - ref).cwiseAbs().maxCoeff() / ref.cwiseAbs().maxCoeff();
  };
  // The paper prints 14-15 significant digits; 1e-10 is the issue's bar.
  EXPECT_LT(relative(at5.M, M_ref), 1e-10) << at5.M;
  EXPECT_LT(relative(C1, C1_ref), 1e-10) << C1;
  EXPECT_LT(relative(K0, K0_ref), 1e-10) << K0;
  EXPECT_LT(relative(K2, K2_ref), 1e-10) << K2;
  // The torques are the generalized forces of lean and steer: F = I.
  EXPECT_LT((at5.F - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-12) << at5.F;
  // Table 2 of the paper at 5 m/s (capsize, weave, castering), taken to 9 decimals: 1e-9.
  EXPECT_NEAR(at5.eigenvalues[0].real(), -0.322866429, 1e-9);
  EXPECT_NEAR(at5.eigenvalues[1].real(), -0.775341882, 1e-9);
  EXPECT_NEAR(at5.eigenvalues[1].imag(), 4.464867714, 1e-9);
  EXPECT_NEAR(at5.eigenvalues[3].real(), -14.078389693, 1e-9);
  // Straight running is steady: nothing accelerates.
  EXPECT_LT(at5.acceleration_residual, 1e-12);

  const linearize::VaryResult r = linearize_along(m, st, sel, "v=0:10:101", "--vary");
  ASSERT_EQ(r.crossings.size(), 2u);
  // Weave speed (the oscillatory pair becomes stable) and capsize speed (a real root becomes
  // unstable), Section 6 of the paper, to 1e-8 by bisection.
  EXPECT_NEAR(r.crossings[0].value, 4.2923825363, 1e-8);
  EXPECT_GT(r.crossings[0].frequency, 0);
  EXPECT_EQ(r.crossings[0].unstable_before, 2);
  EXPECT_EQ(r.crossings[0].unstable_after, 0);
  EXPECT_NEAR(r.crossings[1].value, 6.0242620154, 1e-8);
  EXPECT_EQ(r.crossings[1].frequency, 0);
}

TEST(Linearize, CliPrintsJsonAndRejectsUnknownNames) {
  using testing_support::run_cli;
  const std::string model = std::string(KANEDYN_SOURCE_DIR) + "/examples/bicycle.yaml";
  const auto ok = run_cli("linearize " + model + " --json");
  ASSERT_EQ(ok.status, 0) << ok.out;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["states"], (std::vector<std::string>{"phi", "delta", "uphi", "udelta"}));
  EXPECT_NEAR(j["second_order"]["M"][0][0].get<double>(), 80.81722, 1e-9);
  const auto bad = run_cli("linearize " + model + " --vary vv=0:1:3");
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.out.find("did you mean 'v'"), std::string::npos) << bad.out;
  const auto keep = run_cli("linearize " + model + " --keep phi,uphi");
  EXPECT_EQ(keep.status, 1);
  EXPECT_NE(keep.out.find("depends on 'delta'"), std::string::npos) << keep.out;
}

}  // namespace
}  // namespace kanedyn
