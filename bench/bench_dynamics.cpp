// Continuous dynamics: right-hand side of the nonminimal equations (kinematic tape, mass matrix,
// force tape, LU of [A1; A2 Q]) and a 10 s simulation, for an N-link planar chain under gravity
// (relative joint angles, point masses) and for the four-bar under gravity. Baseline in the same
// run: the kinematic tape plus mass-matrix assembly alone, the part the impulse solver also pays.
#include "../tests/support/falling_chain.hpp"
#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/compile_equations.hpp"
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/mass_matrix.hpp"
#include "kanedyn/kanedyn.hpp"

#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <sstream>

namespace {

using namespace kanedyn;

// The falling chain of tests/support/falling_chain.hpp with BDF, the baseline integrator.
std::string chain_yaml(int n) {
  return testing_support::falling_chain_model(n, "{method: bdf, rtol: 1e-8, atol: 1e-10}");
}

struct Model {
  CompiledModel compiled;
  const dynamics::Equations* eq;
  kane::State start;
};

Model& model(const std::string& key) {
  static std::map<std::string, Model> cache;
  auto it = cache.find(key);
  if (it != cache.end()) return it->second;
  const model::Description d = key == "fourbar"
                                   ? io::load_model(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar_gravity.yaml")
                                   : io::load_model_from_string(chain_yaml(std::stoi(key)), "chain.yaml");
  Model m{compile_model(d), nullptr, {}};
  m.eq = &m.compiled.equations();
  dynamics::DynamicsWorkspace ws(*m.eq);
  m.start = dynamics::initial_state(*m.eq, ws);
  return cache.emplace(key, std::move(m)).first->second;
}

void rhs(benchmark::State& bs, const std::string& key) {
  Model& m = model(key);
  dynamics::DynamicsWorkspace ws(*m.eq);
  ws.state.parameters = m.start.parameters;
  Eigen::VectorXd y(m.eq->state_size()), yd(m.eq->state_size());
  y << m.start.q, m.start.u;
  y.tail(m.eq->nu()).setConstant(0.3);
  for (auto _ : bs) {
    dynamics::evaluate_rhs(*m.eq, ws, 0.0, y.data(), yd.data());
    benchmark::DoNotOptimize(yd.data());
  }
  // Size of the compiled equations: the load-independent measure of the derivation's scaling.
  bs.counters["tape_ops"] = static_cast<double>(m.eq->tape().num_instructions());
}

// The same right-hand side by the given formulation whatever the compiler's choice: L by the tape
// (the formulation before the hinge-tree recursion, BM_ChainRhs's baseline in the same run), L by
// the recursion with Q factored, or the articulated-body pass (for the choices' calibration at
// small N, compile_equations.cpp).
void rhs_by(benchmark::State& bs, const std::string& key, const dynamics::Formulation& formulation) {
  Model& m = model(key);
  const dynamics::CompiledEquations ce = dynamics::compile_equations(
      m.compiled.system(), m.compiled.symbolic().derivation, *m.compiled.description().simulate, formulation);
  dynamics::DynamicsWorkspace ws(ce.equations);
  ws.state.parameters = m.start.parameters;
  Eigen::VectorXd y(m.eq->state_size()), yd(m.eq->state_size());
  y << m.start.q, m.start.u;
  y.tail(m.eq->nu()).setConstant(0.3);
  for (auto _ : bs) {
    dynamics::evaluate_rhs(ce.equations, ws, 0.0, y.data(), yd.data());
    benchmark::DoNotOptimize(yd.data());
  }
  bs.counters["tape_ops"] = static_cast<double>(ce.equations.tape().num_instructions());
}

void baseline(benchmark::State& bs, const std::string& key) {
  Model& m = model(key);
  kane::KinematicsWorkspace ws(m.compiled.system());
  for (auto _ : bs) {
    kane::evaluate_kinematics(m.compiled.system(), ws, m.start);
    kane::assemble_mass_matrix(m.compiled.system(), ws);
    benchmark::DoNotOptimize(ws.Q.data());
  }
}

// The mass matrix alone (kinematics evaluated once): the System's method (composite inertia for the
// chain) against the point sum over every point's partial velocities, in the same run.
void mass_matrix(benchmark::State& bs, const std::string& key, bool by_points) {
  Model& m = model(key);
  const kane::System& s = m.compiled.system();
  kane::KinematicsWorkspace ws(s);
  kane::evaluate_kinematics(s, ws, m.start);
  for (auto _ : bs) {
    if (by_points) kane::assemble_mass_matrix_by_points(s, ws);
    else kane::assemble_mass_matrix_by_composites(s, ws);
    benchmark::DoNotOptimize(ws.Q.data());
  }
  bs.SetLabel(by_points ? "point sum" : "composite inertia");
}

void simulate10(benchmark::State& bs, const std::string& key) {
  Model& m = model(key);
  long steps = 0;
  for (auto _ : bs) {
    const dynamics::Result r = dynamics::simulate(*m.eq, m.start);
    steps = r.steps;
    benchmark::DoNotOptimize(r.final.q.data());
  }
  bs.counters["steps"] = static_cast<double>(steps);
}

void BM_FourbarRhs(benchmark::State& s) { rhs(s, "fourbar"); }
void BM_FourbarBaseline(benchmark::State& s) { baseline(s, "fourbar"); }
void BM_FourbarSimulate10s(benchmark::State& s) { simulate10(s, "fourbar"); }
void BM_ChainRhs(benchmark::State& s) { rhs(s, std::to_string(s.range(0))); }
void BM_ChainRhsTape(benchmark::State& s) {
  rhs_by(s, std::to_string(s.range(0)), {dynamics::InertiaForces::tape, std::nullopt});
}
void BM_ChainRhsRecursion(benchmark::State& s) {
  rhs_by(s, std::to_string(s.range(0)), {dynamics::InertiaForces::recursion, dynamics::Accelerations::factorization});
}
void BM_ChainRhsArticulated(benchmark::State& s) {
  rhs_by(s, std::to_string(s.range(0)),
         {dynamics::InertiaForces::recursion, dynamics::Accelerations::articulated_body});
}
void BM_ChainBaseline(benchmark::State& s) { baseline(s, std::to_string(s.range(0))); }
void BM_ChainSimulate10s(benchmark::State& s) { simulate10(s, std::to_string(s.range(0))); }
void BM_ChainMassMatrix(benchmark::State& s) { mass_matrix(s, std::to_string(s.range(0)), false); }
void BM_ChainMassMatrixByPoints(benchmark::State& s) { mass_matrix(s, std::to_string(s.range(0)), true); }

// The chain's 10 s run by each integrator at rtol 1e-8, atol 1e-10 (the model of chain_yaml through
// tests/support/falling_chain.hpp; BM_ChainSimulate10s is the BDF baseline of the same run):
// range(0) = N, range(1) = method (0 erk, 1 adams, 2 the default choice).
void BM_ChainSimulate10sMethod(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  static const char* names[] = {"erk", "adams", ""};
  const std::string method = names[bs.range(1)];
  const CompiledModel cm = compile_model(io::load_model_from_string(
      testing_support::falling_chain_model(
          n, (method.empty() ? "{" : "{method: " + method + ", ") + "rtol: 1e-8, atol: 1e-10}"),
      "chain.yaml"));
  dynamics::DynamicsWorkspace ws(cm.equations());
  const kane::State start = dynamics::initial_state(cm.equations(), ws);
  dynamics::Result r;
  for (auto _ : bs) {
    r = dynamics::simulate(cm.equations(), start);
    benchmark::DoNotOptimize(r.final.q.data());
  }
  bs.counters["steps"] = static_cast<double>(r.steps);
  static const char* used[] = {"bdf", "adams", "rk4", "erk"};  // in the order of integrate::Method
  bs.SetLabel(method.empty() ? std::string("default: ") + used[static_cast<int>(r.method)] : method);
}

// The default method's 10 s run with u' by factoring Q (L by the recursion), whatever the compiler
// chose: BM_ChainSimulate10sMethod/N/2's baseline in the same run (the articulated-body pass
// from N = 7 on).
void BM_ChainSimulate10sFactorization(benchmark::State& bs) {
  const CompiledModel cm = compile_model(io::load_model_from_string(
      testing_support::falling_chain_model(static_cast<int>(bs.range(0)), "{rtol: 1e-8, atol: 1e-10}"), "chain.yaml"));
  const dynamics::CompiledEquations ce =
      dynamics::compile_equations(cm.system(), cm.symbolic().derivation, *cm.description().simulate,
                                  {dynamics::InertiaForces::recursion, dynamics::Accelerations::factorization});
  dynamics::DynamicsWorkspace ws(ce.equations);
  const kane::State start = dynamics::initial_state(ce.equations, ws);
  dynamics::Result r;
  for (auto _ : bs) {
    r = dynamics::simulate(ce.equations, start);
    benchmark::DoNotOptimize(r.final.q.data());
  }
  bs.counters["steps"] = static_cast<double>(r.steps);
}

BENCHMARK(BM_FourbarBaseline);
BENCHMARK(BM_FourbarRhs);
BENCHMARK(BM_FourbarSimulate10s)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChainBaseline)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainRhs)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainRhsTape)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainRhsRecursion)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainRhsArticulated)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainMassMatrixByPoints)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainMassMatrix)->RangeMultiplier(2)->Range(2, 64);
BENCHMARK(BM_ChainSimulate10s)->RangeMultiplier(2)->Range(2, 32)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChainSimulate10sMethod)->ArgsProduct({{2, 4, 8, 16, 32}, {0, 1, 2}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ChainSimulate10sFactorization)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
