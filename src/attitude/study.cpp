#include "kanedyn/attitude/study.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

namespace kanedyn::attitude {

bool outside_inertia_bound(const RigidBody& body, const Controller& law) {
  const std::optional<double> bound = inertia_bound_formula(law);
  return bound && body.lambda_max >= *bound;
}

namespace {
std::string controller_label(const ControllerSpec& c) {
  return "controller '" + c.name + "' (" + type_name(c.law) + ")";
}

// Law 5 cancels a constant disturbance only while ξ* = d / ki stays in its exact-PI ball
// |ξ| ≤ ξ₀ = xi_max / 2; beyond it the projection bounds ki |ξ| below |d| and an error remains.
std::optional<std::string> bounded_integrator_warning(const ControllerSpec& c, double disturbance_norm,
                                                      const char* which) {
  const auto* g = std::get_if<VelocityFreePiBounded>(&c.law);
  if (!g) return std::nullopt;
  const double cancellable = g->ki * kBoundedIntegratorInner * g->xi_max;
  if (disturbance_norm < cancellable) return std::nullopt;
  std::ostringstream w;
  w << controller_label(c) << ": " << which << " |d| = " << disturbance_norm
    << " N m is not below ki xi_max / 2 = " << cancellable
    << " N m; the bounded integrator cannot cancel it (raise xi_max, keeping ki xi_max < kp - |d|)";
  return w.str();
}
}  // namespace

std::vector<std::string> study_warnings(const Scenario& sc, const ControllerSpec& c) {
  std::vector<std::string> warnings;
  if (outside_inertia_bound(sc.plant.body, c.law)) {
    std::ostringstream w;
    w << controller_label(c) << ": lambda_max(J) = " << sc.plant.body.lambda_max
      << " kg m^2 is not below its inertia bound J_max = " << *inertia_bound_formula(c.law)
      << " kg m^2; the linearized closed loop is unstable (integral action bounds the admissible inertia)";
    warnings.push_back(w.str());
  }
  if (sc.plant.disturbance.is_constant())
    if (auto w = bounded_integrator_warning(c, sc.plant.disturbance.constant.norm(), "the constant disturbance"))
      warnings.push_back(*w);
  return warnings;
}

std::vector<std::string> monte_carlo_warnings(const Scenario& sc, const ControllerSpec& c) {
  std::vector<std::string> warnings;
  const double largest_moment = sc.monte_carlo.principal_moments[1];
  if (const auto bound = inertia_bound_formula(c.law); bound && largest_moment >= *bound) {
    std::ostringstream w;
    w << controller_label(c) << ": the sampled principal moments reach " << largest_moment
      << " kg m^2, beyond its inertia bound J_max = " << *bound << " kg m^2; those cases are expected to diverge";
    warnings.push_back(w.str());
  }
  if (auto w = bounded_integrator_warning(c, std::sqrt(3.0) * sc.monte_carlo.max_disturbance,
                                          "the largest sampled disturbance"))
    warnings.push_back(*w);
  return warnings;
}

Study run_study(const Scenario& sc, const ControllerSpec& spec) {
  Study st{spec.name,
           spec.law,
           {},
           {},
           linearize(sc.plant.body, spec.law),
           inertia_bound_formula(spec.law),
           inertia_bound_bisection(sc.plant.body.J_B, spec.law),
           std::nullopt};
  st.warnings = study_warnings(sc, spec);
  if (const Sampling& smp = sc.integrator.sampling; smp.sampled()) {
    st.sampled = linearize_sampled(sc.plant.body, spec.law, 1 / smp.rate);
    st.sampled_inertia_interval = sampled_inertia_interval(sc.plant.body.J_B, spec.law, 1 / smp.rate);
    if (st.sampled->stable() && smp.noise > 0)
      st.noise_rms_deg = noise_rms_angle(*st.sampled, smp.noise) * 180 / std::numbers::pi;
  }
  PlantWorkspace ws(sc.plant);
  st.run = simulate(sc.plant, spec.law, initial_state(spec.law, sc.q0_NB, sc.w0_NB_B), sc.integrator, ws);
  st.metrics = compute_metrics(st.run, sc.settling);
  if (const auto* g = std::get_if<VelocityFreePd>(&spec.law)) {
    const double V0 = lyapunov(sc.plant.body, *g, st.run.samples.front().s);
    st.lyapunov = check_lyapunov(sc.plant.body, *g, st.run, kLyapunovRelativeTolerance * V0);
  }
  return st;
}

}  // namespace kanedyn::attitude
