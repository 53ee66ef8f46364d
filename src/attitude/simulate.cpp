// Stage: the closed loop on the integrator layer. The post-step hook renormalizes q (after every
// RK4 step; as CVODE's projection, which also projects the error estimate onto the tangent of the
// unit sphere) and records the drift it corrected; the observer accumulates peak torque and
// effort over the integrator's steps.
#include "kanedyn/attitude/simulate.hpp"

#include <algorithm>
#include <cmath>

namespace kanedyn::attitude {

namespace {

template <class Law>
Trajectory run(const Plant& plant, const Law& law, const StateVector& s0, const IntegratorOptions& o,
               PlantWorkspace& ws) {
  const bool rk4 = o.method == Method::rk4;
  KANEDYN_THROW_UNLESS(o.duration > 0 && (rk4 ? o.step > 0 : o.tolerance > 0), "duration ", o.duration, " step ",
                       o.step, " tolerance ", o.tolerance);
  Trajectory out;
  const Eigen::Vector3d u0 = closed_loop(plant, law, 0.0, s0, ws).u_B;
  out.peak_torque = u0.cwiseAbs().maxCoeff();
  double t_prev = 0, u_prev = u0.norm();

  integrate::Settings settings;
  settings.method = o.method;
  settings.rtol = settings.atol = o.tolerance;
  settings.step = o.step;
  settings.t_end = o.duration;
  settings.post_step = [&](double, double* y, double* err) {
    Eigen::Map<Eigen::Vector4d> q(y);
    const double n = q.norm();
    out.max_norm_drift = std::max(out.max_norm_drift, std::abs(n - 1));
    q /= n;
    if (err) {  // keep only the error component tangent to the unit sphere
      Eigen::Map<Eigen::Vector4d> e(err);
      const Eigen::Vector4d unit = q;
      e -= unit * unit.dot(e);
    }
  };
  settings.observer = [&](double t, const double* y) {
    const Eigen::Vector3d u = closed_loop(plant, law, t, Eigen::Map<const StateVector>(y), ws).u_B;
    out.peak_torque = std::max(out.peak_torque, u.cwiseAbs().maxCoeff());
    out.effort += 0.5 * (u_prev + u.norm()) * (t - t_prev);
    u_prev = u.norm();
    t_prev = t;
  };
  const auto integrator =
      integrate::make_integrator(settings, StateVector::RowsAtCompileTime,
                                 [&](double t, const double* y, double* rate) {
                                   ++out.rhs_evaluations;
                                   Eigen::Map<StateVector> ydot(rate);
                                   ydot = closed_loop(plant, law, t, Eigen::Map<const StateVector>(y), ws).rate;
                                 },
                                 {});

  Eigen::VectorXd y = s0;
  std::vector<int> roots;
  auto record = [&](double t) {
    StateVector s = y;
    if (!rk4) s.head<4>().normalize();  // CVODE's interpolant between steps leaves |q| = 1
    out.samples.push_back({t, s, closed_loop(plant, law, t, s, ws).u_B});
  };
  auto advance_to = [&](double t) {
    integrator->advance(t, y, roots);
    record(t);
  };
  integrator->reset(0, y);
  record(0);
  if (rk4) {
    // Samples on the step grid: every `every` steps (the last step ends exactly at duration).
    const long n = std::max(1L, static_cast<long>(std::ceil(o.duration / o.step - 1e-9)));
    const long every = o.output_step > 0 ? std::max(1L, std::lround(o.output_step / o.step)) : 1;
    out.samples.reserve(static_cast<std::size_t>(n / every + 2));
    for (long k = every; k < n; k += every) advance_to(o.step * static_cast<double>(k));
  } else {
    const double out_dt = o.output_step > 0 ? o.output_step : o.duration / 1000;
    for (long j = 1; out_dt * static_cast<double>(j) < o.duration; ++j) advance_to(out_dt * static_cast<double>(j));
  }
  advance_to(o.duration);
  out.steps = integrator->steps;
  return out;
}

}  // namespace

Trajectory simulate(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                    PlantWorkspace& ws) {
  return std::visit([&](const auto& l) { return run(plant, l, s0, o, ws); }, law);
}

}  // namespace kanedyn::attitude
