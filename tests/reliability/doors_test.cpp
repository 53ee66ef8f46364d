// Every door gives the same answer (tests/data/doors/README.md): a hostile value that reaches a
// solve is refused with the same located message by the C++ api's single solve, its Jacobians,
// its sweep, a caller's own workspace (the stage itself) and the command line; a parameter acts
// wherever it appears. tests/python/test_doors.py runs the same cases through Python.
#include "../support/error_of.hpp"
#include "../support/run_cli.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

using namespace kanedyn;

const std::string kSource = KANEDYN_SOURCE_DIR;
const std::string kJointLock = kSource + "/examples/joint_lock.yaml";
const std::string kWall = kSource + "/tests/data/doors/wall_restitution.yaml";

using testing_support::error_of;

// The text from the file name on: what every door must print alike (a door may add its context,
// "sweep at point 0 (q1 = 0.2): ", before it).
std::string located(const std::string& message) {
  const auto at = message.find("joint_lock.yaml:");
  const auto at_wall = message.find("wall_restitution.yaml:");
  const auto from = at != std::string::npos ? at : at_wall;
  return from == std::string::npos ? message : message.substr(from);
}

// The lock q2 - qlock = 0 (qlock = 0.5) cannot activate at q2 = 0.7: residual 0.2.
TEST(Doors, JointLockOffItsConstraintIsRefusedByEveryDoor) {
  const CompiledModel m = load(kJointLock, {{"q2", 0.7}}, {.tangents = true});
  const kane::State st = file_state(m);
  const std::string api = located(error_of([&] { return solve_impulse(m, st); }));
  EXPECT_NE(api.find("joint_lock.yaml:"), std::string::npos) << api;
  EXPECT_NE(api.find("activated holonomic constraint 'lock' does not hold at the state (residual 0.2)"),
            std::string::npos)
      << api;

  EXPECT_EQ(located(error_of([&] { return solve_impulse(m, st, impulse::Method::minimal); })), api);
  EXPECT_EQ(located(error_of([&] { return jacobians(m, st); })), api);
  // The sweep names its point between the location and the stage's words.
  const std::string swept_api = located(error_of([&] { return sweep(m, "q1=0.1:0.3:3", "--vary", 1, false); }));
  EXPECT_EQ(swept_api.substr(0, swept_api.find("error: ")), api.substr(0, api.find("error: "))) << swept_api;
  EXPECT_NE(swept_api.find("sweep at point 0 (q1 = 0.1): " + api.substr(api.find("error: ") + 7)), std::string::npos)
      << swept_api;
  // The stage with a workspace of the caller's: the overload that once skipped the check.
  impulse::ImpulseWorkspace ws(m.system(), m.impulse());
  impulse::Result r;
  EXPECT_EQ(located(error_of([&] {
              impulse::solve(m.system(), ws, st, m.impulse(), r);
              return 0;
            })),
            api);

  const auto cli = testing_support::run_cli("impulse " + kJointLock + " --set q2=0.7");
  EXPECT_EQ(cli.status, 1) << cli.out;
  EXPECT_NE(cli.out.find(api), std::string::npos) << cli.out << "\nexpected: " << api;
  const auto sens = testing_support::run_cli("sensitivity " + kJointLock + " --set q2=0.7");
  EXPECT_EQ(sens.status, 1) << sens.out;
  EXPECT_NE(sens.out.find(api), std::string::npos) << sens.out;
  const auto swept = testing_support::run_cli("sweep " + kJointLock + " --set q2=0.7 --vary q1=0.1:0.3:3");
  EXPECT_EQ(swept.status, 1) << swept.out;
  EXPECT_NE(swept.out.find(swept_api), std::string::npos) << swept.out;
}

// u_after = -e u and lambda = m (1 + e) u (m = 2, u = 3): closed forms, for e given after loading.
TEST(Doors, RestitutionGivenByAParameterActsAtEverySolve) {
  const CompiledModel m = load(kWall, {}, {.tangents = true});
  kane::State st = file_state(m);
  for (const double e : {0.0, 0.5, 1.0}) {
    st.parameters[1] = e;  // parameters: {m, e}
    const impulse::Result r = solve_impulse(m, st);
    // One division and one product from exact inputs: a few ulps.
    EXPECT_NEAR(r.u_after[0], -e * 3.0, 1e-14) << e;
    EXPECT_NEAR(r.impulses[0], 2.0 * (1 + e) * 3.0, 1e-13) << e;
    EXPECT_EQ(r.restitution[0], e);
  }
  st.parameters[1] = 0.5;
  // The sweep over e: three different rows, each the closed form.
  const sensitivity::SweepResult s = sweep(m, "e=0:1:3", "--vary", 1, false);
  ASSERT_EQ(s.u_after.rows(), 3);
  for (Eigen::Index i = 0; i < 3; ++i) EXPECT_NEAR(s.u_after(i, 0), -s.values[i] * 3.0, 1e-14) << i;
  // d u_after / d e = -u = -3 through the parameter, equal to d / d restitution:wall (de/de = 1).
  const sensitivity::Jacobians J = jacobians(m, st);
  const auto vars = sensitivity_variables(m);
  auto column = [&](const std::string& name) {
    for (std::size_t j = 0; j < vars.size(); ++j)
      if (vars[j].name == name) return static_cast<Eigen::Index>(j);
    ADD_FAILURE() << "no variable " << name;
    return Eigen::Index{0};
  };
  EXPECT_NEAR(J.d_speeds_after(0, column("e")), -3.0, 1e-13);
  EXPECT_NEAR(J.d_speeds_after(0, column("restitution:wall")), -3.0, 1e-13);
  EXPECT_NEAR(J.d_impulses(0, column("e")), 2.0 * 3.0, 1e-13);  // d lambda / d e = m u
}

TEST(Doors, RestitutionOutOfRangeAtTheStateIsLocatedAtTheImpact) {
  const CompiledModel m = load(kWall, {}, {.tangents = true});
  kane::State st = file_state(m);
  st.parameters[1] = 1.5;
  const std::string api = located(error_of([&] { return solve_impulse(m, st); }));
  EXPECT_NE(api.find("wall_restitution.yaml:23:"), std::string::npos) << api;  // the impact's line
  EXPECT_NE(api.find("impact 'wall': restitution must lie in [0, 1], got 1.5"), std::string::npos) << api;
  EXPECT_EQ(located(error_of([&] { return jacobians(m, st); })), api);
  const std::string swept = error_of([&] { return sweep(m, "e=0:1.5:4", "--vary", 1, false); });
  EXPECT_NE(swept.find("sweep at point 3 (e = 1.5)"), std::string::npos) << swept;
  EXPECT_NE(swept.find("restitution must lie in [0, 1]"), std::string::npos) << swept;
  // The reader refuses the same value given with --set, at the same line.
  const auto cli = testing_support::run_cli("impulse " + kWall + " --set e=1.5");
  EXPECT_EQ(cli.status, 1) << cli.out;
  EXPECT_NE(cli.out.find("wall_restitution.yaml:23:"), std::string::npos) << cli.out;
  EXPECT_NE(cli.out.find("restitution must lie in [0, 1], got e = 1.5"), std::string::npos) << cli.out;
}

// The reader refuses m1 = -2; a state whose parameters changed after loading gets the same verdict
// from the stage, located at the particle.
TEST(Doors, NegativeMassAtTheStateIsRefusedByTheStage) {
  const CompiledModel m = load(kSource + "/examples/fourbar.yaml");
  kane::State st = file_state(m);
  const auto& names = m.description().parameter_names;
  st.parameters[std::find(names.begin(), names.end(), "m1") - names.begin()] = -2;
  const std::string api = error_of([&] { return solve_impulse(m, st); });
  EXPECT_NE(api.find("fourbar.yaml:"), std::string::npos) << api;
  EXPECT_NE(api.find("mass of particle 'P1' must be positive, got -2"), std::string::npos) << api;
  kane::KinematicsWorkspace kin(m.system());
  EXPECT_EQ(error_of([&] {
              kane::complete_state(m.system(), kin, st, {});
              return 0;
            }),
            api);
  const auto cli = testing_support::run_cli("impulse " + kSource + "/examples/fourbar.yaml --set m1=-2");
  EXPECT_EQ(cli.status, 1) << cli.out;
  EXPECT_NE(cli.out.find("mass of particle 'P1' must be positive"), std::string::npos) << cli.out;
}

// A quaternion scaled by 2 scales Q by |q|^4 or more: refused, not solved.
TEST(Doors, NonUnitQuaternionAtTheStateIsRefused) {
  const CompiledModel m = load(kSource + "/examples/spinning_body.yaml");
  kane::State st = file_state(m);
  st.q[0] = 2;
  kane::KinematicsWorkspace kin(m.system());
  const std::string err = error_of([&] {
    kane::complete_state(m.system(), kin, st, {});
    return 0;
  });
  EXPECT_NE(err.find("spinning_body.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("frame 'B': the quaternion has norm 2"), std::string::npos) << err;
}

// A particle leaving the wall (u = -3 < 0): lambda = m (1 + e) u < 0, a pull. Every door warns.
TEST(Doors, PullingImpulseWarnsInEveryDoor) {
  const CompiledModel m = load(kWall, {{"u", -3.0}}, {.tangents = true});
  const kane::State st = file_state(m);
  const impulse::Result r = solve_impulse(m, st);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("impact 'wall' has a negative impulse (-9)"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(jacobians(m, st).result.warnings, r.warnings);
  const sensitivity::SweepResult s = sweep(m, "m=1:2:2", "--vary", 1, false);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[1].point, 1u);
  EXPECT_EQ(s.warnings[1].message, r.warnings[0]);  // m = 2 at point 1, the file's state
  for (const std::string cmd : {"impulse", "sensitivity", "sweep --vary m=1:2:2"}) {
    const auto run = testing_support::run_cli(cmd.substr(0, cmd.find(' ')) + " " + kWall + " --set u=-3" +
                                              (cmd.find(' ') == std::string::npos ? "" : cmd.substr(cmd.find(' '))));
    EXPECT_EQ(run.status, 0) << cmd << ": " << run.out;
    EXPECT_NE(run.out.find("has a negative impulse"), std::string::npos) << cmd << ": " << run.out;
  }
}

// kanedyn impulse and the run's activation event report the same constraint impulse: the
// multiplier is the u2 row of Q (u_after - u_before) (the lock's row C = [0, 1]).
TEST(Doors, ActivationEventReportsItsConstraintImpulse) {
  const CompiledModel m = load(kSource + "/examples/arm_lock.yaml");
  const dynamics::Result run = simulate(m);
  const dynamics::EventRecord* lock = nullptr;
  for (const auto& e : run.events)
    if (e.kind == "activate") lock = &e;
  ASSERT_NE(lock, nullptr);
  ASSERT_EQ(lock->constraint_names, std::vector<std::string>{"elbow"});
  kane::KinematicsWorkspace kin(m.system());
  kane::State at = file_state(m);
  at.q = lock->q;
  kane::evaluate_kinematics(m.system(), kin, at);
  kane::assemble_mass_matrix(m.system(), kin);
  const double expected = (kin.Q * (lock->u_after - lock->u_before))[1];
  EXPECT_GT(std::abs(expected), 0.1);
  // The event's multiplier from the partition's LU, the expectation from Q directly: 1e-12 of
  // the momentum (about 1) covers the two orders of summation.
  EXPECT_NEAR(lock->constraint_impulses[0], expected, 1e-12);
}

}  // namespace
