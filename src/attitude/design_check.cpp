// Stage: the Monte Carlo check of a gain design (docs/attitude.md, "Gain design").
#include "kanedyn/attitude/design.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <cmath>

namespace kanedyn::attitude {

DesignCheck check_design(const Design& design, const DesignSpec& spec, long runs, std::uint64_t seed,
                         std::ostream* progress) {
  DesignCheck c;
  c.cases.runs = runs;
  c.cases.seed = seed;
  c.cases.principal_moments = spec.principal_moments;
  c.cases.max_rate = spec.max_rate;
  c.cases.max_disturbance = spec.disturbance;
  IntegratorOptions& o = c.integrator;
  o.method = Method::rk4;
  o.duration = kCheckSettlingTimes * design.settling_time;
  o.output_step = o.duration / 1000;  // the settling time's resolution
  // RK4 at h |λ|max = 0.1 (its stability limit is 2.8; error ~ (h|λ|)⁴ / 120 per step).
  o.step = std::min(0.1 / design.fastest_rate, o.output_step);
  if (o.duration / o.step > 1e7)
    throw Error("the design's check needs " + std::to_string(std::lround(o.duration / o.step)) +
                " RK4 steps per case (beyond 1e7): its fastest mode is too fast for its settling time");
  const Plant base{make_rigid_body(Eigen::Matrix3d::Identity()), {}, Eigen::Vector3d::Constant(spec.torque_limit)};
  const std::vector<MonteCarloSample> samples = monte_carlo(base, design.law, o, spec.settling, c.cases, progress);
  c.stats = statistics(samples);
  c.settled_in_time = std::count_if(samples.begin(), samples.end(), [&](const MonteCarloSample& m) {
    return m.metrics.converged() && *m.metrics.settling_time <= design.settling_time;
  });
  c.passed = double(c.stats.converged) >= 0.99 * double(runs) && c.stats.error_max_deg < spec.settling.angle_deg / 100;
  return c;
}

}  // namespace kanedyn::attitude
