// Sensitivity benchmarks on the four-bar of the Note: one impulse solve, the full Jacobian (all 13
// variables) and a single column in the same run, so their ratio is measured on equal terms; a
// sweep point (Newton from the previous point, then the solve) on one core; and whole sweeps of
// 200 points on one and two threads.
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/sensitivity/move.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <benchmark/benchmark.h>

namespace {

using namespace kanedyn;

const DesignStudy& fourbar() {
  static const DesignStudy s = design_study(std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml");
  return s;
}

void BM_FourBarSolve(benchmark::State& bs) {
  const auto& s = fourbar();
  impulse::ImpulseWorkspace ws(s.system, s.problem);
  impulse::Result r;
  for (auto _ : bs) {
    impulse::solve(s.system, ws, s.state, s.problem, r);
    benchmark::DoNotOptimize(r.u_after.data());
  }
}
BENCHMARK(BM_FourBarSolve);

void BM_FourBarJacobiansAll(benchmark::State& bs) {
  const auto& s = fourbar();
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, s.variables.size());
  sensitivity::Jacobians J;
  for (auto _ : bs) {
    sensitivity::jacobians(s.system, ws, s.state, s.problem, s.tangents, s.variables, J);
    benchmark::DoNotOptimize(J.d_speeds_after.data());
  }
  bs.counters["variables"] = static_cast<double>(s.variables.size());
}
BENCHMARK(BM_FourBarJacobiansAll);

void BM_FourBarJacobianQ1(benchmark::State& bs) {
  const auto& s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "bench");
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, 1);
  sensitivity::Jacobians J;
  for (auto _ : bs) {
    sensitivity::jacobians(s.system, ws, s.state, s.problem, s.tangents, {&q1, 1}, J);
    benchmark::DoNotOptimize(J.d_speeds_after.data());
  }
}
BENCHMARK(BM_FourBarJacobianQ1);

// One sweep point: q1 steps by 0.006 (a 200-point grid on [0, 1.2]), back and forth.
void BM_SweepPoint(benchmark::State& bs) {
  const auto& s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "bench");
  sensitivity::SensitivityWorkspace ws(s.system, s.problem, s.tangents, 1);
  kane::State st = s.state;
  impulse::Result r;
  int i = 0, dir = 1;
  for (auto _ : bs) {
    const double x = 0.006 * i;
    sensitivity::move_state(s.system, ws, st, s.tangents, {&q1, 1}, {&x, 1});
    impulse::solve(s.system, ws.impulse, st, s.problem, r);
    benchmark::DoNotOptimize(r.u_after.data());
    if (i + dir < 0 || i + dir > 199) dir = -dir;
    i += dir;
  }
  bs.SetItemsProcessed(bs.iterations());
}
BENCHMARK(BM_SweepPoint);

// The whole sweep of `kanedyn sweep --vary q1=0:1.2:200`, threads as the argument.
void BM_Sweep200(benchmark::State& bs) {
  const auto& s = fourbar();
  const auto& q1 = sensitivity::state_variable(s.system, s.tangents, s.variables, "q1", "bench");
  const sensitivity::Range range{"q1", 0.0, 1.2, 200};
  for (auto _ : bs) {
    auto r = sensitivity::sweep(s.system, s.problem, s.tangents, s.state, q1, range,
                                static_cast<std::size_t>(bs.range(0)), false);
    benchmark::DoNotOptimize(r.u_after.data());
  }
  bs.SetItemsProcessed(bs.iterations() * 200);
}
BENCHMARK(BM_Sweep200)->Arg(1)->Arg(2)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
