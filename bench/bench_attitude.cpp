// Attitude simulation speed: the library's RK4 and CVODE runs and Monte Carlo, against a plain
// hand-written RK4 loop of the same closed loop (velocity-free PI, constant disturbance) in the
// same process. Figures: docs/performance.md, "Attitude".
#include "kanedyn/attitude/monte_carlo.hpp"
#include "kanedyn/attitude/simulate.hpp"

#include <benchmark/benchmark.h>

#include <cmath>

using namespace kanedyn::attitude;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {
const Matrix3d kJ = (Matrix3d() << 20, 1.2, 0.9, 1.2, 17, 1.4, 0.9, 1.4, 15).finished();
const Vector3d kD(0.005, -0.003, 0.004);
const VelocityFreePi kLaw{1, 10, 0.05, 1, 1};
constexpr double kDuration = 300, kStep = 0.01;

Plant plant() {
  Plant p{make_rigid_body(kJ), {}, std::nullopt};
  p.disturbance.constant = kD;
  return p;
}
StateVector start() {
  return initial_state(kLaw, from_axis_angle(Vector3d(1, 1, 1), 2.0), Vector3d(0.05, -0.05, 0.02));
}

void BM_Rk4Run(benchmark::State& state) {
  const Plant p = plant();
  PlantWorkspace ws(p);
  const IntegratorOptions o{Method::rk4, kDuration, kStep, 0, 1.0};
  for (auto _ : state) benchmark::DoNotOptimize(simulate(p, kLaw, start(), o, ws).samples.back().s[0]);
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(kDuration * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Rk4Run)->Unit(benchmark::kMillisecond);

void BM_CvodeRun(benchmark::State& state) {
  const Plant p = plant();
  PlantWorkspace ws(p);
  const IntegratorOptions o{Method::bdf, kDuration, kStep, 1e-9, 1.0};
  for (auto _ : state) benchmark::DoNotOptimize(simulate(p, kLaw, start(), o, ws).samples.back().s[0]);
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(kDuration * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CvodeRun)->Unit(benchmark::kMillisecond);

// The reference: the same equations on plain arrays, one function, no samples or metrics.
void rhs(const double* s, double* f, const double (*J)[3], const double (*Ji)[3]) {
  const double eta = s[0], e0 = s[1], e1 = s[2], e2 = s[3], w0 = s[4], w1 = s[5], w2 = s[6];
  const double y0 = s[7] + kLaw.b * e0, y1 = s[8] + kLaw.b * e1, y2 = s[9] + kLaw.b * e2;
  // Gᵀ y = η y - ε × y
  const double g0 = eta * y0 - (e1 * y2 - e2 * y1), g1 = eta * y1 - (e2 * y0 - e0 * y2),
               g2 = eta * y2 - (e0 * y1 - e1 * y0);
  const double u[3] = {-kLaw.kp * e0 - kLaw.ki * s[10] - 0.5 * kLaw.kd * g0,
                       -kLaw.kp * e1 - kLaw.ki * s[11] - 0.5 * kLaw.kd * g1,
                       -kLaw.kp * e2 - kLaw.ki * s[12] - 0.5 * kLaw.kd * g2};
  const double h0 = J[0][0] * w0 + J[0][1] * w1 + J[0][2] * w2, h1 = J[1][0] * w0 + J[1][1] * w1 + J[1][2] * w2,
               h2 = J[2][0] * w0 + J[2][1] * w1 + J[2][2] * w2;
  const double m[3] = {u[0] + kD[0] - (w1 * h2 - w2 * h1), u[1] + kD[1] - (w2 * h0 - w0 * h2),
                       u[2] + kD[2] - (w0 * h1 - w1 * h0)};
  f[0] = -0.5 * (e0 * w0 + e1 * w1 + e2 * w2);
  f[1] = 0.5 * (eta * w0 + e1 * w2 - e2 * w1);
  f[2] = 0.5 * (eta * w1 + e2 * w0 - e0 * w2);
  f[3] = 0.5 * (eta * w2 + e0 * w1 - e1 * w0);
  for (int i = 0; i < 3; ++i) f[4 + i] = Ji[i][0] * m[0] + Ji[i][1] * m[1] + Ji[i][2] * m[2];
  f[7] = -kLaw.a * y0, f[8] = -kLaw.a * y1, f[9] = -kLaw.a * y2;
  f[10] = e0, f[11] = e1, f[12] = e2;
}

void BM_ReferenceLoop(benchmark::State& state) {
  double J[3][3], Ji[3][3];
  const Matrix3d inv = kJ.inverse();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) J[i][j] = kJ(i, j), Ji[i][j] = inv(i, j);
  const StateVector s0 = start();
  const long n = std::lround(kDuration / kStep);
  for (auto _ : state) {
    double s[13], k1[13], k2[13], k3[13], k4[13], t[13];
    for (int i = 0; i < 13; ++i) s[i] = s0[i];
    const double h = kStep;
    for (long k = 0; k < n; ++k) {
      rhs(s, k1, J, Ji);
      for (int i = 0; i < 13; ++i) t[i] = s[i] + h / 2 * k1[i];
      rhs(t, k2, J, Ji);
      for (int i = 0; i < 13; ++i) t[i] = s[i] + h / 2 * k2[i];
      rhs(t, k3, J, Ji);
      for (int i = 0; i < 13; ++i) t[i] = s[i] + h * k3[i];
      rhs(t, k4, J, Ji);
      for (int i = 0; i < 13; ++i) s[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
      const double qn = std::sqrt(s[0] * s[0] + s[1] * s[1] + s[2] * s[2] + s[3] * s[3]);
      for (int i = 0; i < 4; ++i) s[i] /= qn;
    }
    benchmark::DoNotOptimize(s[0]);
  }
  state.counters["simulated_s_per_s"] =
      benchmark::Counter(kDuration * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ReferenceLoop)->Unit(benchmark::kMillisecond);

// Monte Carlo throughput: 32 runs of 300 s (RK4, 100 Hz) per iteration on `threads` threads.
void BM_MonteCarlo(benchmark::State& state) {
  MonteCarloSpec spec;
  spec.runs = 32;
  spec.threads = static_cast<int>(state.range(0));
  spec.principal_moments = {5, 40};
  const Plant base = plant();
  const IntegratorOptions o{Method::rk4, kDuration, kStep, 0, 0.3};
  for (auto _ : state) benchmark::DoNotOptimize(monte_carlo(base, kLaw, o, {}, spec, nullptr).size());
  state.counters["runs_per_s"] = benchmark::Counter(32.0 * double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_MonteCarlo)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
