// One compiled System and Problem shared by two threads, each with its own Workspace: the results
// are bit-identical to a serial run (the System is immutable; evaluation writes only workspaces).
#include "../support/mechanics.hpp"

#include <thread>

namespace kanedyn::mech {
namespace {

// A sweep of entry states: the rigid body of rigid_body_ground.yaml with varied speeds and
// orientation (each a different solve), through the body's whole pipeline (kinematics tape, Q, T).
std::vector<kane::State> sweep(const kane::State& base, int n) {
  std::vector<kane::State> out;
  for (int i = 0; i < n; ++i) {
    kane::State s = base;
    s.q[3] += 0.01 * i;
    s.q[5] -= 0.013 * i;
    s.u[2] = -1.0 - 0.01 * i;  // always falling: the corner closes on the ground
    s.u[4] = 0.5 * std::sin(0.1 * i);
    out.push_back(s);
  }
  return out;
}

std::vector<Eigen::VectorXd> solve_all(const kane::System& sys, const impulse::Problem& p,
                                       const std::vector<kane::State>& states) {
  impulse::ImpulseWorkspace ws(sys, p);
  impulse::Result r;
  std::vector<Eigen::VectorXd> out;
  for (const auto& st : states) {
    impulse::solve(sys, ws, st, p, r);
    Eigen::VectorXd v(r.u_after.size() + 1);
    v << r.u_after, r.impulses[0];
    out.push_back(v);
  }
  return out;
}

TEST(Threads, TwoWorkspacesOnOneSystemGiveIdenticalResults) {
  const CompiledModel m = load(example("rigid_body_ground.yaml"));
  const kane::System& system = m.system();
  const kane::State base = file_state(m);
  const impulse::Problem& problem = m.impulse();
  const auto states_a = sweep(base, 400), states_b = sweep(base, 400);

  const auto serial = solve_all(system, problem, states_a);
  std::vector<Eigen::VectorXd> ra, rb;
  std::thread ta([&] { ra = solve_all(system, problem, states_a); });
  std::thread tb([&] { rb = solve_all(system, problem, states_b); });
  ta.join();
  tb.join();
  ASSERT_EQ(ra.size(), serial.size());
  ASSERT_EQ(rb.size(), serial.size());
  for (std::size_t i = 0; i < serial.size(); ++i) {
    // Exact equality: the same operations on the same inputs; any sharing of scratch between the
    // threads would show as a difference.
    EXPECT_EQ(ra[i], serial[i]) << i;
    EXPECT_EQ(rb[i], serial[i]) << i;
  }
  // The sweep is not constant (equality above is not vacuous).
  EXPECT_GT((serial.front() - serial.back()).norm(), 0.1);
}

}  // namespace
}  // namespace kanedyn::mech
