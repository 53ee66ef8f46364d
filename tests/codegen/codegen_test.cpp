// `kanedyn codegen`'s headers (made by the CLI at build time, tests/CMakeLists.txt) against the
// library: the generated solve_impulse and assemble must give the library's exit speeds, impulses
// and assembled coordinates on random states of models that between them reach each term of the
// generated algorithm (closed loops, bodies with rotations, one and two impacts, impact points and
// constraints with explicit-time terms, the model's own constraints with activated ones, activated
// holonomic and nonholonomic constraints, applied linear and angular impulses), and each failure
// must be a Status where the library throws.
#include "../support/run_cli.hpp"
#include "kanedyn/kanedyn.hpp"

#include "kanedyn/io/codegen.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/model/description.hpp"

#include "codegen_fourbar_striker_stops_impulse.hpp"
#include "codegen_rod_on_rising_platform_impulse.hpp"
#include "codegen_struck_body_impulse.hpp"
#include "double_pendulum_wall_impulse.hpp"
#include "fourbar_impulse.hpp"
#include "joint_lock_impulse.hpp"
#include "rigid_body_ground_impulse.hpp"
#include "sensitivity_sled_impulse.hpp"
#include "sled_knife_edge_impulse.hpp"
#include "slider_crank_impulse.hpp"
#include "wall_restitution_impulse.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <random>

namespace kanedyn {
namespace {

using codegen::Status;

std::string path(const std::string& relative) { return std::string(KANEDYN_SOURCE_DIR) + "/" + relative; }

struct Generated {
  Status (*solve)(const double*, const double*, double, const double*, double*, double*);
  Status (*assemble)(double*, double, const double*);  // null when the model names no solve: list
};

// The library's and the generated code's answers at one state. Tolerance: the two evaluate the
// same tapes and the same algorithm in the same order, so they differ only where the compiler
// contracts or reorders arithmetic of the inlined, constant-folded code (a few ulps, amplified by
// T's conditioning: 1e-10 relative to the speeds' scale).
void expect_same_solve(const CompiledModel& m, const kane::State& st, const Generated& g) {
  const kane::System& s = m.system();
  impulse::ImpulseWorkspace ws(s, m.impulse());
  const impulse::Result r = impulse::solve(s, ws, st, m.impulse());
  std::vector<double> u_after(s.nu()), impulses(m.impulse().impacts().size());
  ASSERT_EQ(g.solve(st.q.data(), st.u.data(), st.t, st.parameters.data(), u_after.data(), impulses.data()), Status::ok);
  const double scale = 1 + r.u_before.cwiseAbs().maxCoeff() + r.u_after.cwiseAbs().maxCoeff();
  for (std::size_t i = 0; i < s.nu(); ++i)
    EXPECT_NEAR(u_after[i], r.u_after[static_cast<Eigen::Index>(i)], 1e-10 * scale) << s.description().speed_names[i];
  for (std::size_t c = 0; c < impulses.size(); ++c)
    EXPECT_NEAR(impulses[c], r.impulses[static_cast<Eigen::Index>(c)],
                1e-10 * (1 + std::abs(r.impulses[static_cast<Eigen::Index>(c)])));
}

// Random states near the file's: the coordinates Newton does not solve for moved by up to 0.1 (the
// others assembled from the file's values as guesses, by both), speeds drawn in [-2, 2] and the dependent ones
// completed from the constraints.
void check_model(const std::string& file, const Generated& g) {
  SCOPED_TRACE(file);
  const CompiledModel m = kanedyn::load(path(file));
  const kane::System& s = m.system();
  kane::KinematicsWorkspace kin(s);
  const kane::State start = kanedyn::file_state(m);
  expect_same_solve(m, start, g);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dq(-0.1, 0.1), du(-2, 2);
  std::vector<std::size_t> solved;
  for (const std::string& c : m.description().state->solve)
    solved.push_back(static_cast<std::size_t>(
        std::find(s.description().coordinate_names.begin(), s.description().coordinate_names.end(), c) -
        s.description().coordinate_names.begin()));
  for (int trial = 0; trial < 20; ++trial) {
    kane::State st = start;
    for (Eigen::Index i = 0; i < st.q.size(); ++i)
      if (std::find(solved.begin(), solved.end(), static_cast<std::size_t>(i)) == solved.end()) st.q[i] += dq(rng);
    if (!solved.empty()) {
      std::vector<double> q(st.q.data(), st.q.data() + st.q.size());
      kane::solve_configuration(s, kin, st, solved);
      ASSERT_NE(g.assemble, nullptr);
      ASSERT_EQ(g.assemble(q.data(), st.t, st.parameters.data()), Status::ok);
      // Both converge to 1e-13 of the constraints' scale from the same guesses.
      for (std::size_t i = 0; i < q.size(); ++i) EXPECT_NEAR(q[i], st.q[static_cast<Eigen::Index>(i)], 1e-11);
    }
    for (Eigen::Index i = 0; i < st.u.size(); ++i) st.u[i] = du(rng);
    kane::evaluate_kinematics(s, kin, st);
    kane::partition_constraints(s, kin);
    kane::complete_dependent_speeds(s, kin, st.u);
    expect_same_solve(m, st, g);
  }
}

TEST(Codegen, FourbarMatchesTheLibrary) {
  check_model("examples/fourbar.yaml", {gen_fourbar::solve_impulse, gen_fourbar::assemble});
}
TEST(Codegen, SliderCrankMatchesTheLibrary) {
  check_model("examples/slider_crank.yaml", {gen_slider_crank::solve_impulse, gen_slider_crank::assemble});
}
TEST(Codegen, DoublePendulumWallMatchesTheLibrary) {
  check_model("examples/double_pendulum_wall.yaml", {gen_double_pendulum_wall::solve_impulse, nullptr});
}
TEST(Codegen, RigidBodyStrikingTheGroundMatchesTheLibrary) {
  check_model("examples/rigid_body_ground.yaml", {gen_rigid_body_ground::solve_impulse, nullptr});
}
TEST(Codegen, ActivatedNonholonomicConstraintMatchesTheLibrary) {
  check_model("examples/sled_knife_edge.yaml", {gen_sled_knife_edge::solve_impulse, nullptr});
}
TEST(Codegen, TwoImpactsOnAMovingPlatformWithADrivenConstraintMatchTheLibrary) {
  check_model("tests/data/codegen_rod_on_rising_platform.yaml",
              {gen_codegen_rod_on_rising_platform::solve_impulse, nullptr});
}
TEST(Codegen, OwnAndActivatedConstraintsTogetherMatchTheLibrary) {
  check_model("tests/data/codegen_fourbar_striker_stops.yaml",
              {gen_codegen_fourbar_striker_stops::solve_impulse, gen_codegen_fourbar_striker_stops::assemble});
}
TEST(Codegen, AppliedImpulsesMatchTheLibrary) {
  check_model("tests/data/sensitivity_sled.yaml", {gen_sensitivity_sled::solve_impulse, nullptr});
  check_model("tests/data/codegen_struck_body.yaml", {gen_codegen_struck_body::solve_impulse, nullptr});
}

// An activated holonomic constraint holds only where it is satisfied: at the file's state it does
// (the library solves), off it the generated code says so instead of solving.
TEST(Codegen, ActivatedHolonomicConstraintIsCheckedAtTheState) {
  const CompiledModel m = kanedyn::load(path("examples/joint_lock.yaml"));
  kane::State st = kanedyn::file_state(m);
  expect_same_solve(m, st, {gen_joint_lock::solve_impulse, nullptr});
  std::vector<double> u_after(m.system().nu());
  st.q[1] += 0.01;
  EXPECT_EQ(
      gen_joint_lock::solve_impulse(st.q.data(), st.u.data(), st.t, st.parameters.data(), u_after.data(), nullptr),
      Status::activated_constraint_violated);
}

// A four-bar with no mass on it: the library refuses the masses (impulse::solve, before T would be
// singular), and the generated code reports the same, not a NaN.
TEST(Codegen, UnphysicalMassIsAStatus) {
  const CompiledModel m = kanedyn::load(path("examples/fourbar.yaml"));
  kane::State st = kanedyn::file_state(m);
  const auto& names = m.description().parameter_names;
  for (const char* mass : {"m1", "m2", "m3"})
    st.parameters[std::find(names.begin(), names.end(), mass) - names.begin()] = 0;
  std::vector<double> u_after(4), impulses(1);
  EXPECT_EQ(
      gen_fourbar::solve_impulse(st.q.data(), st.u.data(), st.t, st.parameters.data(), u_after.data(), impulses.data()),
      Status::unphysical_mass);
  EXPECT_STREQ(codegen::describe(Status::unphysical_mass), "a mass must be positive at the parameters");
  try {
    (void)kanedyn::solve_impulse(m, st);
    ADD_FAILURE() << "the library solved a massless four-bar";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("mass of particle 'P1' must be positive, got 0"), std::string::npos)
        << e.what();
  }
}

// A restitution given by a parameter acts in the generated code too (u_after = -e u, lambda =
// m (1 + e) u in closed form, m = 2, u = 3), and out of [0, 1] is a status.
TEST(Codegen, RestitutionParameterActsAndOutOfRangeIsAStatus) {
  const double q[1] = {1.0}, u[1] = {3.0};
  double u_after[1], impulses[1];
  for (const double e : {0.0, 0.25, 1.0}) {
    const double parameters[2] = {2.0, e};  // {m, e}
    ASSERT_EQ(gen_wall_restitution::solve_impulse(q, u, 0.0, parameters, u_after, impulses), Status::ok) << e;
    EXPECT_NEAR(u_after[0], -3.0 * e, 1e-14) << e;
    EXPECT_NEAR(impulses[0], 6.0 * (1 + e), 1e-13) << e;
  }
  const double bad[2] = {2.0, 1.5};
  EXPECT_EQ(gen_wall_restitution::solve_impulse(q, u, 0.0, bad, u_after, impulses), Status::restitution_out_of_range);
  EXPECT_STREQ(codegen::describe(Status::restitution_out_of_range),
               "an impact's restitution must lie in [0, 1] at the parameters");
}

// With the rod upright both ends move alike along the normal: the library refuses the redundant
// impacts, and the generated code says so.
TEST(Codegen, RedundantImpactsAreAStatus) {
  const CompiledModel m = kanedyn::load(path("tests/data/codegen_rod_on_rising_platform.yaml"));
  kane::State st = kanedyn::file_state(m);
  st.q[2] = std::acos(-1.0) / 2;
  impulse::ImpulseWorkspace ws(m.system(), m.impulse());
  EXPECT_THROW(impulse::solve(m.system(), ws, st, m.impulse()), Error);
  std::vector<double> u_after(3), impulses(2);
  EXPECT_EQ(gen_codegen_rod_on_rising_platform::solve_impulse(st.q.data(), st.u.data(), st.t, st.parameters.data(),
                                                              u_after.data(), impulses.data()),
            Status::redundant_impacts);
}

// A coupler too short to close the loop: the library's Newton throws, the generated one says so.
TEST(Codegen, NoAssemblyIsAStatus) {
  const CompiledModel m = kanedyn::load(path("examples/fourbar.yaml"));
  kane::State st = kanedyn::file_state(m);
  const auto& names = m.description().parameter_names;
  st.parameters[std::find(names.begin(), names.end(), "L2") - names.begin()] = 0.1;
  kane::KinematicsWorkspace kin(m.system());
  kane::State library = st;
  EXPECT_THROW(kane::solve_configuration(m.system(), kin, library, {1, 2}), Error);
  std::vector<double> q(st.q.data(), st.q.data() + st.q.size());
  EXPECT_EQ(gen_fourbar::assemble(q.data(), st.t, st.parameters.data()), Status::not_assembled);
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_EQ(q[i], st.q[static_cast<Eigen::Index>(i)]);  // left as given
}

// A NaN speed gives no number that looks like a result.
TEST(Codegen, NonFiniteInputIsAStatus) {
  const CompiledModel m = kanedyn::load(path("examples/fourbar.yaml"));
  kane::State st = kanedyn::file_state(m);
  st.u[3] = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> u_after(4), impulses(1);
  EXPECT_EQ(
      gen_fourbar::solve_impulse(st.q.data(), st.u.data(), st.t, st.parameters.data(), u_after.data(), impulses.data()),
      Status::not_finite);
}

TEST(Codegen, GeneratedNamesAndDefaultsFollowTheModel) {
  const CompiledModel m = kanedyn::load(path("examples/fourbar.yaml"));
  ASSERT_EQ(gen_fourbar::speed_names.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_EQ(std::string(gen_fourbar::speed_names[i]), m.description().speed_names[i]);
  for (std::size_t i = 0; i < m.system().default_parameters().size(); ++i)
    EXPECT_EQ(gen_fourbar::default_parameters[i], m.system().default_parameters()[i]);  // bit for bit: hex literals
  EXPECT_EQ(std::string(gen_fourbar::impact_names[0]), "R");
}

using testing_support::run_cli;

TEST(CodegenCli, ModelWithoutAnImpulseSectionIsRejected) {
  const auto r = run_cli("codegen " + path("examples/pendulum.yaml"));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("has no impulse: section; codegen writes the impulse solve"), std::string::npos) << r.out;
}

TEST(CodegenCli, NameMustBeAnIdentifier) {
  const auto r = run_cli("codegen " + path("examples/fourbar.yaml") + " --name 4bar");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--name '4bar': the namespace of the generated code must be a C++ identifier"),
            std::string::npos)
      << r.out;
}

TEST(CodegenCli, NameMustNotBeAKeyword) {
  const auto r = run_cli("codegen " + path("examples/fourbar.yaml") + " --name new");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("--name 'new': the namespace of the generated code cannot be a C++ keyword"), std::string::npos)
      << r.out;
}

TEST(CodegenCli, MinimalMethodIsRejected) {
  std::ifstream in(path("examples/fourbar.yaml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("impulse:\n"), 9, "impulse:\n  method: minimal\n");
  const std::string file = ::testing::TempDir() + "codegen_minimal.yaml";
  std::ofstream(file) << text;
  const auto r = run_cli("codegen " + file);
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("codegen writes the nonminimal impulse solve; remove `method: minimal`"), std::string::npos)
      << r.out;
}

// --set changes the defaults written into the header (x3 = 1 is 0x1p+0 exactly).
TEST(CodegenCli, SetChangesTheDefaults) {
  const auto r = run_cli("codegen " + path("examples/fourbar.yaml") + " --set x3=1");
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("0x1p+0}};  // the model file's values"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace kanedyn
