#include "kanedyn/io/attitude_report.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/io/plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>

namespace kanedyn::io {

using attitude::has_integral;
using attitude::inertia_bound_formula;
using attitude::IntegratorOptions;
using attitude::Linearization;
using attitude::Mode;
using attitude::MonteCarloSpec;
using attitude::MonteCarloStats;
using attitude::principal_angle;
using attitude::Quaternion;
using attitude::quaternion_of;
using attitude::Sample;
using attitude::Scenario;
using attitude::Study;
using attitude::type_name;
using attitude::VelocityFreePd;
using integrate::Method;
namespace slot = attitude::slot;
using nlohmann::json;

namespace {
constexpr double kDeg = 180 / std::numbers::pi;

json optional_number(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }
json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::setprecision(digits) << v;
  return os.str();
}
std::string complex_text(std::complex<double> l) {
  std::ostringstream os;
  os << std::setprecision(5) << l.real();
  if (l.imag() != 0) os << (l.imag() > 0 ? " + " : " - ") << std::abs(l.imag()) << "i";
  return os.str();
}
constexpr double kArcsec = 180 * 3600 / std::numbers::pi;
std::string sampling_text(const attitude::Sampling& s) {
  if (!s.sampled()) return "continuous controller";
  std::ostringstream os;
  os << "controller sampled at " << s.rate << " Hz (zero-order hold), attitude noise " << s.noise * kArcsec
     << " arcsec (1 sigma per axis)";
  return os.str();
}
json sampling_json(const attitude::Sampling& s) {
  if (!s.sampled()) return nullptr;
  return {{"rate", s.rate}, {"noise_arcsec", s.noise * kArcsec}, {"seed", s.seed}};
}
std::string limit_text(const Eigen::Vector3d& l) {  // one number when the axes agree
  if (l.minCoeff() == l.maxCoeff()) return fixed(l[0], 6);
  return "(" + fixed(l[0], 6) + ", " + fixed(l[1], 6) + ", " + fixed(l[2], 6) + ")";
}
std::string method_text(const IntegratorOptions& o) {
  std::ostringstream os;
  if (o.method == Method::rk4) os << "RK4, step " << o.step << " s";
  else os << "CVODE BDF, tolerance " << o.tolerance;
  os << ", " << o.duration << " s; " << sampling_text(o.sampling);
  return os.str();
}
// The sampled loop's analysis (null for continuous scenarios).
json sampled_json(const Study& st) {
  if (!st.sampled) return nullptr;
  const auto& iv = st.sampled_inertia_interval;
  return {{"spectral_radius", st.sampled->spectral_radius},
          {"stable", st.sampled->stable()},
          {"inertia_interval",
           iv ? json{{"lower", optional_number(iv->lower)}, {"upper", optional_number(iv->upper)}} : json(nullptr)},
          {"noise_rms_deg", optional_number(st.noise_rms_deg)}};
}
}  // namespace

json studies_json(const Scenario& sc, const std::vector<Study>& studies) {
  json runs = json::array();
  for (const Study& st : studies) {
    const Sample& last = st.run.samples.back();
    const Quaternion q = quaternion_of(last.s);
    json eig = json::array(), zeta = json::array(), tau = json::array();
    for (const Mode& m : st.linearization.modes) {
      eig.push_back({m.eigenvalue.real(), m.eigenvalue.imag()});
      zeta.push_back(m.damping_ratio);
      tau.push_back(finite_or_null(m.time_constant));
    }
    const std::optional<double> bound = st.inertia_bound;
    runs.push_back({
        {"name", st.name},
        {"type", type_name(st.law)},
        {"final",
         {{"time", last.t},
          {"quaternion", {q.eta, q.eps[0], q.eps[1], q.eps[2]}},
          {"rates", {last.s[slot::w], last.s[slot::w + 1], last.s[slot::w + 2]}}}},
        {"steady_state_error_deg", st.metrics.steady_state_error_deg},
        {"settling_time", optional_number(st.metrics.settling_time)},
        {"settling_threshold", {{"angle_deg", sc.settling.angle_deg}, {"rate", sc.settling.rate}}},
        {"peak_torque", st.metrics.peak_torque},
        {"control_effort", st.metrics.effort},
        {"angle_travelled_deg", st.metrics.angle_travelled_deg},
        {"inertia_bound", optional_number(bound)},
        {"inertia_bound_bisection", optional_number(st.inertia_bound_bisection)},
        {"lambda_max", sc.plant.body.lambda_max},
        {"within_inertia_bound", bound ? json(sc.plant.body.lambda_max < *bound) : json(nullptr)},
        {"lyapunov_nonincreasing", st.lyapunov ? json(st.lyapunov->nonincreasing) : json(nullptr)},
        {"eigenvalues", eig},
        {"damping_ratios", zeta},
        {"time_constants", tau},
        {"norm_drift", st.run.max_norm_drift},
        {"steps", st.run.steps},
        {"rhs_evaluations", st.run.rhs_evaluations},
        {"sampled", sampled_json(st)},
    });
  }
  return {{"scenario", sc.name}, {"sampling", sampling_json(sc.integrator.sampling)}, {"runs", runs}};
}

void print_studies(std::ostream& os, const Scenario& sc, const std::vector<Study>& studies) {
  os << "Scenario: " << (sc.name.empty() ? sc.file : sc.name) << "\n"
     << "  " << method_text(sc.integrator) << "; lambda_max(J) = " << fixed(sc.plant.body.lambda_max, 6)
     << " kg m^2; settled: within " << sc.settling.angle_deg
     << " deg of the final attitude and |w| <= " << sc.settling.rate << " rad/s\n\n";
  os << std::left << std::setw(12) << "controller" << std::setw(18) << "type" << std::right << std::setw(14)
     << "ss err [deg]" << std::setw(14) << "settling [s]" << std::setw(14) << "peak |u_i|" << std::setw(14)
     << "int |u| dt" << std::setw(14) << "J_max" << std::setw(10) << "V nonincr" << std::setw(12) << "|q| drift"
     << "\n";
  for (const Study& st : studies) {
    os << std::left << std::setw(12) << st.name << std::setw(18) << type_name(st.law) << std::right << std::setw(14)
       << fixed(st.metrics.steady_state_error_deg, 5) << std::setw(14)
       << (st.metrics.settling_time ? fixed(*st.metrics.settling_time, 5) : "not settled") << std::setw(14)
       << fixed(st.metrics.peak_torque, 5) << std::setw(14) << fixed(st.metrics.effort, 5) << std::setw(14)
       << (st.inertia_bound ? fixed(*st.inertia_bound, 6) : "none") << std::setw(10)
       << (st.lyapunov ? (st.lyapunov->nonincreasing ? "yes" : "NO") : "-") << std::setw(12)
       << fixed(st.run.max_norm_drift, 2) << "\n";
  }
  const bool has_vfpd =
      std::any_of(studies.begin(), studies.end(), [](const Study& st) { return st.lyapunov.has_value(); });
  if (has_vfpd && !(sc.plant.disturbance.is_constant() && sc.plant.disturbance.constant.isZero()))
    os << "(V nonincr: V is a Lyapunov function of the velocity-free PD only for d = 0; with this disturbance it need not decrease)\n";
  for (const Study& st : studies) {
    const Linearization& lin = st.linearization;
    os << "\nLinearization of '" << st.name << "' at rest (" << lin.A.rows()
       << " states): " << (lin.stable() ? "stable" : "UNSTABLE") << ", spectral abscissa "
       << fixed(lin.spectral_abscissa, 5);
    if (st.inertia_bound)
      os << "; J_max = " << fixed(*st.inertia_bound, 8) << " kg m^2 (formula), "
         << (st.inertia_bound_bisection ? fixed(*st.inertia_bound_bisection, 8) : "none") << " (eigenvalue bisection)";
    else os << "; stable for every inertia";
    if (st.sampled) {
      const auto& iv = st.sampled_inertia_interval;
      os << "\n  sampled loop (ZOH): spectral radius " << fixed(st.sampled->spectral_radius, 8) << " ("
         << (st.sampled->stable() ? "stable" : "UNSTABLE") << ")";
      if (iv)
        os << ", stable for lambda_max in (" << (iv->lower ? fixed(*iv->lower, 8) : "0") << ", "
           << (iv->upper ? fixed(*iv->upper, 8) : "inf") << ") kg m^2";
      if (st.noise_rms_deg)
        os << "; sensor noise leaves " << fixed(*st.noise_rms_deg * 3600, 4) << " arcsec RMS of attitude error";
    }
    os << "\n  " << std::left << std::setw(30) << "eigenvalue [1/s]" << std::right << std::setw(10) << "damping"
       << std::setw(20) << "time constant [s]"
       << "\n";
    for (const Mode& m : lin.modes)
      os << "  " << std::left << std::setw(30) << complex_text(m.eigenvalue) << std::right << std::setw(10)
         << fixed(m.damping_ratio, 4) << std::setw(20) << fixed(m.time_constant, 5) << "\n";
  }
}

void write_csv(const std::string& path, const std::vector<Study>& studies) {
  std::ofstream out(path);
  if (!out) throw Error("cannot write CSV file '" + path + "'");
  out << "controller,t,eta,eps1,eps2,eps3,w1,w2,w3,x1,x2,x3,xi1,xi2,xi3,u1,u2,u3,angle_deg,V\n"
      << std::setprecision(12);
  for (const Study& st : studies) {
    const auto* vfpd = std::get_if<VelocityFreePd>(&st.law);
    for (std::size_t k = 0; k < st.run.samples.size(); ++k) {
      const Sample& s = st.run.samples[k];
      out << csv_field(st.name) << "," << s.t;
      for (int i = 0; i < 13; ++i) out << "," << s.s[i];
      out << "," << s.u_B[0] << "," << s.u_B[1] << "," << s.u_B[2] << "," << principal_angle(quaternion_of(s.s)) * kDeg
          << ",";
      if (vfpd && st.lyapunov) out << st.lyapunov->V[k];
      out << "\n";
    }
  }
  out.close();  // a full device fails only once the buffer is written
  if (!out) throw Error("--csv: writing '" + path + "' failed (device full or not writable)");
}

void plot_studies(const std::string& path, const Scenario& sc, const std::vector<Study>& studies) {
  io::Figure fig;
  fig.title = sc.name.empty() ? sc.file : sc.name;
  fig.columns = 2;
  io::Panel angle{"principal angle 2 acos|eta|", "t [s]", "angle [deg]", {}, io::PlotStyle::lines, true};
  io::Panel eps{"quaternion vector part", "t [s]", "epsilon", {}};
  io::Panel w{"angular velocity (body)", "t [s]", "omega [rad/s]", {}};
  io::Panel u{"control torque (body)", "t [s]", "u [N m]", {}};
  io::Panel V{
      "Lyapunov function of the velocity-free PD (d = 0 form)", "t [s]", "V [J]", {}, io::PlotStyle::lines, true};
  io::Panel xi{"integral state xi = int eps dt", "t [s]", "xi [s]", {}};
  const char* axis[] = {"1", "2", "3"};
  for (const Study& st : studies) {
    const auto& S = st.run.samples;
    auto series = [&](const std::string& label, auto&& f) {
      io::Series s{label, {}, {}};
      s.x.reserve(S.size());
      s.y.reserve(S.size());
      for (std::size_t k = 0; k < S.size(); ++k) {
        s.x.push_back(S[k].t);
        s.y.push_back(f(k));
      }
      return s;
    };
    angle.series.push_back(
        series(st.name, [&](std::size_t k) { return principal_angle(quaternion_of(S[k].s)) * kDeg; }));
    for (int i = 0; i < 3; ++i) {
      eps.series.push_back(series(st.name + " eps" + axis[i], [&](std::size_t k) { return S[k].s[slot::eps + i]; }));
      w.series.push_back(series(st.name + " w" + axis[i], [&](std::size_t k) { return S[k].s[slot::w + i]; }));
      u.series.push_back(series(st.name + " u" + axis[i], [&](std::size_t k) { return S[k].u_B[i]; }));
      if (has_integral(st.law))
        xi.series.push_back(series(st.name + " xi" + axis[i], [&](std::size_t k) { return S[k].s[slot::xi + i]; }));
    }
    if (st.lyapunov) V.series.push_back(series(st.name, [&](std::size_t k) { return st.lyapunov->V[k]; }));
  }
  fig.panels = {angle, eps, w, u, V, xi};
  io::write_plot(fig, path);
}

json monte_carlo_json(const MonteCarloSummary& summary) {
  const MonteCarloSpec& spec = summary.spec;
  const MonteCarloConditions& conditions = summary.conditions;
  json laws = json::array();
  for (const auto& r : summary.reports) {
    const MonteCarloStats& s = r.stats;
    laws.push_back(
        {{"name", r.name},
         {"type", type_name(r.law)},
         {"inertia_bound", optional_number(inertia_bound_formula(r.law))},
         {"runs", s.runs},
         {"converged", s.converged},
         {"convergence_rate", s.runs ? double(s.converged) / double(s.runs) : 0.0},
         {"bound_violations", s.violations},
         {"converged_despite_violation", s.converged_despite_violation},
         {"steady_state_error_deg",
          {{"mean", s.error_mean_deg},
           {"median", s.error_median_deg},
           {"p95", s.error_p95_deg},
           {"max", s.error_max_deg}}},
         {"settling_time", {{"mean", optional_number(s.settling_mean)}, {"max", optional_number(s.settling_max)}}},
         {"peak_torque_max", s.peak_torque_max},
         {"unwinding",
          {{"started_negative", s.started_negative},
           {"unwound", s.unwound},
           {"travelled_max_deg", s.travelled_max_deg}}}});
  }
  return {{"monte_carlo",
           {{"runs", spec.runs},
            {"seed", spec.seed},
            {"principal_moments", {spec.principal_moments[0], spec.principal_moments[1]}},
            {"max_rate", spec.max_rate},
            {"max_disturbance", spec.max_disturbance},
            {"sampling", sampling_json(conditions.sampling)},
            {"torque_limit", conditions.torque_limit_B
                                 ? json{(*conditions.torque_limit_B)[0], (*conditions.torque_limit_B)[1],
                                        (*conditions.torque_limit_B)[2]}
                                 : json(nullptr)},
            {"controllers", laws}}}};
}

void print_monte_carlo(std::ostream& os, const MonteCarloSummary& summary) {
  const MonteCarloSpec& spec = summary.spec;
  const MonteCarloConditions& conditions = summary.conditions;
  os << "Monte Carlo: " << spec.runs << " runs, seed " << spec.seed << "; principal moments uniform in ["
     << spec.principal_moments[0] << ", " << spec.principal_moments[1]
     << "] kg m^2 with random axes; attitude uniform on SO(3); "
     << "rates uniform in +-" << spec.max_rate << " rad/s; constant disturbance uniform in +-" << spec.max_disturbance
     << " N m per axis; " << sampling_text(conditions.sampling) << "; torque "
     << (conditions.torque_limit_B ? "saturated at +-" + limit_text(*conditions.torque_limit_B) + " N m"
                                   : std::string("unsaturated"))
     << "\n\n";
  os << std::left << std::setw(12) << "controller" << std::right << std::setw(11) << "converged" << std::setw(12)
     << "J_max" << std::setw(12) << "violations" << std::setw(16) << "err mean [deg]" << std::setw(15)
     << "err p95 [deg]" << std::setw(15) << "err max [deg]" << std::setw(15) << "settle mean" << std::setw(14)
     << "settle max" << std::setw(14) << "peak |u_i|" << std::setw(16) << "unwound/eta0<0" << std::setw(16)
     << "max turn [deg]"
     << "\n";
  for (const auto& r : summary.reports) {
    const MonteCarloStats& s = r.stats;
    const auto bound = inertia_bound_formula(r.law);
    os << std::left << std::setw(12) << r.name << std::right << std::setw(11)
       << (std::to_string(s.converged) + "/" + std::to_string(s.runs)) << std::setw(12)
       << (bound ? fixed(*bound, 6) : "none") << std::setw(12) << s.violations << std::setw(16)
       << fixed(s.error_mean_deg, 4) << std::setw(15) << fixed(s.error_p95_deg, 4) << std::setw(15)
       << fixed(s.error_max_deg, 4) << std::setw(15) << (s.settling_mean ? fixed(*s.settling_mean, 5) : "-")
       << std::setw(14) << (s.settling_max ? fixed(*s.settling_max, 5) : "-") << std::setw(14)
       << fixed(s.peak_torque_max, 4) << std::setw(16)
       << (std::to_string(s.unwound) + "/" + std::to_string(s.started_negative)) << std::setw(16)
       << fixed(s.travelled_max_deg, 4) << "\n";
  }
  os << "(error statistics over converged runs; 'violations' counts cases with lambda_max(J) >= J_max; "
        "'unwound': converged runs from eta(0) < 0 that turned more than 180 deg, 'max turn' the largest such turn)\n";
}

void plot_monte_carlo(const std::string& path, const std::vector<MonteCarloReport>& reports) {
  io::Figure fig;
  fig.title = "Monte Carlo";
  fig.columns = 2;
  io::Panel hist{"final attitude error (converged runs)", "log10(error [deg])", "runs", {}, io::PlotStyle::boxes};
  io::Panel scatter{"final error against the largest principal moment",
                    "lambda_max(J) [kg m^2]",
                    "final error [deg]",
                    {},
                    io::PlotStyle::points,
                    true};
  for (const auto& r : reports) {
    std::vector<double> logs;
    io::Series pts{r.name, {}, {}};
    for (const auto& s : r.samples) {
      if (s.metrics.converged()) logs.push_back(std::log10(std::max(s.metrics.steady_state_error_deg, 1e-12)));
      pts.x.push_back(s.lambda_max);
      pts.y.push_back(std::max(s.metrics.steady_state_error_deg, 1e-12));
    }
    hist.series.push_back(io::histogram(r.name, logs, 40, -12, 3));
    scatter.series.push_back(pts);
    if (const auto bound = inertia_bound_formula(r.law))
      scatter.series.push_back({r.name + " J_max", {*bound, *bound}, {1e-12, 180}});
  }
  fig.panels = {hist, scatter};
  io::write_plot(fig, path);
}

}  // namespace kanedyn::io
