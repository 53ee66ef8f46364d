#include "kanedyn/attitude/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace kanedyn::attitude {

Metrics compute_metrics(const Trajectory& run, const SettlingThreshold& th) {
  KANEDYN_THROW_UNLESS(run.samples.size() >= 2, "a run has at least two samples");
  constexpr double deg = 180 / std::numbers::pi;
  const Sample& last = run.samples.back();
  const Quaternion q_final = normalized(quaternion_of(last.s));
  const Quaternion q0 = normalized(quaternion_of(run.samples.front().s));
  const double eta_travelled = std::clamp((conjugate(q0) * q_final).eta, -1.0, 1.0);
  Metrics m{
      principal_angle(q_final) * deg,     std::nullopt, run.peak_torque, run.effort, last.s.segment<3>(slot::w).norm(),
      2 * std::acos(eta_travelled) * deg, q0.eta < 0};
  // Walk back from the end to the last sample outside the band; settling is at the next one.
  const Quaternion q_inv = conjugate(q_final);
  std::size_t k = run.samples.size();
  while (k > 0) {
    const Sample& s = run.samples[k - 1];
    const bool inside =
        principal_angle(q_inv * quaternion_of(s.s)) * deg <= th.angle_deg && s.s.segment<3>(slot::w).norm() <= th.rate;
    if (!inside) break;
    --k;
  }
  if (k < run.samples.size() && run.samples[k].t <= 0.9 * last.t) m.settling_time = run.samples[k].t;
  return m;
}

}  // namespace kanedyn::attitude
