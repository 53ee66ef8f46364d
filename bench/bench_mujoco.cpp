// MuJoCo as a peer (built only when libmujoco-dev is found): the planar N-link chain of
// bench_dynamics (links of length 1 / N, point masses 1 / N at the joints, gravity, no contacts,
// tests/support/falling_chain.hpp) as an MJCF model, with the same joint damping in both. mj_forward against kanedyn's
// right-hand side, and a 10 s run with MuJoCo's RK4 at several fixed steps against kanedyn's integrators at several
// tolerances: CPU time and the error of the final joint angles against a tight kanedyn reference (BDF, rtol 1e-12), the
// points of a work-precision figure.
#include "../tests/support/falling_chain.hpp"
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace {

using namespace kanedyn;

// Joint damping (N m s per rad, the same in MJCF `damping` and the kanedyn model): the freely
// released chain is chaotic (tests/dynamics/chain_methods_test.cpp), so the error at t = 10 s of a
// free run would measure the chaos, not the integrator; with it two tight methods agree.
constexpr double kDamping = 1e-3;

std::string chain_yaml(int n, const std::string& method, double rtol) {
  std::ostringstream integrator;
  integrator << "{method: " << method << ", rtol: " << rtol << ", atol: " << rtol * 1e-2 << "}";
  return testing_support::falling_chain_model(n, integrator.str(), kDamping, 10);
}

// Nested hinge bodies about z; each body's point mass sits at its far joint. The tiny diagonal
// inertia (MuJoCo needs one) is 1e-12, below 1e-7 of the smallest link's m l^2 at N = 64.
std::string chain_mjcf(int n, double dt) {
  std::ostringstream x;
  x.precision(17);  // the step and the lengths exactly: 10 s / dt whole
  const double l = 1.0 / n, m = 1.0 / n;
  x << "<mujoco><option timestep=\"" << dt << "\" integrator=\"RK4\" gravity=\"0 -9.81 0\">"
    << "<flag contact=\"disable\"/></option><worldbody>";
  for (int i = 0; i < n; ++i) {
    x << "<body pos=\"" << (i == 0 ? 0.0 : l) << " 0 0\"><joint type=\"hinge\" axis=\"0 0 1\" damping=\"" << kDamping
      << "\"/>"
      << "<inertial pos=\"" << l << " 0 0\" mass=\"" << m << "\" diaginertia=\"1e-12 1e-12 1e-12\"/>";
  }
  for (int i = 0; i < n; ++i) x << "</body>";
  x << "</worldbody></mujoco>";
  return x.str();
}

struct Mj {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  Mj(int n, double dt) {
    char error[1000] = "";
    auto vfs = std::make_unique<mjVFS>();  // megabytes: not on the stack
    mj_defaultVFS(vfs.get());
    const std::string xml = chain_mjcf(n, dt);
    if (mj_makeEmptyFileVFS(vfs.get(), "chain.xml", static_cast<int>(xml.size())) != 0)
      throw std::runtime_error("MuJoCo VFS");
    const int f = mj_findFileVFS(vfs.get(), "chain.xml");
    std::memcpy(vfs->filedata[f], xml.data(), xml.size());
    m = mj_loadXML("chain.xml", vfs.get(), error, sizeof error);
    mj_deleteVFS(vfs.get());
    if (!m) throw std::runtime_error(std::string("MuJoCo: ") + error);
    d = mj_makeData(m);
    reset();
  }
  void reset() {
    mj_resetData(m, d);
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = testing_support::falling_chain_angle(i);
  }
  ~Mj() {
    mj_deleteData(d);
    mj_deleteModel(m);
  }
  Mj(const Mj&) = delete;
  Mj& operator=(const Mj&) = delete;
};

// Final joint angles of the tight reference, per N: BDF at rtol 1e-12, and its distance from Adams
// at rtol 1e-12 (the reference's own error, reported as the counter ref_check).
struct Reference {
  Eigen::VectorXd q;
  double check;
};
const Reference& reference(int n) {
  static std::map<int, Reference> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return it->second;
  auto final_q = [&](const char* method) {
    const CompiledModel cm = compile_model(io::load_model_from_string(chain_yaml(n, method, 1e-12), "chain.yaml"));
    dynamics::DynamicsWorkspace ws(cm.equations());
    return dynamics::simulate(cm.equations(), dynamics::initial_state(cm.equations(), ws)).final.q;
  };
  const Eigen::VectorXd bdf = final_q("bdf"), adams = final_q("adams");
  return cache.emplace(n, Reference{bdf, (bdf - adams).cwiseAbs().maxCoeff()}).first->second;
}

void BM_MujocoForward(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  Mj mj(n, 1e-3);
  for (int i = 0; i < n; ++i) mj.d->qvel[i] = 0.3;
  for (auto _ : bs) {
    mj_forward(mj.m, mj.d);
    benchmark::DoNotOptimize(mj.d->qacc);
  }
}
BENCHMARK(BM_MujocoForward)->RangeMultiplier(2)->Range(2, 64);

// kanedyn's right-hand side on the same chain and state (joint speeds 0.3), in the same run.
void BM_KanedynRhs(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  const CompiledModel cm = compile_model(io::load_model_from_string(chain_yaml(n, "bdf", 1e-8), "chain.yaml"));
  const dynamics::Equations& eq = cm.equations();
  dynamics::DynamicsWorkspace ws(eq);
  const kane::State start = dynamics::initial_state(eq, ws);
  Eigen::VectorXd y(eq.state_size()), yd(eq.state_size());
  y << start.q, start.u;
  y.tail(eq.nu()).setConstant(0.3);
  for (auto _ : bs) {
    dynamics::evaluate_rhs(eq, ws, 0.0, y.data(), yd.data());
    benchmark::DoNotOptimize(yd.data());
  }
}
BENCHMARK(BM_KanedynRhs)->RangeMultiplier(2)->Range(2, 64);

// MuJoCo RK4 for 10 s at about 10^(-k/2) s per step: range(0) = N, range(1) = k. The step is
// 10 s / its whole number of steps, so that the run ends at t = 10 exactly.
void BM_MujocoRk4_10s(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  const long steps = std::lround(10.0 / std::pow(10.0, -static_cast<double>(bs.range(1)) / 2));
  const double dt = 10.0 / static_cast<double>(steps);
  const Eigen::VectorXd& ref = reference(n).q;
  double error = 0;
  Mj mj(n, dt);
  for (auto _ : bs) {
    mj.reset();
    for (long s = 0; s < steps; ++s) mj_step(mj.m, mj.d);
    error = 0;
    for (int i = 0; i < n; ++i) error = std::max(error, std::abs(mj.d->qpos[i] - ref[i]));
  }
  bs.counters["error"] = error;
  bs.counters["ref_check"] = reference(n).check;
}
BENCHMARK(BM_MujocoRk4_10s)->ArgsProduct({{8, 16}, {4, 5, 6, 7, 8}})->Unit(benchmark::kMillisecond);

// kanedyn for 10 s at rtol 10^-k: range(0) = N, range(1) = k, range(2) = method (0 bdf, 1 adams,
// 2 erk).
void BM_KanedynSimulate10s(benchmark::State& bs) {
  const int n = static_cast<int>(bs.range(0));
  const double rtol = std::pow(10.0, -static_cast<double>(bs.range(1)));
  static const char* names[] = {"bdf", "adams", "erk"};
  const std::string method = names[bs.range(2)];
  const Eigen::VectorXd& ref = reference(n).q;
  const CompiledModel cm = compile_model(io::load_model_from_string(chain_yaml(n, method, rtol), "chain.yaml"));
  dynamics::DynamicsWorkspace ws(cm.equations());
  const kane::State start = dynamics::initial_state(cm.equations(), ws);
  double error = 0;
  for (auto _ : bs) {
    const dynamics::Result r = dynamics::simulate(cm.equations(), start);
    error = (r.final.q - ref).cwiseAbs().maxCoeff();
  }
  bs.counters["error"] = error;
  bs.SetLabel(method);
}
BENCHMARK(BM_KanedynSimulate10s)->ArgsProduct({{8, 16}, {5, 6, 7, 8, 9, 10}, {0, 1, 2}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
