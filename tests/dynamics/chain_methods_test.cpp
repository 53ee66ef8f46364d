// The default integrator against the one it replaced (BDF) on the 16-link chain of the benchmarks
// (tests/support/falling_chain.hpp), 10 s at rtol 1e-8. The freely released chain is chaotic: its
// whip amplifies tolerance-sized differences ~1e4-fold within 2 s (Adams and BDF differ by 6e-5
// rad at t = 2 s, by O(1) at 10 s), so no final state of it can be checked. With joint damping
// c = 1e-3 N m s (a decay time of the whipping modes below a second, the slow swing lightly
// damped) the motion is no longer chaotic and two correct methods must agree at t = 10 s.
#include "../support/falling_chain.hpp"
#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/compile_equations.hpp"
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/kanedyn.hpp"

#include <gtest/gtest.h>

#include <string>

namespace {

using namespace kanedyn;

dynamics::Result run(const std::string& integrator) {
  return simulate(loads(testing_support::falling_chain_model(16, integrator, 1e-3), "chain.yaml"));
}

TEST(ChainMethods, TheDefaultAgreesWithBdfAfterTenSeconds) {
  const dynamics::Result chosen = run("{rtol: 1e-8, atol: 1e-10}");
  const dynamics::Result bdf = run("{method: bdf, rtol: 1e-8, atol: 1e-10}");
  EXPECT_EQ(chosen.method, integrate::Method::adams);  // joint damping 1e-3 is far from stiff
  ASSERT_EQ(chosen.final.t, 10.0);
  ASSERT_EQ(bdf.final.t, 10.0);
  // Each run keeps its local errors below rtol |y| + atol (|q| <= ~10 rad, |u| <= ~10 rad/s at
  // the end) and the damped chain does not amplify them: measured 2e-7 rad apart. 100 rtol |y|
  // = 1e-5 allows the accumulation over ~1e4 steps; a wrong method or a lost event would differ
  // by O(1).
  const double dq = (chosen.final.q - bdf.final.q).cwiseAbs().maxCoeff();
  const double du = (chosen.final.u - bdf.final.u).cwiseAbs().maxCoeff();
  EXPECT_LT(dq, 1e-5);
  EXPECT_LT(du, 1e-5);
  // Not trivially at rest: the chain still swings, far from its start.
  EXPECT_GT(chosen.final.u.cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_GT(std::abs(chosen.final.q[0] + 0.5), 0.5);
  // Energy: both lose the same work to the dampers. The bound is the states' (1e-5) relative to
  // |E| = 2.5 J: the runs' energies were measured 1.1e-6 J apart (4e-7 relative), which varies
  // from build to build with the step sequence (GiNaC's term order changes the round-off).
  EXPECT_NEAR(chosen.energy_final, bdf.energy_final, 1e-5 * std::abs(bdf.energy_final));
  std::cout << "max |dq| = " << dq << ", max |du| = " << du << ", steps adams " << chosen.steps << ", bdf " << bdf.steps
            << "\n";
}

}  // namespace

// The articulated-body pass (the compiler's choice for this 8-link chain) hands over to the
// factorization while a switched-on row is in force: at t = 0.3 s a brake stops joint 2
// (u2 = 0, an impulsive activation), and the chain swings on with 7 speeds under the row. The same
// run with u' by the factorization throughout must give the same motion.
TEST(ChainMethods, ArticulatedBodyHandsOverToTheFactorizationWhileARowIsInForce) {
  std::string yaml = testing_support::falling_chain_model(8, "{method: adams, rtol: 1e-10, atol: 1e-12}", 1e-3);
  const std::string end = "}\n";
  yaml.replace(yaml.rfind(end), end.size(),
               ", events: [{name: brake, when: t - 0.3, direction: rising, "
               "activate: {nonholonomic: [{name: stop, expr: u2}], dependent: [u2]}}]}\n");
  const CompiledModel m = loads(yaml, "chain.yaml");
  ASSERT_EQ(m.equations().accelerations(), dynamics::Accelerations::articulated_body);
  const dynamics::CompiledEquations factored =
      dynamics::compile_equations(m.system(), m.symbolic().derivation, *m.description().simulate,
                                  {dynamics::InertiaForces::recursion, dynamics::Accelerations::factorization});
  dynamics::DynamicsWorkspace ws(m.equations());
  const kane::State start = dynamics::initial_state(m.equations(), ws);
  dynamics::Options one_second;
  one_second.duration = 1.0;
  const dynamics::Result by_pass = dynamics::simulate(m.equations(), start, one_second);
  const dynamics::Result by_factorization = dynamics::simulate(factored.equations, start, one_second);
  ASSERT_EQ(by_pass.events.size(), 1u);
  EXPECT_EQ(by_pass.events[0].kind, "activate");
  EXPECT_NEAR(by_pass.events[0].time, 0.3, 1e-9);
  EXPECT_EQ(by_pass.final.u[1], 0.0) << "u2 is the row's dependent speed";
  EXPECT_GT(std::abs(by_pass.events[0].u_before[1]), 0.1) << "the brake takes a speed";
  // The two routes differ by round-off, which 1 s of the damped chain amplifies far less than
  // the tolerance: 1e-7 allows 1e4 steps of rtol 1e-10 accumulated; a wrong u' under the row
  // (the pass ignoring it) would differ by O(1).
  EXPECT_LT((by_pass.final.q - by_factorization.final.q).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_LT((by_pass.final.u - by_factorization.final.u).cwiseAbs().maxCoeff(), 1e-7);
}
