#include "kanedyn/io/impulse_report.hpp"

#include "json_matrix.hpp"
#include "kanedyn/model/description.hpp"
#include "table_number.hpp"

#include <iomanip>

namespace kanedyn::io {

using Eigen::Index;

double condition_number(const Eigen::MatrixXd& M) {
  if (M.size() == 0) return 1.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(M);
  const auto& s = svd.singularValues();
  return s[s.size() - 1] > 0 ? s[0] / s[s.size() - 1] : INFINITY;
}

nlohmann::json impulse_json(const kane::System& s, const kane::State& st, const impulse::Problem& p,
                            const impulse::Result& r) {
  const auto& d = s.description();
  nlohmann::json j;
  j["model"] = d.name;
  j["method"] = impulse::method_name(r.method);
  j["time"] = st.t;
  nlohmann::json q = nlohmann::json::object(), ub = nlohmann::json::object(), ua = nlohmann::json::object();
  for (std::size_t i = 0; i < s.nq(); ++i) q[d.coordinate_names[i]] = st.q[static_cast<Index>(i)];
  for (std::size_t i = 0; i < s.nu(); ++i) {
    ub[d.speed_names[i]] = r.u_before[static_cast<Index>(i)] + 0.0;  // no -0
    ua[d.speed_names[i]] = r.u_after[static_cast<Index>(i)];
  }
  j["coordinates"] = q;
  j["speeds_before"] = ub;
  j["speeds_after"] = ua;
  nlohmann::json imp = nlohmann::json::object();
  for (std::size_t c = 0; c < p.impacts().size(); ++c) imp[p.impacts()[c].name] = r.impulses[static_cast<Index>(c)];
  j["impulses"] = imp;
  nlohmann::json laws = nlohmann::json::object();
  for (std::size_t c = 0; c < p.impacts().size(); ++c)
    laws[p.impacts()[c].name] = {{"law", impulse::law_name(p.impacts()[c].law)},
                                 {"restitution", r.restitution[static_cast<Index>(c)]}};
  j["impact_laws"] = laws;
  nlohmann::json ci = nlohmann::json::object();
  for (std::size_t c = 0; c < p.num_activated(); ++c)
    ci[p.after().row_names[s.num_constraints() + c]] = r.constraint_impulses[static_cast<Index>(c)];
  j["constraint_impulses"] = ci;
  j["kinetic_energy"] = {{"before", r.kinetic_energy_before},
                         {"after", r.kinetic_energy_after},
                         {"lost", r.kinetic_energy_before - r.kinetic_energy_after}};
  // JSON objects list their keys sorted; T's columns follow the model's speeds: order (minimal:
  // the independent speeds after the instant).
  std::vector<std::string> columns = d.speed_names;
  if (r.method == impulse::Method::minimal) {
    columns.clear();
    for (std::size_t i : p.after().independent) columns.push_back(d.speed_names[i]);
  }
  j["T_columns"] = columns;
  j["T"] = detail::matrix_json(r.T);
  j["E"] = std::vector<double>(r.E.data(), r.E.data() + r.E.size());
  j["T_condition"] = condition_number(r.T);
  j["constraint_residual"] = r.constraint_residual;
  j["warnings"] = r.warnings;
  return j;
}

void print_impulse_table(std::ostream& os, const kane::System& s, const kane::State& st, const impulse::Problem& p,
                         const impulse::Result& r) {
  const auto& d = s.description();
  const bool minimal = r.method == impulse::Method::minimal;
  os << d.name << "\n";
  os << "method: " << (minimal ? "minimal (nonholonomic partial velocities)" : "nonminimal, T u(t2) = E (Eq. 29-32)")
     << "\n\n";
  os << std::fixed << std::setprecision(7);
  os << "configuration (t = " << st.t << ")\n";
  for (std::size_t i = 0; i < s.nq(); ++i)
    os << "  " << std::left << std::setw(12) << d.coordinate_names[i] << std::right << std::setw(14)
       << detail::table_number(st.q[static_cast<Index>(i)], 14, 7) << "\n";
  os << "\n  " << std::left << std::setw(12) << "speed" << std::right << std::setw(14) << "before" << std::setw(14)
     << "after"
     << "   \n";
  for (std::size_t i = 0; i < s.nu(); ++i) {
    const bool dep = std::find(p.after().dependent.begin(), p.after().dependent.end(), i) != p.after().dependent.end();
    os << "  " << std::left << std::setw(12) << d.speed_names[i] << std::right << std::setw(14)
       << detail::table_number(r.u_before[static_cast<Index>(i)] + 0.0, 14, 7) << std::setw(14)  // + 0.0: no -0
       << detail::table_number(r.u_after[static_cast<Index>(i)] + 0.0, 14, 7) << (dep ? "   dependent" : "") << "\n";
  }
  if (!p.impacts().empty()) {
    os << "\n  impact impulses (compressive >= 0)\n";
    for (std::size_t c = 0; c < p.impacts().size(); ++c)
      os << "  " << std::left << std::setw(12) << p.impacts()[c].name << std::right << std::setw(14)
         << detail::table_number(r.impulses[static_cast<Index>(c)], 14, 7) << "   e = " << std::setprecision(3)
         << r.restitution[static_cast<Index>(c)] << std::setprecision(7) << "\n";
  }
  if (p.num_activated() > 0) {
    os << "\n  constraint impulses (activated)\n";
    for (std::size_t c = 0; c < p.num_activated(); ++c)
      os << "  " << std::left << std::setw(12) << p.after().row_names[s.num_constraints() + c] << std::right
         << std::setw(14) << detail::table_number(r.constraint_impulses[static_cast<Index>(c)], 14, 7) << "\n";
  }
  os << "\n  kinetic energy  before " << r.kinetic_energy_before << "   after " << r.kinetic_energy_after << "   lost "
     << r.kinetic_energy_before - r.kinetic_energy_after << "\n";
  os << std::scientific << std::setprecision(2);
  os << "  constraint residual after " << r.constraint_residual << "   cond(" << (minimal ? "Q~" : "T") << ") "
     << condition_number(r.T) << "\n\n";
  os << std::fixed << std::setprecision(7);
  os << (minimal ? "Q~ (rows/columns: independent speeds)"
                 : "T (columns: speeds in order; rows: constraints, then independent speeds)")
     << " and " << (minimal ? "its right-hand side" : "E") << "\n";
  for (Index i = 0; i < r.T.rows(); ++i) {
    os << "  [";
    for (Index jj = 0; jj < r.T.cols(); ++jj) os << std::setw(12) << detail::table_number(r.T(i, jj), 12, 7);
    os << " ]  " << std::setw(12) << detail::table_number(r.E[i], 12, 7) << "\n";
  }
  for (const auto& w : r.warnings) os << "\nwarning: " << w << "\n";
}

}  // namespace kanedyn::io
