// The compiled equations of motion against an independent formulation, on random states: the
// inertia remainder L of the recursive accelerations against L_r = sum m v_r . d/dt(v) +
// w_r . (I d/dt(w) + w x I w) with every velocity differentiated as a whole (the formulation the
// recursion replaced), the mass matrix Q (by composite inertia on hinge trees, by points
// otherwise) against sum m v_r . v_s + w_r . I w_s from a fresh derivation, the right-hand side
// u' against Q u' = F - L + C^T mu, C u' = -g, and the impulse solve against the momentum balance
// Q (u2 - u1) = G lambda + C^T mu with that independent Q.
#include "../support/chain_model.hpp"
#include "../support/falling_chain.hpp"
#include "kanedyn/kanedyn.hpp"

#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/compile_equations.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/derivation.hpp"
#include "kanedyn/kane/mass_matrix.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace kanedyn {
namespace {

using GiNaC::ex;
using kane::Vec3;

ex dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Independent tape: nu entries of L, then Q (nu x nu, column-major), both from a fresh derivation.
struct Reference {
  kane::Derivation der;
  compile::Tape tape;
  std::vector<double> slots;
};

Reference reference(const model::Description& d) {
  Reference ref{kane::derive(d), {}, {}};
  kane::Derivation& der = ref.der;
  dynamics::TimeDerivative D(d, der);
  const std::size_t nu = der.nu;
  auto value = [&](const kane::LinearInSpeeds& f) {
    Vec3 v = f.remainder;
    for (std::size_t r = 0; r < nu; ++r)
      for (int i = 0; i < 3; ++i) v[i] += f.partial[r][i] * d.speeds[r];
    return Vec3{der.graph.name(v[0]), der.graph.name(v[1]), der.graph.name(v[2])};
  };
  auto rate = [&](const Vec3& v) { return Vec3{D(v[0]), D(v[1]), D(v[2])}; };
  std::vector<ex> L(nu, 0), Q(nu * nu, 0);
  auto point_mass = [&](const std::string& point, const ex& m) {
    const kane::LinearInSpeeds& v = der.points[d.point_index(point)].v_NP_N;
    const Vec3 a = rate(value(v));
    for (std::size_t r = 0; r < nu; ++r) {
      L[r] += m * dot(v.partial[r], a);
      for (std::size_t s = 0; s < nu; ++s) Q[s * nu + r] += m * dot(v.partial[r], v.partial[s]);
    }
  };
  for (const auto& p : d.particles) point_mass(p.point, p.mass.value);
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const model::Body& body = d.bodies[b];
    point_mass(body.mass_center, body.mass.value);
    const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
    auto times_I = [&](const Vec3& x) -> Vec3 {
      return {I[0].value * x[0] + I[3].value * x[1] + I[5].value * x[2],
              I[3].value * x[0] + I[1].value * x[1] + I[4].value * x[2],
              I[5].value * x[0] + I[4].value * x[1] + I[2].value * x[2]};
    };
    const kane::LinearInSpeeds& w = der.bodies[b].w_NB_B;
    const Vec3 wv = value(w), alpha = rate(wv), Iw = times_I(wv), Ia = times_I(alpha);
    const Vec3 M{Ia[0] + wv[1] * Iw[2] - wv[2] * Iw[1], Ia[1] + wv[2] * Iw[0] - wv[0] * Iw[2],
                 Ia[2] + wv[0] * Iw[1] - wv[1] * Iw[0]};
    for (std::size_t r = 0; r < nu; ++r) {
      L[r] += dot(w.partial[r], M);
      for (std::size_t s = 0; s < nu; ++s) Q[s * nu + r] += dot(w.partial[r], times_I(w.partial[s]));
    }
  }
  compile::Outputs out;
  for (const auto& e : L) out.place(e);
  for (const auto& e : Q) out.place(e);
  std::vector<GiNaC::symbol> inputs = kane::tape_inputs(d);
  inputs.insert(inputs.end(), d.speeds.begin(), d.speeds.end());
  ref.tape = compile::TapeBuilder::from(inputs, &der.graph, out);
  ref.slots = ref.tape.make_slots();
  return ref;
}

// A nested spatial chain of two rigid bodies: body-321 angles, a hinge, a slider whose position in
// B depends on a coordinate and on time, full inertias, gravity and a spring. Every term of the
// recursion (w_P x w_rel, alpha x r, w x (w x r), Coriolis 2 w x R r', R r'') is nonzero.
const char* kSpatialChain = R"(kanedyn: 1
name: spatial two-body chain
parameters: {mA: 1.3, mB: 0.7, g: 9.81, k: 4.0}
coordinates: [a1, a2, a3, b, s]
frames:
  N: inertial
  A: {parent: N, rotation: {sequence: body-321, angles: [a1, a2, a3]}}
  B: {parent: A, rotation: {axis: [1, 0, 0], angle: b}}
points:
  O: {fixed_in: N}
  GA: {from: O, position: [0.2, 0.1, 0.3], frame: A}
  J: {from: GA, position: [0.5, 0, 0], frame: A}
  GB: {from: J, position: [0.1, 0.4, s + 0.2*sin(t)], frame: B}
bodies:
  A: {frame: A, mass_center: GA, mass: mA, inertia: [0.3, 0.4, 0.5, -0.05, 0.03, -0.02]}
  B: {frame: B, mass_center: GB, mass: mB, inertia: [0.2, 0.1, 0.25, 0.01, -0.02, 0.04]}
loads:
  gravity: [0, 0, -g]
  springs: [{between: [O, GB], stiffness: k, length: 0.5, damping: 0.1}]
)";

// The Chaplygin sled of examples/sled_knife_edge.yaml with its knife edge always engaged: speeds as
// motion variables (q' = W(q) u) and a nonholonomic constraint in the dynamics.
const char* kSled = R"(kanedyn: 1
name: Chaplygin sled
parameters: {m: 5.0, Izz: 0.8, a: 0.4}
coordinates: [x, y, theta]
speeds:
  u1: {velocity: G, frame: B, axis: [1, 0, 0]}
  u2: {velocity: G, frame: B, axis: [0, 1, 0]}
  u3: theta'
frames:
  N: inertial
  B: {parent: N, rotation: {axis: [0, 0, 1], angle: theta}}
points:
  O: {fixed_in: N}
  G: {from: O, position: [x, y, 0], frame: N}
  K: {from: G, position: [a, 0, 0], frame: B}
bodies:
  sled: {frame: B, mass_center: G, mass: m, inertia: [0.3, 0.5, Izz, 0, 0, 0]}
constraints:
  nonholonomic:
    - {name: knife, expr: "u2 + a*u3"}
  dependent: [u2]
)";

// A branched spatial tree of hinges (composite inertia): A turns about N's z axis, B (about A's x)
// and C (about A's y) branch off A, D is fixed in B at a constant angle, E turns in D about an
// oblique axis; full central inertias, a particle on C, pivots off the mass centers, gravity, a
// spring, a point moving in time (no partials), and a nonholonomic row when `constrained`.
std::string spatial_tree(bool constrained) {
  std::string y = R"(kanedyn: 1
name: spatial hinge tree
parameters: {mA: 1.3, mB: 0.7, mC: 0.9, mE: 0.4, mP: 0.25, g: 9.81}
coordinates: [a, b, c, e]
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: a}}
  B: {parent: A, rotation: {axis: [1, 0, 0], angle: b}}
  C: {parent: A, rotation: {axis: [0, 1, 0], angle: c}}
  D: {parent: B, rotation: {axis: [0, 1, 0], angle: 0.3}}
  E: {parent: D, rotation: {axis: [0.6, 0, 0.8], angle: e}}
points:
  O: {fixed_in: N}
  J1: {from: O, position: [0, 0, 0.5], frame: N}
  GA: {from: J1, position: [0.2, 0.1, 0], frame: A}
  JB: {from: J1, position: [0.5, 0, 0], frame: A}
  GB: {from: JB, position: [0.1, 0.3, 0.2], frame: B}
  JC: {from: J1, position: [0, -0.4, 0.1], frame: A}
  GC: {from: JC, position: [0.2, 0, 0.3], frame: C}
  PC: {from: GC, position: [0.1, 0.1, 0], frame: C}
  GE: {from: GB, position: [0, 0.2, 0.1], frame: E}
  M: {from: GE, position: [0.1*sin(t), 0, 0], frame: E}
particles:
  PC: {mass: mP}
bodies:
  A: {frame: A, mass_center: GA, mass: mA, inertia: [0.3, 0.4, 0.5, -0.05, 0.03, -0.02]}
  B: {frame: B, mass_center: GB, mass: mB, inertia: [0.2, 0.1, 0.25, 0.01, -0.02, 0.04]}
  C: {frame: C, mass_center: GC, mass: mC, inertia: [0.15, 0.2, 0.1, 0.02, 0.01, -0.03]}
  E: {frame: E, mass_center: GE, mass: mE, inertia: [0.05, 0.07, 0.06, 0, 0.01, 0]}
loads:
  gravity: [0, 0, -g]
  springs: [{between: [O, M], stiffness: 3.0, length: 0.4, damping: 0.2}]
)";
  if (constrained)
    y += "constraints:\n  nonholonomic:\n    - {name: roll, expr: \"u1 + 0.5*cos(b)*u3 - 0.2*u4\"}\n"
         "  dependent: [u1]\n";
  return y;
}

// A planar four-bar closed as a loop of two hinge branches (composite inertia with holonomic
// constraints): crank A and coupler B (relative to A) from O, rocker C from the ground pivot D;
// uniform bars as bodies; the coupler's tip meets the rocker's.
const char* kHingeFourbar = R"(kanedyn: 1
name: four-bar of hinges
parameters: {L1: 1.0, L2: 3.0, L3: 2.5, d: 2.0, m1: 1.0, m2: 2.0, m3: 1.5, g: 9.81}
coordinates: [q1, q2, q3]
frames:
  N: inertial
  A: {parent: N, rotation: {axis: [0, 0, 1], angle: q1}}
  B: {parent: A, rotation: {axis: [0, 0, 1], angle: q2}}
  C: {parent: N, rotation: {axis: [0, 0, 1], angle: q3}}
points:
  O: {fixed_in: N}
  D: {from: O, position: [d, 0, 0], frame: N}
  G1: {from: O, position: [L1/2, 0, 0], frame: A}
  P1: {from: O, position: [L1, 0, 0], frame: A}
  G2: {from: P1, position: [L2/2, 0, 0], frame: B}
  G3: {from: D, position: [L3/2, 0, 0], frame: C}
bodies:
  A: {frame: A, mass_center: G1, mass: m1, inertia: [0.01, m1*L1^2/12, m1*L1^2/12, 0, 0, 0]}
  B: {frame: B, mass_center: G2, mass: m2, inertia: [0.01, m2*L2^2/12, m2*L2^2/12, 0, 0, 0]}
  C: {frame: C, mass_center: G3, mass: m3, inertia: [0.01, m3*L3^2/12, m3*L3^2/12, 0, 0, 0]}
constraints:
  holonomic:
    - L1*cos(q1) + L2*cos(q1 + q2) - d - L3*cos(q3)
    - L1*sin(q1) + L2*sin(q1 + q2) - L3*sin(q3)
  dependent: [u2, u3]
loads:
  gravity: [0, -g, 0]
)";

// A hinge hung in a frame that turns in time: a hinge tree for Q, but its mass point has an
// explicit-time velocity, so the recursive inertia forces do not apply.
const char* kHingeInTurningFrame = R"(kanedyn: 1
name: pendulum in a turning frame
parameters: {m: 1.5, L: 0.8, g: 9.81}
coordinates: [q1, q2]
frames:
  N: inertial
  F0: {parent: N, rotation: {axis: [1, 0, 0], angle: 0.5*t}}
  F1: {parent: F0, rotation: {axis: [0, 0, 1], angle: q1}}
  F2: {parent: F1, rotation: {axis: [0, 0, 1], angle: q2}}
points:
  O: {fixed_in: N}
  P1: {from: O, position: [L, 0, 0], frame: F1}
  P2: {from: P1, position: [L, 0, 0], frame: F2}
particles:
  P1: {mass: m}
  P2: {mass: m}
loads:
  gravity: [0, -g, 0]
)";

struct Case {
  std::string name;
  std::function<CompiledModel()> load;
  bool hinge_tree;                // the composite-inertia recursion applies
  kane::MassMatrixMethod chosen;  // the assembly the compiler must choose (by estimated work)
  bool recursion = false;         // the recursive inertia forces apply
  dynamics::InertiaForces inertia = dynamics::InertiaForces::tape;                 // and the compiler's choice
  dynamics::Accelerations accelerations = dynamics::Accelerations::factorization;  // the compiler's choice
};

// Test names and failure messages show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

std::vector<Case> cases() {
  const CompileOptions eq{.tangents = false, .equations = true};
  const std::string ex = std::string(KANEDYN_SOURCE_DIR) + "/examples/";
  using M = kane::MassMatrixMethod;
  using I = dynamics::InertiaForces;
  using A = dynamics::Accelerations;
  return {
      {"chain6_relative",
       [=] { return loads(testing_support::chain_model(6, testing_support::ChainAngles::relative), "c.yaml", {}, eq); },
       true, M::point_sum, true, I::recursion},
      {"chain32_relative",
       [=] {
         return loads(testing_support::chain_model(32, testing_support::ChainAngles::relative), "c.yaml", {}, eq);
       },
       true, M::composite_inertia, true, I::recursion, A::articulated_body},
      {"falling_chain16_gravity", [=] { return loads(testing_support::falling_chain_model(16, ""), "f.yaml", {}, eq); },
       true, M::point_sum, true, I::recursion, A::articulated_body},
      {"falling_chain12_damped",
       [=] { return loads(testing_support::falling_chain_model(12, "", 0.05), "f.yaml", {}, eq); }, true, M::point_sum,
       true, I::recursion, A::articulated_body},
      {"hinge_in_turning_frame", [=] { return loads(kHingeInTurningFrame, "turning.yaml", {}, eq); }, true,
       M::point_sum, false, I::tape},
      {"chain4_absolute",
       [=] { return loads(testing_support::chain_model(4, testing_support::ChainAngles::absolute), "c.yaml", {}, eq); },
       false, M::point_sum},
      {"fourbar_closed_loop", [=] { return load(ex + "fourbar_gravity.yaml", {}, eq); }, false, M::point_sum},
      {"hinge_fourbar_closed_loop", [=] { return loads(kHingeFourbar, "hinge4.yaml", {}, eq); }, true, M::point_sum,
       true, I::recursion},
      {"quaternion_body", [=] { return load(ex + "spinning_body.yaml", {}, eq); }, false, M::point_sum},
      {"rigid_body_motion_variables", [=] { return load(ex + "rigid_body_ground.yaml", {}, eq); }, false, M::point_sum},
      {"sled_nonholonomic", [=] { return loads(kSled, "sled.yaml", {}, eq); }, false, M::point_sum},
      {"spatial_chain_slider", [=] { return loads(kSpatialChain, "spatial.yaml", {}, eq); }, false, M::point_sum},
      {"spatial_hinge_tree", [=] { return loads(spatial_tree(false), "tree.yaml", {}, eq); }, true, M::point_sum, true,
       I::recursion},
      {"spatial_hinge_tree_nonholonomic", [=] { return loads(spatial_tree(true), "tree.yaml", {}, eq); }, true,
       M::point_sum, true, I::recursion},
      {"double_pendulum_particles", [=] { return load(ex + "double_pendulum_wall.yaml", {}, eq); }, true, M::point_sum,
       true, I::tape},
  };
}

class Equivalence : public ::testing::TestWithParam<Case> {};

TEST_P(Equivalence, RecursiveAccelerationsMassMatrixAndRhsMatchTheWholeVelocityFormulation) {
  const CompiledModel m = GetParam().load();
  const dynamics::Equations& chosen = m.equations();
  const kane::System& s = m.system();
  EXPECT_EQ(!s.composite().order.empty(), GetParam().hinge_tree);
  EXPECT_EQ(s.mass_matrix_method(), GetParam().chosen);
  EXPECT_EQ(chosen.inertia_forces(), GetParam().inertia);
  EXPECT_EQ(chosen.accelerations(), GetParam().accelerations);
  // Q, L and F are the factorization's (the articulated-body pass forms none of them): read them
  // from the same formulation of L with Q factored, and check the chosen u' against both.
  const model::SimulateSpec spec = m.description().simulate ? *m.description().simulate : model::SimulateSpec{};
  const dynamics::CompiledEquations factored = dynamics::compile_equations(
      s, m.symbolic().derivation, spec, {chosen.inertia_forces(), dynamics::Accelerations::factorization});
  const dynamics::Equations& eq = factored.equations;
  kane::KinematicsWorkspace by_composites(s);
  Reference ref = reference(m.description());
  const auto nq = static_cast<Eigen::Index>(s.nq()), nu = static_cast<Eigen::Index>(s.nu());
  dynamics::DynamicsWorkspace ws(eq), wc(chosen);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd y(nq + nu), yd(nq + nu), yc(nq + nu);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = uni(rng);
    const double t = uni(rng);
    dynamics::evaluate_rhs(eq, ws, t, y.data(), yd.data());
    dynamics::evaluate_rhs(chosen, wc, t, y.data(), yc.data());

    Eigen::VectorXd in(ws.inputs.size()), out(static_cast<Eigen::Index>(ref.tape.num_outputs()));
    in = ws.inputs;  // q, t, parameters, u: the same input order as the reference tape
    ref.tape.evaluate({in.data(), static_cast<std::size_t>(in.size())}, ref.slots,
                      {out.data(), static_cast<std::size_t>(out.size())});
    const Eigen::VectorXd L_ref = out.head(nu);
    const Eigen::MatrixXd Q_ref = Eigen::Map<const Eigen::MatrixXd>(out.data() + nu, nu, nu);
    const Eigen::VectorXd L = ws.L;
    // Both are the same derivative computed along different routes (different rounding): 1e-11
    // relative to the size of the terms, far below any formulation error (O(1) relative).
    const double scale_L = 1 + L_ref.cwiseAbs().maxCoeff();
    EXPECT_LT((L - L_ref).cwiseAbs().maxCoeff(), 1e-11 * scale_L) << "L, trial " << trial;
    const double scale_Q = 1 + Q_ref.cwiseAbs().maxCoeff();
    EXPECT_LT((ws.kin.Q - Q_ref).cwiseAbs().maxCoeff(), 1e-12 * scale_Q) << "Q, trial " << trial;
    if (GetParam().hinge_tree) {  // the recursion, whichever method the System chose
      kane::State st = kane::make_state(s);
      st.q = y.head(nq);
      st.t = t;
      kane::evaluate_kinematics(s, by_composites, st);
      kane::assemble_mass_matrix_by_composites(s, by_composites);
      EXPECT_LT((by_composites.Q - Q_ref).cwiseAbs().maxCoeff(), 1e-12 * scale_Q) << "composite Q, trial " << trial;
    }

    // u' solves Q u' = F - L + C^T mu with C u' = -g: the residual lies in the row space of C.
    const Eigen::VectorXd F = ws.F;
    const Eigen::Index mc = static_cast<Eigen::Index>(s.num_constraints());
    auto check = [&](const Eigen::VectorXd& udot, const char* which) {
      Eigen::VectorXd residual = Q_ref * udot - F + L_ref;
      if (mc > 0) {
        const Eigen::MatrixXd C = kane::C(s, ws.kin);
        const Eigen::VectorXd g = ws.out.segment(static_cast<Eigen::Index>(eq.g_offset()), mc);
        EXPECT_LT((C * udot + g).cwiseAbs().maxCoeff(), 1e-10 * (1 + g.cwiseAbs().maxCoeff())) << which << ": C u' + g";
        const Eigen::VectorXd mu = C.transpose().colPivHouseholderQr().solve(residual);
        residual -= C.transpose() * mu;
      }
      // The LU of T or the articulated-body pass (condition well under 1e4 on these states) loses
      // a few digits: 1e-9 relative.
      const double scale = 1 + F.cwiseAbs().maxCoeff() + L_ref.cwiseAbs().maxCoeff();
      EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * scale) << which << ": equations of motion, trial " << trial;
    };
    check(yd.tail(nu), "factorization");
    check(yc.tail(nu), "the compiler's choice");
    EXPECT_EQ(yc.head(nq), yd.head(nq)) << "q' of the same kinematics";
  }
}

// The articulated-body pass against the factorization of Q with the same L (both by the recursion,
// from one derivation) on random states, and on a state whose mass vanishes, where both must give
// the same diagnosis. Where the pass does not apply, asking for it is an error.
TEST_P(Equivalence, ArticulatedBodyAccelerationsMatchTheFactorization) {
  const CompiledModel m = GetParam().load();
  const kane::System& s = m.system();
  const model::SimulateSpec spec = m.description().simulate ? *m.description().simulate : model::SimulateSpec{};
  const kane::Derivation& der = m.symbolic().derivation;
  using A = dynamics::Accelerations;
  if (!GetParam().recursion || s.num_constraints() > 0) {
    try {
      dynamics::compile_equations(s, der, spec, {dynamics::InertiaForces::recursion, A::articulated_body});
      ADD_FAILURE() << "the articulated-body pass compiled where it does not apply";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("need the recursive inertia forces and a model with no constraint") != std::string::npos ||
                  what.find("tree of hinges none of whose mass moves in explicit time") != std::string::npos)
          << what;
    }
    return;
  }
  const dynamics::CompiledEquations factored =
      dynamics::compile_equations(s, der, spec, {dynamics::InertiaForces::recursion, A::factorization});
  const dynamics::CompiledEquations articulated =
      dynamics::compile_equations(s, der, spec, {dynamics::InertiaForces::recursion, A::articulated_body});
  ASSERT_EQ(articulated.equations.accelerations(), A::articulated_body);
  dynamics::DynamicsWorkspace wf(factored.equations), wa(articulated.equations);
  const auto nq = static_cast<Eigen::Index>(s.nq()), nu = static_cast<Eigen::Index>(s.nu());
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> uni(-1.5, 1.5);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd y(nq + nu), yf(nq + nu), ya(nq + nu);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = uni(rng);
    const double t = uni(rng);
    dynamics::evaluate_rhs(factored.equations, wf, t, y.data(), yf.data());
    dynamics::evaluate_rhs(articulated.equations, wa, t, y.data(), ya.data());
    // Two solutions of Q u' = F - L, by a factorization of Q and by the tree's recursion, each
    // backward stable: their difference is round-off amplified by Q's condition (under 1e4 on
    // these states), 1e-8 relative; a missing coupling term is O(1).
    const double scale = 1 + yf.tail(nu).cwiseAbs().maxCoeff();
    EXPECT_LT((ya - yf).cwiseAbs().maxCoeff(), 1e-8 * scale) << "u', trial " << trial;
    EXPECT_GT(yf.tail(nu).cwiseAbs().maxCoeff(), 1e-3) << "the state accelerates";
  }
  // Every parameter zero: the chains lose all mass (Q = 0), and the pass must report what the
  // factorization reports; the spatial tree keeps its bodies' literal inertias and stays regular.
  auto diagnosis = [&](const dynamics::Equations& eq, dynamics::DynamicsWorkspace& ws) {
    ws.state.parameters.setZero();
    Eigen::VectorXd y = Eigen::VectorXd::Constant(nq + nu, 0.2), yd(nq + nu);
    try {
      dynamics::evaluate_rhs(eq, ws, 0.0, y.data(), yd.data());
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string by_factorization = diagnosis(factored.equations, wf);
  if (s.bodies().empty()) {
    EXPECT_NE(by_factorization.find("the mass matrix is singular"), std::string::npos) << by_factorization;
  }
  EXPECT_EQ(diagnosis(articulated.equations, wa), by_factorization);
}

// Composite inertia against the point sum in the same System, on random configurations: the two
// assemblies share the kinematic tape, so they must agree to round-off.
TEST_P(Equivalence, MassMatrixAssembliesAgree) {
  if (!GetParam().hinge_tree) GTEST_SKIP() << "not a hinge tree: Q by points only";
  const CompiledModel m = GetParam().load();
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s), by_points(s);
  kane::State st = kane::make_state(s);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  for (int trial = 0; trial < 5; ++trial) {
    for (Eigen::Index i = 0; i < st.q.size(); ++i) st.q[i] = uni(rng);
    st.t = uni(rng);
    kane::evaluate_kinematics(s, ws, st);
    kane::assemble_mass_matrix_by_composites(s, ws);
    kane::evaluate_kinematics(s, by_points, st);
    kane::assemble_mass_matrix_by_points(s, by_points);
    const double scale = 1 + by_points.Q.cwiseAbs().maxCoeff();
    EXPECT_LT((ws.Q - by_points.Q).cwiseAbs().maxCoeff(), 1e-13 * scale) << "trial " << trial;
  }
}

// The recursive inertia forces against the tape's (the formulation they replace, compiled from the
// same derivation) on random states: F (gravity's part by the recursion, the other loads by the
// tape), L and u', whichever the compiler chose. Where the recursion does not apply, asking for it
// is an error.
TEST_P(Equivalence, RecursiveInertiaForcesMatchTheTapeOnes) {
  const CompiledModel m = GetParam().load();
  const kane::System& s = m.system();
  const model::SimulateSpec spec = m.description().simulate ? *m.description().simulate : model::SimulateSpec{};
  const kane::Derivation& der = m.symbolic().derivation;
  if (!GetParam().recursion) {
    try {
      dynamics::compile_equations(s, der, spec, {dynamics::InertiaForces::recursion, std::nullopt});
      ADD_FAILURE() << "the recursion compiled where it does not apply";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("tree of hinges none of whose mass moves in explicit time"),
                std::string::npos)
          << e.what();
    }
    return;
  }
  // Q factored in both, so that the workspaces hold F and L.
  const dynamics::CompiledEquations by_tape =
      dynamics::compile_equations(s, der, spec, {dynamics::InertiaForces::tape, std::nullopt});
  const dynamics::CompiledEquations by_recursion = dynamics::compile_equations(
      s, der, spec, {dynamics::InertiaForces::recursion, dynamics::Accelerations::factorization});
  ASSERT_EQ(by_recursion.equations.inertia_forces(), dynamics::InertiaForces::recursion);
  // The recursion's tape leaves out L and gravity: smaller whenever there is mass to move.
  EXPECT_LT(by_recursion.equations.tape().num_instructions(), by_tape.equations.tape().num_instructions());
  dynamics::DynamicsWorkspace wt(by_tape.equations), wr(by_recursion.equations);
  const auto nq = static_cast<Eigen::Index>(s.nq()), nu = static_cast<Eigen::Index>(s.nu());
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> uni(-1.5, 1.5);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd y(nq + nu), yt(nq + nu), yr(nq + nu);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = uni(rng);
    const double t = uni(rng);
    dynamics::evaluate_rhs(by_tape.equations, wt, t, y.data(), yt.data());
    dynamics::evaluate_rhs(by_recursion.equations, wr, t, y.data(), yr.data());
    // The same sums along different routes (moments about N's origin against dot products with
    // the partials): round-off of the terms' size, 1e-11 relative; a missing term is O(1).
    const double scale = 1 + wt.F.cwiseAbs().maxCoeff() + wt.L.cwiseAbs().maxCoeff();
    EXPECT_LT((wr.L - wt.L).cwiseAbs().maxCoeff(), 1e-11 * scale) << "L, trial " << trial;
    EXPECT_LT((wr.F - wt.F).cwiseAbs().maxCoeff(), 1e-11 * scale) << "F, trial " << trial;
    EXPECT_GT(wt.L.cwiseAbs().maxCoeff(), 1e-3) << "the state exercises L";
    // u' through the same factorization of Q or T: the forces' round-off amplified by its
    // condition (under 1e4 on these states), 1e-8 relative.
    const double scale_u = 1 + yt.tail(nu).cwiseAbs().maxCoeff();
    EXPECT_LT((yr - yt).cwiseAbs().maxCoeff(), 1e-8 * scale_u) << "u', trial " << trial;
  }
}

// The impulse solve's momentum balance with the independent Q: Q_ref (u2 - u1) - I_applied -
// G lambda lies in the row space of the constraints after the instant (their impulses).
TEST_P(Equivalence, ImpulseSolveBalancesMomentumWithTheIndependentMassMatrix) {
  const CompiledModel m = GetParam().load();
  if (!m.has_impulse()) GTEST_SKIP() << "no impulse: section";
  const kane::System& s = m.system();
  const kane::State st = file_state(m);
  impulse::ImpulseWorkspace ws(s, m.impulse());
  const impulse::Result r = impulse::solve(s, ws, st, m.impulse());
  Reference ref = reference(m.description());
  const auto nu = static_cast<Eigen::Index>(s.nu());
  Eigen::VectorXd in(ws.kin.inputs.size() + nu), out(static_cast<Eigen::Index>(ref.tape.num_outputs()));
  in << ws.kin.inputs, st.u;
  ref.tape.evaluate({in.data(), static_cast<std::size_t>(in.size())}, ref.slots,
                    {out.data(), static_cast<std::size_t>(out.size())});
  const Eigen::MatrixXd Q_ref = Eigen::Map<const Eigen::MatrixXd>(out.data() + nu, nu, nu);
  Eigen::VectorXd residual = Q_ref * (r.u_after - r.u_before) - ws.I_applied - ws.G * r.impulses;
  if (ws.C_all.rows() > 0) {
    const Eigen::VectorXd mu = ws.C_all.transpose().colPivHouseholderQr().solve(residual);
    residual -= ws.C_all.transpose() * mu;
  }
  // One LU solve of a well-conditioned T: 1e-10 relative to the momenta involved.
  const double scale = 1 + (Q_ref * r.u_before).cwiseAbs().maxCoeff() + r.impulses.cwiseAbs().sum();
  EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-10 * scale);
  EXPECT_GT(r.impulses.cwiseAbs().sum(), 0.0);  // the impact did act
  // The kinetic energies (u^T Q u / 2 where the velocities are linear in u) against the sum over
  // the partial velocities and u^T Q_ref u / 2: one quadratic form, round-off only.
  for (const Eigen::VectorXd* u : {&r.u_before, &r.u_after}) {
    const double by_partials = kane::kinetic_energy(s, ws.kin, *u);
    const double e = *u == r.u_before ? r.kinetic_energy_before : r.kinetic_energy_after;
    EXPECT_NEAR(e, by_partials, 1e-12 * (1 + std::abs(by_partials)));
    if (s.quadratic_kinetic_energy()) {
      EXPECT_NEAR(e, 0.5 * u->dot(Q_ref * *u), 1e-12 * (1 + std::abs(by_partials)));
    }
  }
}

// The kinematics a workspace evaluates (the tapes' constant outputs written once, when it is made,
// then only the varying ones) against a full evaluation of the same tapes, after evaluations at
// other states; and the kinetic energy from Q (u^T Q u / 2 where the System finds no velocity
// remainder) against the sum over the mass fields, on random states.
TEST_P(Equivalence, VaryingOutputsAndKineticEnergyFromQMatchTheFullEvaluation) {
  const CompiledModel m = GetParam().load();
  const kane::System& s = m.system();
  kane::KinematicsWorkspace ws(s);
  kane::State st = kane::make_state(s);
  std::vector<double> kin_slots = s.kinematic_tape().make_slots(), hol_slots = s.holonomic_tape().make_slots();
  Eigen::VectorXd kin(ws.kin.size()), hol(ws.hol.size());
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> uni(-2.0, 2.0);
  // Two models move with time (a velocity remainder): the spatial chain's slider, and the hinge tree
  // in a frame that turns with time.
  const bool quadratic = GetParam().name != "spatial_chain_slider" && GetParam().name != "hinge_in_turning_frame";
  EXPECT_EQ(s.quadratic_kinetic_energy(), quadratic);
  if (GetParam().name == "fourbar_closed_loop") {  // mostly structural zeros: the skip has work to do
    EXPECT_LT(2 * s.kinematic_tape().num_varying_outputs(), s.kinematic_tape().num_outputs());
  }
  for (int trial = 0; trial < 5; ++trial) {
    for (Eigen::Index i = 0; i < st.q.size(); ++i) st.q[i] = uni(rng);
    for (Eigen::Index i = 0; i < st.u.size(); ++i) st.u[i] = uni(rng);
    st.t = uni(rng);
    kane::evaluate_kinematics(s, ws, st);
    kane::holonomic_residual(s, ws, st);
    const std::span<const double> in{ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())};
    s.kinematic_tape().evaluate(in, kin_slots, {kin.data(), static_cast<std::size_t>(kin.size())});
    s.holonomic_tape().evaluate(in, hol_slots, {hol.data(), static_cast<std::size_t>(hol.size())});
    // The same instructions on the same inputs: equal bit for bit (NaN where a square root of a
    // negative is taken at a random state, in both).
    for (Eigen::Index i = 0; i < kin.size(); ++i)
      EXPECT_TRUE(ws.kin[i] == kin[i] || (std::isnan(ws.kin[i]) && std::isnan(kin[i]))) << "kin " << i;
    for (Eigen::Index i = 0; i < hol.size(); ++i)
      EXPECT_TRUE(ws.hol[i] == hol[i] || (std::isnan(ws.hol[i]) && std::isnan(hol[i]))) << "hol " << i;

    if (!ws.kin.allFinite()) continue;
    kane::assemble_mass_matrix(s, ws);
    const double T = kane::kinetic_energy(s, ws, st.u), half_uQu = 0.5 * st.u.dot(ws.Q * st.u);
    // The same products summed in another order: 1e-13 relative.
    EXPECT_NEAR(kane::kinetic_energy_with_mass_matrix(s, ws, st.u), T, 1e-13 * (1 + T)) << "trial " << trial;
    if (quadratic) EXPECT_NEAR(half_uQu, T, 1e-13 * (1 + T)) << "trial " << trial;
    else EXPECT_GT(std::abs(half_uQu - T), 1e-6) << "the remainder must count, trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Equivalence, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
}  // namespace kanedyn
