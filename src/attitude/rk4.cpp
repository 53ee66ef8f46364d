#include "kanedyn/attitude/integrate.hpp"

#include <cmath>

namespace kanedyn::attitude {

namespace {
template <class Law>
Trajectory rk4(const Plant& plant, const Law& law, const StateVector& s0, const IntegratorOptions& o, PlantWorkspace& ws) {
  KANEDYN_THROW_UNLESS(o.step > 0 && o.duration >= 0, "step ", o.step, " duration ", o.duration);
  // The last step is shortened so that the run ends exactly at `duration`.
  const long n = std::max(1L, static_cast<long>(std::ceil(o.duration / o.step - 1e-9)));
  const long every = o.output_step > 0 ? std::max(1L, std::lround(o.output_step / o.step)) : 1;
  Trajectory run;
  run.samples.reserve(static_cast<std::size_t>(n / every + 2));
  StateVector s = s0;
  double t = 0, u_prev = 0;
  for (long k = 0; k < n; ++k) {
    const double h = k + 1 < n ? o.step : o.duration - o.step * static_cast<double>(n - 1);
    const Evaluation e1 = closed_loop(plant, law, t, s, ws);
    // Metrics from the first stage: u at the step's start, no extra evaluation.
    const double u_now = e1.u_B.norm();
    run.peak_torque = std::max(run.peak_torque, e1.u_B.cwiseAbs().maxCoeff());
    if (k > 0) run.effort += 0.5 * (u_prev + u_now) * o.step;
    u_prev = u_now;
    if (k % every == 0) run.samples.push_back({t, s, e1.u_B});
    const StateVector k1 = e1.rate;
    const StateVector k2 = closed_loop(plant, law, t + h / 2, s + h / 2 * k1, ws).rate;
    const StateVector k3 = closed_loop(plant, law, t + h / 2, s + h / 2 * k2, ws).rate;
    const StateVector k4 = closed_loop(plant, law, t + h, s + h * k3, ws).rate;
    s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    t = k + 1 < n ? o.step * static_cast<double>(k + 1) : o.duration;
    const double qn = s.head<4>().norm();
    run.max_norm_drift = std::max(run.max_norm_drift, std::abs(qn - 1));
    s.head<4>() /= qn;
    if (k + 1 == n) {
      const Evaluation e = closed_loop(plant, law, t, s, ws);
      run.peak_torque = std::max(run.peak_torque, e.u_B.cwiseAbs().maxCoeff());
      run.effort += 0.5 * (u_prev + e.u_B.norm()) * h;
      run.samples.push_back({t, s, e.u_B});
    }
  }
  run.steps = n;
  run.rhs_evaluations = 4 * n + 1;
  return run;
}
}  // namespace

Trajectory simulate_rk4(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                 PlantWorkspace& ws) {
  return std::visit([&](const auto& l) { return rk4(plant, l, s0, o, ws); }, law);
}

}  // namespace kanedyn::attitude
