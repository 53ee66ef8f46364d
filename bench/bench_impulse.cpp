// Impulse solve speed: the four-bar of Bajodah, Hodges & Chen (2004) and an N-link chain.
// Baselines in the same run: the four-bar's closed form (Eq. 46, 48, 61, 72 coded by hand) and a
// dense LU of an N x N matrix (the floor of any method that factors the chain's mass matrix).
#include "../tests/support/chain_model.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kanedyn.hpp"

#include "fourbar_impulse.hpp"  // kanedyn codegen examples/fourbar.yaml, made at build time

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace {

using namespace kanedyn;

struct Prepared {
  CompiledModel model;
  const kane::System* system;
  kane::State state;
  const impulse::Problem* problem;
  std::unique_ptr<impulse::ImpulseWorkspace> ws;
  impulse::Result result;
  explicit Prepared(model::Description d)
      : model(compile_model(std::move(d))),
        system(&model.system()),
        state(file_state(model)),
        problem(&model.impulse()) {
    ws = std::make_unique<impulse::ImpulseWorkspace>(*system, *problem);
    impulse::solve(*system, *ws, state, *problem, result);
  }
};

const std::string kFourbar = std::string(KANEDYN_SOURCE_DIR) + "/examples/fourbar.yaml";

void BM_FourbarSolve(benchmark::State& bs) {
  Prepared p(io::load_model(kFourbar));
  for (auto _ : bs) {
    impulse::solve(*p.system, *p.ws, p.state, *p.problem, p.result);
    benchmark::DoNotOptimize(p.result.u_after.data());
  }
}
BENCHMARK(BM_FourbarSolve);

// Baseline: the Note's solution written out by hand for this one mechanism.
void BM_FourbarClosedFormBaseline(benchmark::State& bs) {
  double q1 = 0.2, q2 = -1.9331973485199516, q3 = -1.585164979324054;
  for (auto _ : bs) {
    // The configuration may change between iterations, so that none of it is hoisted out of the loop
    // (with the barrier outside it the loop measured 0.3 ns).
    benchmark::DoNotOptimize(q1);
    benchmark::DoNotOptimize(q2);
    benchmark::DoNotOptimize(q3);
    const double c = std::cos(q1), s = std::sin(q1), d = q2 - c;
    const double X = d / std::sqrt(9 - d * d);
    const double k = (c - X * s) / (q2 - X * q3);
    const double A1 = -k * q3, A2 = k * q2;
    const double Qt = 1 + A1 * A1 + A2 * A2;
    double u[4];
    u[0] = 9 * c / (Qt + c * c);
    u[1] = A1 * u[0];
    u[2] = A2 * u[0];
    u[3] = 5 - (9 - c * u[0]);
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_FourbarClosedFormBaseline);

// A new crank angle: Newton for q2, q3 from the previous solution, then the whole solve.
void BM_FourbarNewQ1(benchmark::State& bs) {
  Prepared p(io::load_model(kFourbar));
  const std::vector<std::size_t> solve = {1, 2};
  int k = 0;
  for (auto _ : bs) {
    p.state.q[0] = 0.2 + 1e-3 * (k++ & 7);  // small steps, as in a sweep or an optimizer's line search
    kane::solve_configuration(*p.system, p.ws->kin, p.state, solve);
    impulse::solve(*p.system, *p.ws, p.state, *p.problem, p.result);
    benchmark::DoNotOptimize(p.result.u_after.data());
  }
}
BENCHMARK(BM_FourbarNewQ1);

// The same two through `kanedyn codegen`'s header: the tapes inlined as straight-line code, every
// size a constant.
void BM_FourbarSolveGenerated(benchmark::State& bs) {
  Prepared p(io::load_model(kFourbar));
  double u_after[4], impulse[1];
  for (auto _ : bs) {
    benchmark::DoNotOptimize(p.state.q.data());  // the state may change between iterations
    const auto status = gen_fourbar::solve_impulse(p.state.q.data(), p.state.u.data(), p.state.t,
                                                   p.state.parameters.data(), u_after, impulse);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(u_after);
  }
}
BENCHMARK(BM_FourbarSolveGenerated);

void BM_FourbarNewQ1Generated(benchmark::State& bs) {
  Prepared p(io::load_model(kFourbar));
  double u_after[4], impulse[1];
  int k = 0;
  for (auto _ : bs) {
    p.state.q[0] = 0.2 + 1e-3 * (k++ & 7);
    benchmark::DoNotOptimize(gen_fourbar::assemble(p.state.q.data(), p.state.t, p.state.parameters.data()));
    const auto status = gen_fourbar::solve_impulse(p.state.q.data(), p.state.u.data(), p.state.t,
                                                   p.state.parameters.data(), u_after, impulse);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(u_after);
  }
}
BENCHMARK(BM_FourbarNewQ1Generated);

void BM_ChainDerive(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  const std::string text = testing_support::chain_model(n, testing_support::ChainAngles::relative);
  for (auto _ : bs) {
    const CompiledModel m = loads(text, "chain.yaml");
    benchmark::DoNotOptimize(&m);
  }
  bs.SetLabel("load + derive + compile");
}
BENCHMARK(BM_ChainDerive)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMillisecond);

void BM_ChainSolve(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  Prepared p(io::load_model_from_string(testing_support::chain_model(n, testing_support::ChainAngles::relative),
                                        "chain.yaml"));
  for (auto _ : bs) {
    impulse::solve(*p.system, *p.ws, p.state, *p.problem, p.result);
    benchmark::DoNotOptimize(p.result.u_after.data());
  }
  bs.counters["tape_ops"] = static_cast<double>(p.system->kinematic_tape().num_instructions());
}
BENCHMARK(BM_ChainSolve)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);

// Baseline: LU of an N x N matrix and one solve, the unavoidable dense core of the chain's solve.
void BM_DenseLUBaseline(benchmark::State& bs) {
  const Eigen::Index n = bs.range(0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Random(n, n);
  M = M * M.transpose() + Eigen::MatrixXd::Identity(n, n) * static_cast<double>(n);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x(n);
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(n);
  for (auto _ : bs) {
    lu.compute(M);
    x.noalias() = lu.solve(b);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_DenseLUBaseline)->RangeMultiplier(2)->Range(2, 64)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
