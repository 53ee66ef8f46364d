// The compiled equations of motion against an independent formulation, on random states: the
// inertia remainder L of the recursive accelerations against L_r = sum m v_r . d/dt(v) +
// w_r . (I d/dt(w) + w x I w) with every velocity differentiated as a whole (the formulation the
// recursion replaced), the mass matrix Q against sum m v_r . v_s + w_r . I w_s from a fresh
// derivation, and the right-hand side u' against Q u' = F - L + C^T mu, C u' = -g.
#include "../support/chain_model.hpp"
#include "kanedyn/kanedyn.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/kane/compile_system.hpp"
#include "kanedyn/kane/derivation.hpp"

#include <gtest/gtest.h>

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

struct Case {
  std::string name;
  std::function<CompiledModel()> load;
};

std::vector<Case> cases() {
  const CompileOptions eq{.tangents = false, .equations = true};
  const std::string ex = std::string(KANEDYN_SOURCE_DIR) + "/examples/";
  return {
      {"chain6_relative",
       [=] {
         return loads(testing_support::chain_model(6, testing_support::ChainAngles::relative), "c.yaml", {}, eq);
       }},
      {"chain4_absolute",
       [=] {
         return loads(testing_support::chain_model(4, testing_support::ChainAngles::absolute), "c.yaml", {}, eq);
       }},
      {"fourbar_closed_loop", [=] { return load(ex + "fourbar_gravity.yaml", {}, eq); }},
      {"quaternion_body", [=] { return load(ex + "spinning_body.yaml", {}, eq); }},
      {"rigid_body_motion_variables", [=] { return load(ex + "rigid_body_ground.yaml", {}, eq); }},
      {"sled_nonholonomic", [=] { return loads(kSled, "sled.yaml", {}, eq); }},
      {"spatial_chain_slider", [=] { return loads(kSpatialChain, "spatial.yaml", {}, eq); }},
  };
}

class Equivalence : public ::testing::TestWithParam<Case> {};

TEST_P(Equivalence, RecursiveAccelerationsMassMatrixAndRhsMatchTheWholeVelocityFormulation) {
  const CompiledModel m = GetParam().load();
  const dynamics::Equations& eq = m.equations();
  const kane::System& s = m.system();
  Reference ref = reference(m.description());
  const auto nq = static_cast<Eigen::Index>(s.nq()), nu = static_cast<Eigen::Index>(s.nu());
  dynamics::DynamicsWorkspace ws(eq);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd y(nq + nu), yd(nq + nu);
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] = uni(rng);
    const double t = uni(rng);
    dynamics::evaluate_rhs(eq, ws, t, y.data(), yd.data());

    Eigen::VectorXd in(ws.inputs.size()), out(static_cast<Eigen::Index>(ref.tape.num_outputs()));
    in = ws.inputs;  // q, t, parameters, u: the same input order as the reference tape
    ref.tape.evaluate({in.data(), static_cast<std::size_t>(in.size())}, ref.slots,
                      {out.data(), static_cast<std::size_t>(out.size())});
    const Eigen::VectorXd L_ref = out.head(nu);
    const Eigen::MatrixXd Q_ref = Eigen::Map<const Eigen::MatrixXd>(out.data() + nu, nu, nu);
    const Eigen::VectorXd L = ws.out.segment(static_cast<Eigen::Index>(eq.L_offset()), nu);
    // Both are the same derivative computed along different routes (different rounding): 1e-11
    // relative to the size of the terms, far below any formulation error (O(1) relative).
    const double scale_L = 1 + L_ref.cwiseAbs().maxCoeff();
    EXPECT_LT((L - L_ref).cwiseAbs().maxCoeff(), 1e-11 * scale_L) << "L, trial " << trial;
    const double scale_Q = 1 + Q_ref.cwiseAbs().maxCoeff();
    EXPECT_LT((ws.kin.Q - Q_ref).cwiseAbs().maxCoeff(), 1e-12 * scale_Q) << "Q, trial " << trial;

    // u' solves Q u' = F - L + C^T mu with C u' = -g: the residual lies in the row space of C.
    const Eigen::VectorXd udot = yd.tail(nu);
    const Eigen::VectorXd F = ws.out.segment(static_cast<Eigen::Index>(eq.F_offset()), nu);
    Eigen::VectorXd residual = Q_ref * udot - F + L_ref;
    const Eigen::Index mc = static_cast<Eigen::Index>(s.num_constraints());
    if (mc > 0) {
      const Eigen::MatrixXd C = kane::C(s, ws.kin);
      const Eigen::VectorXd g = ws.out.segment(static_cast<Eigen::Index>(eq.g_offset()), mc);
      EXPECT_LT((C * udot + g).cwiseAbs().maxCoeff(), 1e-10 * (1 + g.cwiseAbs().maxCoeff())) << "C u' + g";
      const Eigen::VectorXd mu = C.transpose().colPivHouseholderQr().solve(residual);
      residual -= C.transpose() * mu;
    }
    // The LU of T (condition well under 1e4 on these states) loses a few digits: 1e-9 relative.
    const double scale = 1 + F.cwiseAbs().maxCoeff() + L_ref.cwiseAbs().maxCoeff();
    EXPECT_LT(residual.cwiseAbs().maxCoeff(), 1e-9 * scale) << "equations of motion, trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Equivalence, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
}  // namespace kanedyn
