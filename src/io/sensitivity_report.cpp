#include "kanedyn/io/sensitivity_report.hpp"
#include "kanedyn/model/description.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>

namespace kanedyn::io {

using Eigen::Index;

nlohmann::json jacobians_json(const kane::System& system, const impulse::Problem& problem,
                              const std::vector<sensitivity::Variable>& vars, const sensitivity::Jacobians& J) {
  const auto& speeds = system.description().speed_names;
  const auto& impacts = problem.impacts();
  auto row = [&](auto value) {
    nlohmann::json r = nlohmann::json::object();
    for (std::size_t j = 0; j < vars.size(); ++j) r[vars[j].name] = value(static_cast<Index>(j)) + 0.0;  // no -0
    return r;
  };
  nlohmann::json out;
  out["d_speeds_after"] = nlohmann::json::object();
  for (std::size_t r = 0; r < speeds.size(); ++r)
    out["d_speeds_after"][speeds[r]] = row([&](Index j) { return J.d_speeds_after(static_cast<Index>(r), j); });
  out["d_impulses"] = nlohmann::json::object();
  for (std::size_t c = 0; c < impacts.size(); ++c)
    out["d_impulses"][impacts[c].name] = row([&](Index j) { return J.d_impulses(static_cast<Index>(c), j); });
  out["d_kinetic_energy_before"] = row([&](Index j) { return J.d_kinetic_energy_before[j]; });
  out["d_kinetic_energy_after"] = row([&](Index j) { return J.d_kinetic_energy_after[j]; });
  return out;
}

void print_jacobians(std::ostream& os, const kane::System& system, const impulse::Problem& problem,
                     const std::vector<sensitivity::Variable>& vars, const sensitivity::Jacobians& J) {
  const auto& speeds = system.description().speed_names;
  const auto& impacts = problem.impacts();
  os << "Jacobians of the impulse problem of " << system.description().name << "\n"
     << "(rows: quantities after the instant; columns: variables; dependent coordinates follow the holonomic\n"
     << " constraints, dependent speeds before follow the constraints in force before the instant)\n\n";
  os << std::setw(14) << "";
  for (const auto& v : vars) os << std::setw(std::max<int>(14, static_cast<int>(v.name.size()) + 2)) << v.name;
  os << "\n" << std::setprecision(6);
  auto print = [&](const std::string& label, auto value) {
    os << std::setw(14) << label;
    for (std::size_t j = 0; j < vars.size(); ++j)
      os << std::setw(std::max<int>(14, static_cast<int>(vars[j].name.size()) + 2))
         << value(static_cast<Index>(j)) + 0.0;
    os << "\n";
  };
  for (std::size_t r = 0; r < speeds.size(); ++r)
    print(speeds[r] + " after", [&](Index j) { return J.d_speeds_after(static_cast<Index>(r), j); });
  for (std::size_t c = 0; c < impacts.size(); ++c)
    print(impacts[c].name, [&](Index j) { return J.d_impulses(static_cast<Index>(c), j); });
  print("KE after", [&](Index j) { return J.d_kinetic_energy_after[j]; });
  print("KE lost", [&](Index j) { return J.d_kinetic_energy_before[j] - J.d_kinetic_energy_after[j]; });
}

}  // namespace kanedyn::io
