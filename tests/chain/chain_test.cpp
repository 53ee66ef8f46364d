// The N-link chain of the benchmarks: its impulse in relative and in absolute joint angles (two
// coordinate choices, different partial velocities and Q) gives the same physical motion.
#include "../support/chain_model.hpp"
#include "../support/mechanics.hpp"
#include "kanedyn/kanedyn.hpp"

#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"

#include <gtest/gtest.h>

namespace kanedyn {
namespace {

using testing_support::chain_model;
using testing_support::ChainAngles;

mech::Solved chain(int n, ChainAngles a, double e) {
  return mech::Solved(io::load_model_from_string(chain_model(n, a, e), "chain.yaml"));
}

class ChainSizes : public ::testing::TestWithParam<int> {};

TEST_P(ChainSizes, RelativeAndAbsoluteAnglesAgree) {
  const int n = GetParam();
  // Relative entry speeds u = (1, 0, ..., 0) turn the whole chain rigidly at 1 rad/s; in absolute
  // angles that is every link at 1 rad/s. Build the absolute model's entry speeds to match.
  const mech::Solved rel = chain(n, ChainAngles::relative, 0.5);
  model::Description abs_d = io::load_model_from_string(chain_model(n, ChainAngles::absolute, 0.5), "chain-abs.yaml");
  for (int i = 2; i <= n; ++i) abs_d.state->speeds["u" + std::to_string(i)] = 1.0;
  const CompiledModel abs_m = compile_model(abs_d);
  const impulse::Result abs_r = solve_impulse(abs_m, file_state(abs_m));
  // Absolute link rates are partial sums of the relative joint rates.
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    sum += rel.result.u_after[i];
    // Two LU solves of differently conditioned T (cond grows with n): 1e-9 relative.
    EXPECT_NEAR(abs_r.u_after[i], sum, 1e-9 * (1 + std::abs(sum))) << "link " << i + 1;
  }
  EXPECT_NEAR(abs_r.impulses[0], rel.result.impulses[0], 1e-9 * rel.result.impulses[0]);
  EXPECT_NEAR(abs_r.kinetic_energy_after, rel.result.kinetic_energy_after, 1e-9 * rel.result.kinetic_energy_before);
  EXPECT_GT(rel.result.impulses[0], 0);  // the tip was moving into the wall
}

TEST_P(ChainSizes, ElasticImpactConservesEnergyAndObeysNewtonsLaw) {
  const int n = GetParam();
  const mech::Solved c = chain(n, ChainAngles::relative, 1.0);
  EXPECT_NEAR(c.result.kinetic_energy_after, c.result.kinetic_energy_before, 1e-10 * c.result.kinetic_energy_before);
  // Tip normal speed reverses exactly (e = 1): n . v_tip after = - n . v_tip before.
  const std::size_t tip = static_cast<std::size_t>(c.system->description().point_index("P" + std::to_string(n)));
  const double before = (kane::J(*c.system, c.ws->kin, tip) * c.result.u_before)[0];
  const double after = (kane::J(*c.system, c.ws->kin, tip) * c.result.u_after)[0];
  EXPECT_GT(before, 0);
  EXPECT_NEAR(after, -before, 1e-12 * std::abs(before));
  // Impulse-momentum: Q (u2 - u1) = J_tip^T (-lambda n) (the tip, point A, receives -lambda n).
  const Eigen::VectorXd lhs = c.ws->kin.Q * (c.result.u_after - c.result.u_before);
  const Eigen::VectorXd rhs = -c.result.impulses[0] * kane::J(*c.system, c.ws->kin, tip).row(0).transpose();
  EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-10 * (1 + rhs.cwiseAbs().maxCoeff()));
}

INSTANTIATE_TEST_SUITE_P(Sizes, ChainSizes, ::testing::Values(2, 4, 8, 16));

}  // namespace
}  // namespace kanedyn
