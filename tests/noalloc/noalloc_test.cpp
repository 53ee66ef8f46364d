// An impulse solve, a right-hand side of the equations of motion and a linearization allocate no heap memory after
// warm-up (the issues: "no symbolic work and no heap allocation per evaluation"; "no allocation
// per right-hand side or per solve"). Global operator new/delete are replaced
// to count allocations; Eigen allocates with malloc, not new, so malloc and its relatives are
// interposed too (forwarding to glibc's __libc_* entry points). This file is alone in its test
// program so the replacement affects no other test.
#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/compile_equations.hpp"
#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"

#include "../support/allocation_counter.hpp"
#include "../support/chain_model.hpp"
#include "../support/falling_chain.hpp"

#include "fourbar_impulse.hpp"  // kanedyn codegen examples/fourbar.yaml, made at build time

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <new>

namespace kanedyn {
namespace {

using testing_support::count;
using testing_support::Counts;

TEST(NoAlloc, CountersSeeAllocations) {
  // The counters work: a std::vector (operator new) and an Eigen vector (malloc) are seen.
  const Counts c = count([] {
    std::vector<double> v(100);
    Eigen::VectorXd e(100);
    v[1] = e.size();
    asm volatile("" : : "g"(v.data()), "g"(e.data()) : "memory");
  });
  EXPECT_GE(c.news, 1);
  EXPECT_GE(c.mallocs, 1);
}

class NoAllocSolve : public ::testing::TestWithParam<std::pair<const char*, impulse::Method>> {};

TEST_P(NoAllocSolve, AfterWarmUp) {
  const auto [file, method] = GetParam();
  const CompiledModel m = load(std::string(KANEDYN_SOURCE_DIR) + "/examples/" + file);
  const kane::System& system = m.system();
  kane::State state = file_state(m);
  const impulse::Problem problem = m.impulse().with_method(method);
  impulse::ImpulseWorkspace ws(system, problem);
  impulse::Result result;
  impulse::solve(system, ws, state, problem, result);  // warm-up: sizes the result's buffers
  const Eigen::VectorXd first = result.u_after;
  const Counts c = count([&] {
    for (int i = 0; i < 20; ++i) {
      state.u[0] += 1e-3;  // a different entry state each time (the independent speed u1)
      impulse::solve(system, ws, state, problem, result);
    }
  });
  EXPECT_EQ(c.news, 0) << file;
  EXPECT_EQ(c.mallocs, 0) << file;
  EXPECT_NE(result.u_after, first);  // the solves did run
}

INSTANTIATE_TEST_SUITE_P(Examples, NoAllocSolve,
                         ::testing::Values(std::pair{"fourbar.yaml", impulse::Method::nonminimal},
                                           std::pair{"fourbar.yaml", impulse::Method::minimal},
                                           std::pair{"double_pendulum_wall.yaml", impulse::Method::nonminimal},
                                           std::pair{"double_pendulum_wall.yaml", impulse::Method::minimal},
                                           std::pair{"slider_crank.yaml", impulse::Method::nonminimal},
                                           std::pair{"slider_crank.yaml", impulse::Method::minimal},
                                           std::pair{"rigid_body_ground.yaml", impulse::Method::nonminimal},
                                           std::pair{"rigid_body_ground.yaml", impulse::Method::minimal},
                                           std::pair{"joint_lock.yaml", impulse::Method::nonminimal},
                                           std::pair{"sled_knife_edge.yaml", impulse::Method::nonminimal},
                                           std::pair{"sled_knife_edge.yaml", impulse::Method::minimal}));

// The same through `kanedyn codegen`'s header (tests/CMakeLists.txt makes it): stack arrays only.
TEST(NoAlloc, GeneratedFourbarNewCrankAngleAssembleAndSolve) {
  const CompiledModel m = load(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  kane::State state = file_state(m);
  double u_after[4] = {}, impulse[1] = {};
  int failures = 0;
  const Counts c = count([&] {
    for (int i = 1; i <= 20; ++i) {
      state.q[0] = 0.2 + 1e-3 * i;
      failures += gen_fourbar::assemble(state.q.data(), state.t, state.parameters.data()) != codegen::Status::ok;
      failures += gen_fourbar::solve_impulse(state.q.data(), state.u.data(), state.t, state.parameters.data(), u_after,
                                             impulse) != codegen::Status::ok;
    }
  });
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
  EXPECT_EQ(failures, 0);
  EXPECT_GT(impulse[0], 0);  // the striker pushes P1 up
}

// A new crank angle of the four-bar (bench_impulse's BM_FourbarNewQ1): Newton for the solved
// coordinates from the previous assembly, then the whole impulse solve.
TEST(NoAlloc, FourbarNewCrankAngleNewtonAndSolve) {
  const CompiledModel m = load(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  const kane::System& system = m.system();
  kane::State state = file_state(m);
  impulse::ImpulseWorkspace ws(system, m.impulse());
  impulse::Result result;
  const std::vector<std::size_t> solve = {1, 2};  // q2, q3
  impulse::solve(system, ws, state, m.impulse(), result);
  const Eigen::VectorXd first = result.u_after;
  const Counts c = count([&] {
    for (int i = 1; i <= 20; ++i) {
      state.q[0] = 0.2 + 1e-3 * i;
      kane::solve_configuration(system, ws.kin, state, solve);
      impulse::solve(system, ws, state, m.impulse(), result);
    }
  });
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
  EXPECT_NE(result.u_after, first);
}

// The right-hand side in the mode a run starts in (the model's rows and simulate: active:): a
// closed loop (four-bar), a quaternion body (spinning body), switchable holonomic and
// nonholonomic rows in force (the rimless wheel's stance foot), a locked joint (the arm).
class NoAllocRhs : public ::testing::TestWithParam<const char*> {};

TEST_P(NoAllocRhs, AfterWarmUp) {
  const CompiledModel m = load(std::string(KANEDYN_SOURCE_DIR) + "/examples/" + GetParam());
  const dynamics::Equations& eq = m.equations();
  const kane::State state = file_state(m);
  dynamics::DynamicsWorkspace ws(eq);
  dynamics::Mode mode;
  for (std::size_t r = 0; r < eq.rows().size(); ++r)
    if (std::find(eq.spec().active.begin(), eq.spec().active.end(), eq.rows()[r].name) != eq.spec().active.end()) {
      mode.rows.push_back(r);
      mode.dependent.push_back(static_cast<std::size_t>(eq.rows()[r].dependent));
    }
  dynamics::set_mode(eq, ws, std::move(mode));
  ws.state.parameters = state.parameters;
  Eigen::VectorXd y(state.q.size() + state.u.size()), ydot(y.size());
  y << state.q, state.u;
  dynamics::evaluate_rhs(eq, ws, 0.0, y.data(), ydot.data());  // warm-up
  const Eigen::VectorXd first = ydot;
  const Counts c = count([&] {
    for (int i = 0; i < 20; ++i) {
      y.array() += 1e-4;  // a different state each time
      dynamics::evaluate_rhs(eq, ws, 0.01 * i, y.data(), ydot.data());
    }
  });
  EXPECT_EQ(c.news, 0) << GetParam();
  EXPECT_EQ(c.mallocs, 0) << GetParam();
  EXPECT_NE(ydot, first);  // the evaluations did run
}

INSTANTIATE_TEST_SUITE_P(Examples, NoAllocRhs,
                         ::testing::Values("fourbar_gravity.yaml", "spinning_body.yaml", "rimless_wheel.yaml",
                                           "arm_lock.yaml", "pendulum.yaml"));

// The chains of the benchmarks: in the impulse solve T factorized by the fixed-size LU (N = 3, 6)
// and Q by Cholesky (N = 12, 40); Q by composite inertia (N = 40) and by points (the shorter and
// absolute chains); in the right-hand side the fixed-size LU (N = 3, 6 relative with L by the
// recursion, the absolute chain with L by the tape) and the articulated-body pass (N = 12, 40).
class NoAllocChain : public ::testing::TestWithParam<std::pair<int, testing_support::ChainAngles>> {};

TEST_P(NoAllocChain, SolveAndRhsAfterWarmUp) {
  const auto [n, angles] = GetParam();
  const CompiledModel m = loads(testing_support::chain_model(n, angles), "chain.yaml", {},
                                CompileOptions{.tangents = false, .equations = true});
  // The composite-inertia recursion is chosen for the long relative chain (N = 40) only.
  EXPECT_EQ(m.system().mass_matrix_method(),
            n == 40 ? kane::MassMatrixMethod::composite_inertia : kane::MassMatrixMethod::point_sum);
  EXPECT_EQ(m.equations().inertia_forces(), angles == testing_support::ChainAngles::relative
                                                ? dynamics::InertiaForces::recursion
                                                : dynamics::InertiaForces::tape);
  EXPECT_EQ(m.equations().accelerations(),
            n > 6 ? dynamics::Accelerations::articulated_body : dynamics::Accelerations::factorization);
  kane::State state = file_state(m);
  impulse::ImpulseWorkspace iws(m.system(), m.impulse());
  impulse::Result result;
  impulse::solve(m.system(), iws, state, m.impulse(), result);
  if (!result.warnings.empty()) {  // the tip leaves the wall (a warning is text, and allocates): reverse
    state.u *= -1.0;
    impulse::solve(m.system(), iws, state, m.impulse(), result);
  }
  ASSERT_TRUE(result.warnings.empty()) << result.warnings.front();
  const dynamics::Equations& eq = m.equations();
  dynamics::DynamicsWorkspace dws(eq);
  dws.state.parameters = state.parameters;
  Eigen::VectorXd y(state.q.size() + state.u.size()), ydot(y.size());
  y << state.q, state.u;
  dynamics::evaluate_rhs(eq, dws, 0.0, y.data(), ydot.data());
  const Eigen::VectorXd first_u = result.u_after, first_ydot = ydot;
  const Counts c = count([&] {
    for (int i = 0; i < 10; ++i) {
      state.u[0] += 1e-3;
      impulse::solve(m.system(), iws, state, m.impulse(), result);
      y.array() += 1e-4;
      dynamics::evaluate_rhs(eq, dws, 0.01 * i, y.data(), ydot.data());
    }
  });
  EXPECT_EQ(c.news, 0) << n;
  EXPECT_EQ(c.mallocs, 0) << n;
  EXPECT_NE(result.u_after, first_u);
  EXPECT_NE(ydot, first_ydot);
}

INSTANTIATE_TEST_SUITE_P(Chains, NoAllocChain,
                         ::testing::Values(std::pair{3, testing_support::ChainAngles::relative},
                                           std::pair{6, testing_support::ChainAngles::relative},
                                           std::pair{12, testing_support::ChainAngles::relative},
                                           std::pair{40, testing_support::ChainAngles::relative},
                                           std::pair{4, testing_support::ChainAngles::absolute}));

// The falling chain of the simulation benchmarks with joint damping: the recursion with gravity's
// part of F and the damping forces from the tape, then u' by the articulated-body pass (the
// compiler's choice) and by Cholesky of Q.
class NoAllocFallingChain : public ::testing::TestWithParam<dynamics::Accelerations> {};

TEST_P(NoAllocFallingChain, RhsAfterWarmUp) {
  const CompiledModel m = loads(testing_support::falling_chain_model(16, "", 0.05), "chain.yaml");
  ASSERT_EQ(m.equations().accelerations(), dynamics::Accelerations::articulated_body);
  const dynamics::CompiledEquations ce = dynamics::compile_equations(
      m.system(), m.symbolic().derivation, *m.description().simulate, {dynamics::InertiaForces::recursion, GetParam()});
  const dynamics::Equations& eq = ce.equations;
  const kane::State state = file_state(m);
  dynamics::DynamicsWorkspace ws(eq);
  ws.state.parameters = state.parameters;
  Eigen::VectorXd y(state.q.size() + state.u.size()), ydot(y.size());
  y << state.q, state.u;
  dynamics::evaluate_rhs(eq, ws, 0.0, y.data(), ydot.data());  // warm-up
  const Eigen::VectorXd first = ydot;
  const Counts c = count([&] {
    for (int i = 0; i < 20; ++i) {
      y.array() += 1e-3;
      dynamics::evaluate_rhs(eq, ws, 0.01 * i, y.data(), ydot.data());
    }
  });
  EXPECT_EQ(c.news, 0);
  EXPECT_EQ(c.mallocs, 0);
  EXPECT_NE(ydot, first);
}

INSTANTIATE_TEST_SUITE_P(Accelerations, NoAllocFallingChain,
                         ::testing::Values(dynamics::Accelerations::articulated_body,
                                           dynamics::Accelerations::factorization));

// A linearization fills its workspace and its result in place: a second one at the same state
// allocates nothing (plain, with solved coordinates, with nonholonomic constraints).
class NoAllocLinearize : public ::testing::TestWithParam<const char*> {};

TEST_P(NoAllocLinearize, SecondCallOnTheSameWorkspace) {
  const CompiledModel m =
      load(std::string(KANEDYN_SOURCE_DIR) + "/examples/" + GetParam(), {}, CompileOptions{.linearization = true});
  const kane::State state = file_state(m);
  const std::vector<std::size_t> solved = solved_coordinates(m);
  const linearize::Selection selection = file_selection(m);
  linearize::LinearizeWorkspace ws(m.equations(), m.linearization());
  linearize::LinearModel lm;
  linearize::linearize(m.equations(), m.linearization(), ws, state, solved, selection, lm);  // warm-up
  const linearize::LinearModel first = lm;
  const Counts c = count([&] {
    for (int i = 0; i < 3; ++i)
      linearize::linearize(m.equations(), m.linearization(), ws, state, solved, selection, lm);
  });
  EXPECT_EQ(c.news, 0) << GetParam();
  EXPECT_EQ(c.mallocs, 0) << GetParam();
  EXPECT_EQ(lm.A, first.A);  // the same numbers, to the bit
  EXPECT_EQ(lm.eigenvalues, first.eigenvalues);
  EXPECT_EQ(lm.states, first.states);
}

INSTANTIATE_TEST_SUITE_P(Examples, NoAllocLinearize,
                         ::testing::Values("pendulum.yaml", "fourbar_gravity.yaml", "bicycle.yaml"));

}  // namespace
}  // namespace kanedyn
