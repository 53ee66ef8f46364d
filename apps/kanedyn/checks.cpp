#include "checks.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/model/validate.hpp"

#include <cmath>
#include <iostream>
#include <sstream>

namespace kanedyn::app {

namespace {
[[noreturn]] void fail(const std::string& name, double value, const std::string& where,
                       const std::vector<std::string>& sets) {
  std::ostringstream os;
  os << "the result is not finite: " << name << " = " << value << (where.empty() ? "" : " " + where);
  if (!sets.empty()) {
    os << " (inputs given:";
    for (const auto& s : sets) os << " --set " << s;
    os << ")";
  }
  os << "; values this large overflow the solve: use smaller ones, or other units";
  throw Error(os.str());
}
}  // namespace

void require_finite(const kane::System& system, const impulse::Problem& problem, const impulse::Result& r,
                    const std::string& where, const std::vector<std::string>& sets) {
  const auto& d = system.description();
  for (Eigen::Index i = 0; i < r.u_after.size(); ++i)
    if (!std::isfinite(r.u_after[i]))
      fail("speed " + d.speed_names[static_cast<std::size_t>(i)] + " after", r.u_after[i], where, sets);
  for (Eigen::Index i = 0; i < r.impulses.size(); ++i)
    if (!std::isfinite(r.impulses[i]))
      fail("impulse of " + problem.impacts()[static_cast<std::size_t>(i)].name, r.impulses[i], where, sets);
  for (Eigen::Index i = 0; i < r.constraint_impulses.size(); ++i)
    if (!std::isfinite(r.constraint_impulses[i]))
      fail("constraint impulse " + problem.after().row_names[system.num_constraints() + static_cast<std::size_t>(i)],
           r.constraint_impulses[i], where, sets);
  if (!std::isfinite(r.kinetic_energy_before)) fail("kinetic energy before", r.kinetic_energy_before, where, sets);
  if (!std::isfinite(r.kinetic_energy_after)) fail("kinetic energy after", r.kinetic_energy_after, where, sets);
}

void require_finite(const Eigen::MatrixXd& values, const std::string& what, const std::vector<std::string>& rows,
                    const std::vector<std::string>& columns, const std::vector<std::string>& sets) {
  for (Eigen::Index i = 0; i < values.rows(); ++i)
    for (Eigen::Index j = 0; j < values.cols(); ++j)
      if (!std::isfinite(values(i, j)))
        fail(what + " d " + rows[static_cast<std::size_t>(i)] + " / d " + columns[static_cast<std::size_t>(j)],
             values(i, j), "", sets);
}

void require_physical(const kane::System& system, const Eigen::VectorXd& parameters,
                      const sensitivity::Variable& variable, const Eigen::VectorXd& values, const std::string& option) {
  if (variable.kind != sensitivity::VariableKind::parameter) return;
  std::vector<double> p(parameters.data(), parameters.data() + parameters.size());
  for (const double v : values) {
    p[variable.index] = v;
    if (const std::string problem = model::mass_properties_problem(system.description(), p); !problem.empty()) {
      std::ostringstream os;
      os << option << " " << variable.name << " = " << v << ": " << problem << "; keep the range of '" << variable.name
         << "' where the masses and inertias are physical";
      throw Error(os.str());
    }
  }
}

void warn_missing_speeds(const model::Description& d) {
  if (!d.state || !d.state->speeds.empty() || d.speed_names.empty()) return;
  std::cerr << "kanedyn: warning: " << d.state->where.str()
            << ": the state gives no speeds, so every speed starts at 0 (write state: speeds: {"
            << d.speed_names.front() << ": ...} to set them, or {" << d.speed_names.front() << ": 0} to say so)\n";
}

}  // namespace kanedyn::app
