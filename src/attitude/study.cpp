#include "kanedyn/attitude/study.hpp"

#include <numbers>

namespace kanedyn::attitude {

bool outside_inertia_bound(const RigidBody& body, const Controller& law) {
  const std::optional<double> bound = inertia_bound_formula(law);
  return bound && body.lambda_max >= *bound;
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
