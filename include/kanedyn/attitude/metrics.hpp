// Performance figures of one run.
#pragma once

#include "kanedyn/attitude/simulate.hpp"

#include <optional>

namespace kanedyn::attitude {

// A run has settled at t_s when from t_s on every sample is within angle_deg (principal angle)
// of the final attitude and |ω| ≤ rate. Resolution: the run's sample interval.
struct SettlingThreshold {
  double angle_deg = 0.5;
  double rate = 1e-4;  // rad/s
};

struct Metrics {
  double steady_state_error_deg;        // principal angle 2 acos|η| of the final attitude error
  std::optional<double> settling_time;  // s; nullopt when not settled before 90 % of the run
  double peak_torque;                   // max over steps of max_i |u_i|, N m
  double effort;                        // ∫ |u| dt, N m s
  double final_rate;                    // |ω(T)|, rad/s
  // Rotation angle of q(0)* ⊗ q(T) in [0°, 360°], q integrated continuously (its sign kept): the
  // angle the body turned through net of full turns. From η(0) < 0 a law that ends at η = +1 went
  // the long way round (unwinding: more than 180°).
  double angle_travelled_deg;
  bool started_negative;  // η(0) < 0
  bool converged() const { return settling_time.has_value(); }
};

Metrics compute_metrics(const Trajectory& run, const SettlingThreshold& threshold);

}  // namespace kanedyn::attitude
