// Stage: the closed loop on the integrator layer. The post-step hook renormalizes q (after every
// RK4 step; as CVODE's projection, which also projects the error estimate onto the tangent of the
// unit sphere) and records the drift it corrected; the observer accumulates peak torque and
// effort over the integrator's steps. A sampled controller restarts the integrator at every
// sample with the new held measurement and torque (the right-hand side jumps there).
#include "kanedyn/attitude/simulate.hpp"

#include "kanedyn/attitude/random.hpp"
#include "kanedyn/integrate/rk4.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

namespace kanedyn::attitude {

namespace {

template <class Law>
Trajectory run(const Plant& plant, const Law& law, const StateVector& s0, const IntegratorOptions& o,
               PlantWorkspace& ws) {
  const bool rk4 = o.method == Method::rk4;
  KANEDYN_THROW_UNLESS(o.duration > 0 && (rk4 ? o.step > 0 : o.tolerance > 0), "duration ", o.duration, " step ",
                       o.step, " tolerance ", o.tolerance);
  Trajectory out;
  const Sampling& sampling = o.sampling;
  Random noise = random_stream(sampling.seed, 0);
  // The sensor: the true attitude turned by a small random rotation (sampled runs only).
  auto sensor = [&](double t, const StateVector& s) {
    Quaternion q = quaternion_of(s);
    if (sampling.noise > 0) {
      const Eigen::Vector3d r = sampling.noise * Eigen::Vector3d(noise.gaussian(), noise.gaussian(), noise.gaussian());
      // A rotation by 2 atan(|r| / 2) = |r| (1 - |r|² / 12): exact to 1e-16 rad at arcseconds.
      q = normalized(q * Quaternion{1, 0.5 * r});
    }
    return measure<Law>(t, q, s.segment<3>(slot::w));
  };
  std::optional<Hold<Law>> hold;  // sampled: the measurement and torque of the last sample
  if (sampling.sampled()) hold = sample_and_hold(plant, law, sensor(0.0, s0), s0);
  auto evaluation = [&](double t, const StateVector& s) {
    return hold ? closed_loop(plant, law, *hold, t, s, ws) : closed_loop(plant, law, t, s, ws);
  };
  const Eigen::Vector3d u0 = evaluation(0.0, s0).u_B;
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
  // The torque of the last right-hand side and where it was evaluated: rk4 evaluates the slope at
  // each accepted state just before the observer sees it (integrate/rk4.hpp), so the observer
  // takes that torque; CVODE's observer checks that the last evaluation was at its state.
  struct {
    double t = std::numeric_limits<double>::quiet_NaN();
    StateVector y;
    Eigen::Vector3d u_B;
  } last;
  settings.observer = [&](double t, const double* y) {
    const Eigen::Map<const StateVector> s(y);
    const Eigen::Vector3d u = rk4 || (t == last.t && s == last.y) ? last.u_B : evaluation(t, s).u_B;
    out.peak_torque = std::max(out.peak_torque, u.cwiseAbs().maxCoeff());
    out.effort += 0.5 * (u_prev + u.norm()) * (t - t_prev);
    u_prev = u.norm();
    t_prev = t;
  };
  auto rhs = [&](double t, const double* y, double* rate) {
    ++out.rhs_evaluations;
    const Evaluation e = evaluation(t, Eigen::Map<const StateVector>(y));
    if (!rk4) {
      last.t = t;
      last.y = Eigen::Map<const StateVector>(y);
    }
    last.u_B = e.u_B;
    Eigen::Map<StateVector> ydot(rate);
    ydot = e.rate;
  };
  // rk4 with the closed loop inlined into fixed-size stages (13 states); CVODE type-erased.
  constexpr int kStates = StateVector::RowsAtCompileTime;
  const std::unique_ptr<integrate::Integrator> integrator =
      rk4 ? std::make_unique<integrate::Rk4<kStates, decltype(rhs)>>(settings, kStates, rhs, integrate::RootFunctions{})
          : integrate::make_integrator(settings, kStates, rhs, {});

  Eigen::VectorXd y = s0;
  std::vector<int> roots;
  auto record = [&](double t) {
    StateVector s = y;
    if (!rk4) s.head<4>().normalize();  // CVODE's interpolant between steps leaves |q| = 1
    out.samples.push_back({t, s, evaluation(t, s).u_B});
  };
  auto advance_to = [&](double t) {
    integrator->advance(t, y, roots);
    record(t);
  };
  integrator->reset(0, y);
  record(0);
  if (sampling.sampled()) {
    const double T = 1 / sampling.rate;
    const long n = std::max(1L, static_cast<long>(std::ceil(o.duration / T - 1e-9)));
    const long every = std::max(1L, std::lround(o.output_step / T));
    out.samples.reserve(static_cast<std::size_t>(n / every + 2));
    for (long k = 0; k < n; ++k) {
      const double t0 = T * static_cast<double>(k), t1 = std::min(o.duration, T * static_cast<double>(k + 1));
      if (k > 0) {
        hold = sample_and_hold(plant, law, sensor(t0, y), y);
        integrator->reset(t0, y);
      }
      integrator->advance(t1, y, roots);
      if (k + 1 < n && (k + 1) % every == 0) record(t1);
    }
    record(o.duration);
    out.steps = integrator->steps;
    return out;
  }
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
