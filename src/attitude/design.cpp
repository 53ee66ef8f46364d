// Stage: the integral-gain limit of laws 4 and 5 and the gain recipe (docs/attitude.md, "Gain design").
#include "kanedyn/attitude/design.hpp"

#include "kanedyn/attitude/linearization.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace kanedyn::attitude {

double ki_max_closed_form(double kp, double kd, double a, double b, double lambda) {
  const double B = 4 * a * a * lambda - b * kd + 2 * kp;
  return a / 4 * (-B + std::sqrt(B * B + 8 * b * kd * kp));
}

double ki_max_bisection(double kp, double kd, double a, double b, double lambda) {
  const RigidBody body = make_rigid_body(lambda * Eigen::Matrix3d::Identity());
  double lo = 0, hi = a * b * kd / 2;  // stable as ki → 0⁺; unstable for every inertia at a b kd / 2
  while (hi - lo > 1e-12 * hi) {
    const double ki = 0.5 * (lo + hi);
    (linearize(body, VelocityFreePi{kp, kd, ki, a, b}).stable() ? lo : hi) = ki;
  }
  return 0.5 * (lo + hi);
}

namespace {

// Principal moments at which the recipe looks at the spectrum: log-spaced over [lo, hi], ends included.
constexpr int kSpectrumPoints = 64;

// A PD part completed by the recipe: ki from the margin, and an integral torque ki xi_max twice
// what holds the largest disturbance inside the exact-PI ball (|d| < ki xi_max / 2), at least a
// tenth of kp.
VelocityFreePiBounded with_pd(const DesignSpec& s, const VelocityFreePd& pd, double disturbance_norm) {
  const double ki = ki_max_closed_form(pd.kp, pd.kd, pd.a, pd.b, s.principal_moments[1] / s.margin);
  const double integral = std::max(4 * disturbance_norm, 0.1 * pd.kp);
  return {pd.kp, pd.kd, ki, pd.a, pd.b, integral / ki};
}

// The recipe at natural frequency wn: the PD part 2λ s² + (kd b / 2a) s + kp of the loop at λ = hi
// (filter taken as fast) has ω_n and ζ; b = a makes y the filtered dε/dt; ki from the margin.
VelocityFreePiBounded recipe(const DesignSpec& s, double wn, double disturbance_norm) {
  const double l = s.principal_moments[1];
  const double kp = 2 * l * wn * wn, kd = 8 * l * s.damping * wn, a = s.filter_ratio * wn, b = a;
  return with_pd(s, {kp, kd, a, b}, disturbance_norm);
}

struct Spectrum {
  double slowest_tau, at, fastest;
};
Spectrum spectrum(const DesignSpec& s, const Controller& law) {
  Spectrum out{0, 0, 0};
  const auto [lo, hi] = s.principal_moments;
  for (int k = 0; k < kSpectrumPoints; ++k) {
    const double l = lo * std::pow(hi / lo, k / double(kSpectrumPoints - 1));
    const Linearization lin = linearize(make_rigid_body(l * Eigen::Matrix3d::Identity()), law);
    const double tau = -1 / lin.spectral_abscissa;
    if (!(lin.spectral_abscissa < 0)) return {std::numeric_limits<double>::infinity(), l, 0};
    if (tau > out.slowest_tau) out.slowest_tau = tau, out.at = l;
    for (const Mode& m : lin.modes) out.fastest = std::max(out.fastest, std::abs(m.eigenvalue));
  }
  return out;
}

// |u| ≤ kp |ε| + ½ kd |Gᵀ y| + ki |ξ| with |ε| ≤ 1, |Gᵀ y| ≤ |y|, |y|² ≤ (2b / kd) V(0) and
// V(0) = ½ ω₀ᵀ J ω₀ + 2 kp (1 - η₀) ≤ ½ hi |ω₀|² + 4 kp (law 3's V, which does not increase for d = 0).
double peak_torque_bound(const DesignSpec& s, const VelocityFreePiBounded& g) {
  const double V0 = 0.5 * s.principal_moments[1] * 3 * s.max_rate * s.max_rate + 4 * g.kp;
  return g.kp + std::sqrt(g.kd * g.b * V0 / 2) + g.ki * g.xi_max;
}

std::string number(double v) {
  std::ostringstream os;
  os.precision(4);
  os << v;
  return os.str();
}

}  // namespace

Design design_gains(const DesignSpec& s) {
  auto fail = [&](const char* key, const std::string& m) {
    const auto at = s.where.find(key);
    if (at == s.where.end()) throw Error(m);
    throw Error(at->second, m);
  };
  const double d = std::sqrt(3.0) * s.disturbance;
  if (!(s.torque_limit > s.disturbance))
    fail("torque_limit", "torque_limit " + number(s.torque_limit) + " N m must exceed the disturbance bound " +
                             number(s.disturbance) + " N m per axis (the actuator must at least hold the disturbance)");
  // The slowest root of the linearized loop sets the settling time: from a 180° error to the band
  // takes ln(π / band) time constants of it.
  const double band = s.settling.angle_deg * std::numbers::pi / 180;
  const double tau = s.settling_time / std::log(std::numbers::pi / band);
  // Every root scales with ω_n at fixed ζ, a / ω_n and margin (the per-axis polynomial is
  // homogeneous in s and ω_n): one spectrum at ω_n = 1 fixes ω_n.
  const double wn =
      s.pd ? std::sqrt(s.pd->kp / (2 * s.principal_moments[1])) : spectrum(s, recipe(s, 1, 0)).slowest_tau / tau;
  Design out;
  out.omega_n = wn;
  out.disturbance_norm = d;
  out.law = s.pd ? with_pd(s, *s.pd, d) : recipe(s, wn, d);
  const VelocityFreePiBounded& g = out.law;
  if (!(g.kp > 5 * d)) {
    const std::string need = "the disturbance bound |d|max = " + number(d) +
                             " N m needs kp > 5 |d|max = " + number(5 * d) +
                             " N m (room for 2 |d|max < ki xi_max < kp - |d|max)";
    if (s.pd) fail("pd", need + ", but pd.kp = " + number(g.kp) + " N m");
    fail("settling_time", need + ", but the settling time " + number(s.settling_time) +
                              " s gives kp = " + number(g.kp) + " N m; ask for a settling time below " +
                              number(s.settling_time * std::sqrt(g.kp / (5 * d))) + " s");
  }
  if (const auto p = gain_problem(g)) fail(s.pd ? "pd" : "settling_time", "no valid design: " + p->message);
  out.inertia_bound = *inertia_bound_formula(g);
  out.ki_max = ki_max_closed_form(g.kp, g.kd, g.a, g.b, s.principal_moments[1]);
  out.ki_max_bisection = ki_max_bisection(g.kp, g.kd, g.a, g.b, s.principal_moments[1]);
  const Spectrum sp = spectrum(s, g);
  out.slowest_time_constant = sp.slowest_tau;
  out.slowest_at = sp.at;
  out.fastest_rate = sp.fastest;
  out.integral_torque = g.ki * g.xi_max;
  out.peak_torque_bound = peak_torque_bound(s, g);
  out.settling_time = s.settling_time > 0 ? s.settling_time : sp.slowest_tau * std::log(std::numbers::pi / band);
  if (s.pd) {  // the PD part is fixed: no settling time to trade
    out.torque_limited_settling = std::numeric_limits<double>::quiet_NaN();
    if (out.peak_torque_bound > s.torque_limit)
      out.warnings.push_back("the peak torque bound " + number(out.peak_torque_bound) + " N m exceeds the limit " +
                             number(s.torque_limit) + " N m: the torque saturates at large errors");
    return out;
  }
  // The bound grows with ω_n: bisect for the ω_n at which it meets the limit.
  double lo = 0, hi = wn;
  while (peak_torque_bound(s, recipe(s, hi, d)) < s.torque_limit && hi < 1e6 * wn) hi *= 2;
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (peak_torque_bound(s, recipe(s, mid, d)) < s.torque_limit ? lo : hi) = mid;
  }
  out.torque_limited_settling = lo > 0 ? s.settling_time * wn / lo : std::numeric_limits<double>::infinity();
  if (out.peak_torque_bound > s.torque_limit)
    out.warnings.push_back("the peak torque bound " + number(out.peak_torque_bound) + " N m exceeds the limit " +
                           number(s.torque_limit) +
                           " N m: the torque saturates at large errors (the Monte Carlo check runs with it); "
                           "a settling time of " +
                           number(out.torque_limited_settling) + " s keeps the bound within the limit");
  return out;
}

}  // namespace kanedyn::attitude
