#include "kanedyn/attitude/monte_carlo.hpp"

#include "kanedyn/attitude/random.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numbers>
#include <ostream>
#include <thread>

namespace kanedyn::attitude {

MonteCarloCase random_case(const MonteCarloSpec& spec, long index) {
  Random r = random_stream(spec.seed, static_cast<std::uint64_t>(index));
  Eigen::Vector3d l;
  do {  // a rigid body's principal moments satisfy the triangle inequality
    for (int i = 0; i < 3; ++i) l[i] = r.uniform(spec.principal_moments[0], spec.principal_moments[1]);
  } while (2 * l.maxCoeff() > l.sum());
  MonteCarloCase c;
  const Eigen::Matrix3d R = rotation_matrix(r.rotation());
  c.J_B = R * l.asDiagonal() * R.transpose();
  c.J_B = 0.5 * (c.J_B + c.J_B.transpose()).eval();
  c.q0_NB = r.rotation();
  for (int i = 0; i < 3; ++i) c.w0_NB_B[i] = r.uniform(-spec.max_rate, spec.max_rate);
  for (int i = 0; i < 3; ++i) c.d_B[i] = r.uniform(-spec.max_disturbance, spec.max_disturbance);
  return c;
}

std::vector<MonteCarloSample> monte_carlo(const Plant& base, const Controller& law, const IntegratorOptions& o,
                                          const SettlingThreshold& th, const MonteCarloSpec& spec,
                                          std::ostream* progress) {
  std::vector<MonteCarloSample> out(static_cast<std::size_t>(std::max(0L, spec.runs)));
  const std::optional<double> bound = inertia_bound_formula(law);
  std::atomic<long> next{0}, done{0};
  std::mutex io;
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      for (long k; (k = next++) < spec.runs;) {
        const MonteCarloCase c = random_case(spec, k);
        Plant plant{make_rigid_body(c.J_B), {}, base.torque_limit_B};
        plant.disturbance.constant = c.d_B;
        PlantWorkspace ws(plant);
        IntegratorOptions ok = o;  // each case its own noise sequence, a function of (seeds, k)
        ok.sampling.seed =
            o.sampling.seed * 0x9e3779b97f4a7c15ULL + spec.seed * 0xbf58476d1ce4e5b9ULL + static_cast<std::uint64_t>(k);
        const Trajectory run = simulate(plant, law, initial_state(law, c.q0_NB, c.w0_NB_B), ok, ws);
        out[static_cast<std::size_t>(k)] = {plant.body.lambda_max, bound && plant.body.lambda_max >= *bound,
                                            compute_metrics(run, th)};
        const long d = ++done;
        if (progress && (d % std::max(1L, spec.runs / 20) == 0 || d == spec.runs)) {
          const std::lock_guard lock(io);
          *progress << "\rmonte carlo " << type_name(law) << ": " << d << "/" << spec.runs
                    << (d == spec.runs ? "\n" : "") << std::flush;
        }
      }
    } catch (...) {
      const std::lock_guard lock(io);
      if (!failure) failure = std::current_exception();
      next = spec.runs;
    }
  };
  const int n = spec.threads > 0 ? spec.threads : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (int i = 0; i < n; ++i) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return out;
}

MonteCarloStats statistics(const std::vector<MonteCarloSample>& samples) {
  MonteCarloStats s;
  s.runs = static_cast<long>(samples.size());
  std::vector<double> errors, settle;
  for (const auto& m : samples) {
    s.violations += m.violates_bound;
    s.peak_torque_max = std::max(s.peak_torque_max, m.metrics.peak_torque);
    if (!m.metrics.converged()) continue;
    ++s.converged;
    if (m.metrics.started_negative) {
      ++s.started_negative;
      s.unwound += m.metrics.angle_travelled_deg > 180;
      s.travelled_max_deg = std::max(s.travelled_max_deg, m.metrics.angle_travelled_deg);
    }
    s.converged_despite_violation += m.violates_bound;
    errors.push_back(m.metrics.steady_state_error_deg);
    settle.push_back(*m.metrics.settling_time);
  }
  if (errors.empty()) return s;
  std::sort(errors.begin(), errors.end());
  const auto at = [&](double p) { return errors[static_cast<std::size_t>(std::round(p * double(errors.size() - 1)))]; };
  for (double e : errors) s.error_mean_deg += e / double(errors.size());
  s.error_median_deg = at(0.5);
  s.error_p95_deg = at(0.95);
  s.error_max_deg = errors.back();
  double mean = 0;
  for (double t : settle) mean += t / double(settle.size());
  s.settling_mean = mean;
  s.settling_max = *std::max_element(settle.begin(), settle.end());
  return s;
}

}  // namespace kanedyn::attitude
