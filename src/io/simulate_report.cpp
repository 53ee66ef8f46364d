#include "kanedyn/io/simulate_report.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/io/plot.hpp"
#include "kanedyn/suggest.hpp"

#include <iomanip>

namespace kanedyn::io {

namespace {
std::vector<std::string> columns(const dynamics::Equations& eq) {
  const model::Description& d = eq.system().description();
  std::vector<std::string> c{"t"};
  c.insert(c.end(), d.coordinate_names.begin(), d.coordinate_names.end());
  c.insert(c.end(), d.speed_names.begin(), d.speed_names.end());
  for (const char* n : {"energy", "residual_position", "residual_velocity"}) c.push_back(n);
  return c;
}

std::vector<double> row(const dynamics::Sample& s) {
  std::vector<double> r{s.t};
  r.insert(r.end(), s.q.data(), s.q.data() + s.q.size());
  r.insert(r.end(), s.u.data(), s.u.data() + s.u.size());
  r.push_back(s.energy);
  r.push_back(s.residual.position);
  r.push_back(s.residual.velocity);
  return r;
}

nlohmann::json named(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < names.size(); ++i) j[names[i]] = v[static_cast<Eigen::Index>(i)] + 0.0;  // no -0
  return j;
}
}  // namespace

nlohmann::json simulate_json(const dynamics::Equations& eq, const dynamics::Result& r) {
  const model::Description& d = eq.system().description();
  nlohmann::json j;
  j["model"] = d.name;
  static const char* methods[] = {"bdf", "adams", "rk4", "erk"};  // in the order of integrate::Method
  j["integrator"] = {{"method", methods[static_cast<int>(r.method)]},
                     {"rtol", eq.spec().rtol},
                     {"atol", eq.spec().atol},
                     {"steps", r.steps},
                     {"projections", r.projections}};
  j["final"] = {{"time", r.final.t},
                {"coordinates", named(d.coordinate_names, r.final.q)},
                {"speeds", named(d.speed_names, r.final.u)}};
  nlohmann::json events = nlohmann::json::array();
  for (const auto& e : r.events) {
    nlohmann::json ej = {{"name", e.name}, {"time", e.time}, {"kind", e.kind}};
    if (e.kind == "impact") ej["impulse"] = e.impulse;
    if (e.constraint_impulses.size() > 0) {
      nlohmann::json c = nlohmann::json::object();
      for (std::size_t i = 0; i < e.constraint_names.size(); ++i)
        c[e.constraint_names[i]] = e.constraint_impulses[static_cast<Eigen::Index>(i)];
      ej["constraint_impulses"] = c;
    }
    if (e.kind == "impact" || e.kind == "rest" || e.kind == "activate") {
      ej["speeds_before"] = named(d.speed_names, e.u_before);
      ej["speeds_after"] = named(d.speed_names, e.u_after);
      ej["energy_lost"] = e.energy_before - e.energy_after;
    }
    events.push_back(ej);
  }
  j["events"] = events;
  j["energy"] = {{"initial", r.energy_initial}, {"final", r.energy_final}};
  j["max_constraint_residual"] = r.max_constraint_residual;
  return j;
}

void write_csv(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& r) {
  const auto names = columns(eq);
  for (std::size_t i = 0; i < names.size(); ++i) os << (i ? "," : "") << csv_field(names[i]);
  os << "\n" << std::setprecision(17);
  for (const auto& s : r.samples) {
    const auto v = row(s);
    for (std::size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
    os << "\n";
  }
}

void print_event_log(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& r) {
  os << "events: " << r.events.size() << "\n";
  for (const auto& e : r.events) {
    os << "  t = " << std::setw(12) << std::setprecision(8) << e.time << "  " << std::setw(10) << std::left << e.kind
       << std::right << " " << e.name;
    if (e.kind == "impact") os << "  impulse " << e.impulse;
    for (std::size_t i = 0; i < e.constraint_names.size(); ++i)
      os << "  " << e.constraint_names[i] << " impulse " << e.constraint_impulses[static_cast<Eigen::Index>(i)];
    if (e.energy_before != e.energy_after) os << "  energy " << e.energy_before << " -> " << e.energy_after;
    os << "\n";
  }
}

void print_summary(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& result) {
  const auto j = simulate_json(eq, result);
  os << eq.system().description().name << "\n"
     << "  final time " << result.final.t << ", " << result.steps << " steps ("
     << j["integrator"]["method"].get<std::string>() << "), " << result.projections << " projections\n  energy "
     << result.energy_initial << " -> " << result.energy_final << "\n  max constraint residual "
     << result.max_constraint_residual << "\n  final coordinates " << j["final"]["coordinates"].dump()
     << "\n  final speeds " << j["final"]["speeds"].dump() << "\n";
  print_event_log(os, eq, result);
}

void plot_signals(const dynamics::Equations& eq, const dynamics::Result& r, const std::vector<std::string>& signals,
                  const std::string& output) {
  const auto names = columns(eq);
  std::vector<std::string> chosen = signals;
  if (chosen.empty()) chosen = eq.system().description().coordinate_names;
  Figure fig;
  fig.title = eq.system().description().name;
  for (const auto& name : chosen) {
    auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end() || it == names.begin())
      throw Error("--signals: no signal '" + name +
                  "' (expected a coordinate, a speed, energy, residual_position or residual_velocity)" +
                  did_you_mean(name, names));
    const std::size_t col = static_cast<std::size_t>(it - names.begin());
    Series s;
    s.label = name;
    for (const auto& smp : r.samples) {
      const auto v = row(smp);
      s.x.push_back(smp.t);
      s.y.push_back(v[col]);
    }
    Panel p;
    p.x_label = "t (s)";
    p.y_label = name;
    p.series.push_back(std::move(s));
    fig.panels.push_back(std::move(p));
  }
  write_plot(fig, output);
}

}  // namespace kanedyn::io
