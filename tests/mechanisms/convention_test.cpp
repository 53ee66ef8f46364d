// One sign convention for impacts and contacts (docs/model-format.md): the normal points from B
// towards A, the direction in which A separates from B; A receives +lambda n. The same collision
// is written three ways — as a `simulate:` contact, as an `impulse:` impact with points [A, B]
// and normal n, and as one with points [B, A] and normal -n — and all three must agree.
#include "../support/mechanics.hpp"

namespace kanedyn::mech {
namespace {

// A pendulum bob P (angle th from the x axis) swings down into a floor at y = -0.8 through the
// fixed point W. Contact gap: the bob's height above the floor.
std::string pendulum(const std::string& impulse_section) {
  return R"(kanedyn: 1
name: Pendulum bob on a floor
parameters: {L: 1.0, m: 1.0, g: 9.81}
coordinates: [th]
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: th}}
points:
  O: {fixed_in: N}
  P: {from: O, position: [L, 0, 0], frame: A}
  W: {from: O, position: [0, -0.8, 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {th: 0}
  speeds: {u1: -2}
)" + impulse_section +
         R"(
simulate:
  duration: 0.3
  integrator: {method: bdf, rtol: 1e-12, atol: 1e-12}
  contacts:
    - {name: floor, points: [P, W], gap: "L*sin(th) + 0.8", normal: [0, 1, 0], restitution: 0.5, rest_speed: 1e-6}
)";
}

TEST(Convention, ContactAndImpactsWrittenBothWaysAgree) {
  const CompiledModel sim = loads(pendulum(""), "pendulum-contact.yaml");
  const dynamics::Result run = simulate(sim);
  const dynamics::EventRecord* hit = nullptr;
  for (const auto& e : run.events)
    if (e.kind == "impact") hit = hit ? hit : &e;
  ASSERT_NE(hit, nullptr) << "the bob never reached the floor";
  // Swinging down (u1 < 0) before, up after: the floor pushes the bob along +j.
  ASSERT_LT(hit->u_before[0], 0);
  EXPECT_GT(hit->u_after[0], 0);
  EXPECT_GT(hit->impulse, 0);  // compressive

  for (const std::string section :
       {"impulse:\n  impacts:\n    - {name: floor, points: [P, W], normal: [0, 1, 0], restitution: 0.5}\n",
        "impulse:\n  impacts:\n    - {name: floor, points: [W, P], normal: [0, -1, 0], restitution: 0.5}\n"}) {
    const CompiledModel m = loads(pendulum(section), "pendulum-impact.yaml");
    kane::State st = file_state(m);
    st.q = hit->q;
    st.u = hit->u_before;
    st.t = hit->time;
    const impulse::Result r = solve_impulse(m, st);
    // Both solve the same 1 x 1 impulse-momentum relation at the same state: round-off apart.
    EXPECT_NEAR(r.u_after[0], hit->u_after[0], 1e-12 * std::abs(hit->u_before[0])) << section;
    EXPECT_NEAR(r.impulses[0], hit->impulse, 1e-12 * hit->impulse) << section;
    // Newton's law along the normal: the rebound is -e times the approach (tangent speed of P is
    // along the normal up to cos th, the same factor before and after).
    EXPECT_NEAR(r.u_after[0], -0.5 * hit->u_before[0], 1e-12 * std::abs(hit->u_before[0])) << section;
  }
}

}  // namespace
}  // namespace kanedyn::mech
