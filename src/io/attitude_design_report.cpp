#include "kanedyn/io/attitude_design_report.hpp"

#include <cmath>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace kanedyn::io {

using nlohmann::json;

namespace {
std::string g6(double v) {
  std::ostringstream os;
  os << std::setprecision(6) << v;
  return os.str();
}
json gains_json(const attitude::VelocityFreePiBounded& g) {
  return {{"kp", g.kp}, {"kd", g.kd}, {"ki", g.ki}, {"a", g.a}, {"b", g.b}, {"xi_max", g.xi_max}};
}
}  // namespace

json design_json(const attitude::DesignSpec& s, const attitude::Design& d,
                 const std::optional<attitude::DesignCheck>& check) {
  json out{
      {"name", s.name},
      {"spec",
       {{"principal_moments", {s.principal_moments[0], s.principal_moments[1]}},
        {"disturbance", s.disturbance},
        {"torque_limit", s.torque_limit},
        {"settling_time", s.settling_time > 0 ? json(s.settling_time) : json(nullptr)},
        {"pd", s.pd ? json{{"kp", s.pd->kp}, {"kd", s.pd->kd}, {"a", s.pd->a}, {"b", s.pd->b}} : json(nullptr)},
        {"margin", s.margin},
        {"damping", s.damping},
        {"filter_ratio", s.filter_ratio},
        {"rates", s.max_rate}}},
      {"type", "velocity-free-pi-bounded"},
      {"gains", gains_json(d.law)},
      {"omega_n", d.omega_n},
      {"inertia_bound", d.inertia_bound},
      {"margin", s.principal_moments[1] / d.inertia_bound},
      {"ki_max", d.ki_max},
      {"ki_max_bisection", d.ki_max_bisection},
      {"slowest_time_constant", d.slowest_time_constant},
      {"slowest_at", d.slowest_at},
      {"disturbance_norm", d.disturbance_norm},
      {"integral_torque", d.integral_torque},
      {"proportional_room", d.law.kp - d.disturbance_norm},
      {"peak_torque_bound", d.peak_torque_bound},
      {"torque_limited_settling_time",
       std::isfinite(d.torque_limited_settling) ? json(d.torque_limited_settling) : json(nullptr)},
      {"settling_time", d.settling_time},
      {"warnings", d.warnings},
      {"check", nullptr},
  };
  if (check) {
    const attitude::MonteCarloStats& st = check->stats;
    out["check"] = {{"runs", st.runs},
                    {"seed", check->cases.seed},
                    {"duration", check->integrator.duration},
                    {"step", check->integrator.step},
                    {"converged", st.converged},
                    {"settled_within_settling_time", check->settled_in_time},
                    {"settling_time",
                     {{"mean", st.settling_mean ? json(*st.settling_mean) : json(nullptr)},
                      {"max", st.settling_max ? json(*st.settling_max) : json(nullptr)}}},
                    {"steady_state_error_deg_max", st.error_max_deg},
                    {"peak_torque_max", st.peak_torque_max},
                    {"passed", check->passed}};
  }
  return out;
}

void print_design(std::ostream& os, const attitude::DesignSpec& s, const attitude::Design& d,
                  const std::optional<attitude::DesignCheck>& check) {
  const attitude::VelocityFreePiBounded& g = d.law;
  os << "Design: " << (s.name.empty() ? s.file : s.name) << "\n"
     << "  spec: principal moments in [" << g6(s.principal_moments[0]) << ", " << g6(s.principal_moments[1])
     << "] kg m^2, |d_i| <= " << g6(s.disturbance) << " N m, |u_i| <= " << g6(s.torque_limit) << " N m, settling "
     << g6(d.settling_time) << " s to " << s.settling.angle_deg << " deg"
     << (s.settling_time > 0 ? "" : " (estimated: ln(pi / band) slowest time constants)") << ", margin " << g6(s.margin)
     << " (largest moment / J_max)" << (s.pd ? "; PD part given" : "") << "\n\n"
     << "  - {name: design, type: velocity-free-pi-bounded, kp: " << g6(g.kp) << ", kd: " << g6(g.kd)
     << ", ki: " << g6(g.ki) << ", a: " << g6(g.a) << ", b: " << g6(g.b) << ", xi_max: " << g6(g.xi_max) << "}\n\n";
  if (!s.pd)
    os << "  natural frequency omega_n        " << g6(d.omega_n) << " rad/s (damping " << s.damping
       << ", filter a = " << s.filter_ratio << " omega_n, b = a)\n";
  os << "  inertia bound J_max              " << g6(d.inertia_bound)
     << " kg m^2; largest moment / J_max = " << g6(s.principal_moments[1] / d.inertia_bound) << "\n"
     << "  ki_max at the largest moment     " << g6(d.ki_max) << " (closed form), " << g6(d.ki_max_bisection)
     << " (eigenvalue bisection); ki = " << g6(g.ki) << "\n"
     << "  slowest time constant            " << g6(d.slowest_time_constant) << " s (at principal moment "
     << g6(d.slowest_at) << " kg m^2)\n"
     << "  integral torque ki xi_max        " << g6(d.integral_torque) << " N m, within (2|d|max, kp - |d|max) = ("
     << g6(2 * d.disturbance_norm) << ", " << g6(g.kp - d.disturbance_norm) << ")\n"
     << "  peak torque bound                " << g6(d.peak_torque_bound) << " N m (limit " << g6(s.torque_limit) << ")";
  if (std::isfinite(d.torque_limited_settling))
    os << "; within the limit from settling time " << g6(d.torque_limited_settling) << " s";
  os << "\n";
  for (const auto& w : d.warnings) os << "  warning: " << w << "\n";
  if (!check) return;
  const attitude::MonteCarloStats& st = check->stats;
  os << "\nMonte Carlo check: " << st.runs << " cases, seed " << check->cases.seed << ", "
     << g6(check->integrator.duration) << " s of RK4 at " << g6(check->integrator.step)
     << " s, saturation at the torque limit\n"
     << "  settled                          " << st.converged << "/" << st.runs << " (" << check->settled_in_time
     << " within " << g6(d.settling_time) << " s)\n"
     << "  settling mean / max              " << (st.settling_mean ? g6(*st.settling_mean) : "-") << " / "
     << (st.settling_max ? g6(*st.settling_max) : "-") << " s\n"
     << "  steady error max (settled)       " << g6(st.error_max_deg) << " deg\n"
     << "  peak |u_i|                       " << g6(st.peak_torque_max) << " N m\n"
     << "  check                            " << (check->passed ? "passed" : "FAILED")
     << " (>= 99 % settled, steady error below band / 100)\n";
}

}  // namespace kanedyn::io
