// Gain design for the velocity-free PIs (laws 4 and 5, docs/attitude.md "Gain design"): the
// largest integral gain the Routh–Hurwitz condition of the linearized loop allows at a given
// inertia (closed form, and eigenvalue bisection as an independent check), and the recipe that
// chooses all the gains of law 5 from a specification, with the Monte Carlo check of a design.
#pragma once

#include "kanedyn/attitude/controllers.hpp"
#include "kanedyn/attitude/metrics.hpp"
#include "kanedyn/attitude/monte_carlo.hpp"

#include "kanedyn/error.hpp"

#include <array>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::attitude {

// ki_max = (a/4)[-B + √(B² + 8 b kd kp)], B = 4 a² λ - b kd + 2 kp: the ki at which J_max = λ.
double ki_max_closed_form(double kp, double kd, double a, double b, double lambda);
// The same found by bisection (relative width 1e-12) on ki ∈ (0, a b kd / 2) on the sign of the
// spectral abscissa of the analytic Jacobian for J = λ I.
double ki_max_bisection(double kp, double kd, double a, double b, double lambda);

// What the engineer specifies (a design file, docs/attitude.md "Gain design").
struct DesignSpec {
  std::string file, name;
  std::array<double, 2> principal_moments{0, 0};  // [lo, hi], kg m²: hi is the largest principal moment
  double disturbance = 0;                         // bound per axis of a constant disturbance, N m
  double torque_limit = 0;                        // per axis, N m
  double settling_time = 0;                       // s, wanted (to the settling band); 0 with `pd`: estimated
  // A PD part the engineer keeps (kp, kd, a, b): then only ki and xi_max are chosen, and
  // settling_time, damping and filter_ratio do not enter the gains.
  std::optional<VelocityFreePd> pd;
  double margin = 0.9;      // hi = margin × J_max
  double damping = 0.7;     // ζ of the PD part at hi
  double filter_ratio = 5;  // a / ω_n: the filter's bandwidth over the loop's
  double max_rate = 0.05;   // bound per axis of the initial rate, rad/s
  SettlingThreshold settling;
  std::map<std::string, Location> where;  // key → where the design file gave it (empty: no file)
};

struct Design {
  VelocityFreePiBounded law;
  double omega_n;                  // rad/s, natural frequency of the PD part at hi
  double inertia_bound;            // J_max of the design (formula), kg m²
  double ki_max;                   // ki at which J_max = hi (margin 1), closed form
  double ki_max_bisection;         // the same by eigenvalue bisection
  double slowest_time_constant;    // s, -1 / spectral abscissa, worst over principal moments in [lo, hi]
  double slowest_at;               // kg m², the principal moment where it is
  double fastest_rate;             // 1/s, largest |eigenvalue| over [lo, hi] (sets the RK4 step of the check)
  double disturbance_norm;         // √3 × the per-axis bound, N m
  double integral_torque;          // ki xi_max, N m
  double peak_torque_bound;        // N m (docs: Lyapunov bound of the PD part plus ki xi_max)
  double torque_limited_settling;  // s, the shortest settling time whose peak torque bound is the limit
  double settling_time;            // s, the spec's, or with `pd` and none given ln(π / band) × the slowest τ
  std::vector<std::string> warnings;
};
// Throws kanedyn::Error when no design meets the spec, located at the key that decides it when the
// spec came from a file.
Design design_gains(const DesignSpec& spec);

// The Monte Carlo check of a design: principal moments uniform in [lo, hi] (hi = margin J_max),
// random axes, attitudes uniform on SO(3), rates and constant disturbances within the spec's
// bounds, saturation at the torque limit, run for kCheckSettlingTimes wanted settling times.
// Passed when at least 99 % of the cases settle and their steady error is below the band / 100.
constexpr double kCheckSettlingTimes = 3;
struct DesignCheck {
  MonteCarloSpec cases;
  IntegratorOptions integrator;
  MonteCarloStats stats;
  long settled_in_time;  // cases settled within the wanted settling time
  bool passed;
};
DesignCheck check_design(const Design& design, const DesignSpec& spec, long runs, std::uint64_t seed,
                         std::ostream* progress);

}  // namespace kanedyn::attitude
