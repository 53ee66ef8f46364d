#include "kanedyn/api/checks.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/model/validate.hpp"

#include <cmath>
#include <sstream>

namespace kanedyn {

namespace {
[[noreturn]] void fail(const std::string& name, double value, const std::string& where) {
  std::ostringstream os;
  os << "the result is not finite: " << name << " = " << value << (where.empty() ? "" : " " + where)
     << "; values this large overflow the solve: use smaller ones, or other units";
  throw Error(os.str());
}

void require_finite(const Eigen::MatrixXd& values, const std::string& what, const std::vector<std::string>& rows,
                    const std::vector<std::string>& columns) {
  for (Eigen::Index i = 0; i < values.rows(); ++i)
    for (Eigen::Index j = 0; j < values.cols(); ++j)
      if (!std::isfinite(values(i, j)))
        fail(what + " d " + rows[static_cast<std::size_t>(i)] + " / d " + columns[static_cast<std::size_t>(j)],
             values(i, j), "");
}
}  // namespace

void require_finite(const kane::System& system, const impulse::Problem& problem, const impulse::Result& r,
                    const std::string& where) {
  const auto& d = system.description();
  for (Eigen::Index i = 0; i < r.u_after.size(); ++i)
    if (!std::isfinite(r.u_after[i]))
      fail("speed " + d.speed_names[static_cast<std::size_t>(i)] + " after", r.u_after[i], where);
  for (Eigen::Index i = 0; i < r.impulses.size(); ++i)
    if (!std::isfinite(r.impulses[i]))
      fail("impulse of " + problem.impacts()[static_cast<std::size_t>(i)].name, r.impulses[i], where);
  for (Eigen::Index i = 0; i < r.constraint_impulses.size(); ++i)
    if (!std::isfinite(r.constraint_impulses[i]))
      fail("constraint impulse " + problem.after().row_names[system.num_constraints() + static_cast<std::size_t>(i)],
           r.constraint_impulses[i], where);
  if (!std::isfinite(r.kinetic_energy_before)) fail("kinetic energy before", r.kinetic_energy_before, where);
  if (!std::isfinite(r.kinetic_energy_after)) fail("kinetic energy after", r.kinetic_energy_after, where);
}

void require_finite(const kane::System& system, const impulse::Problem& problem, const sensitivity::SweepResult& r,
                    const std::string& option) {
  for (Eigen::Index i = 0; i < r.values.size(); ++i) {
    impulse::Result point;
    point.u_after = r.u_after.row(i).transpose();
    point.impulses = r.impulses.row(i).transpose();
    point.kinetic_energy_before = r.energy(i, 0);
    point.kinetic_energy_after = r.energy(i, 1);
    std::ostringstream where;
    where << "at " << option << " " << r.variable.name << " = " << r.values[i];
    require_finite(system, problem, point, where.str());
  }
}

void require_finite(const kane::System& system, const impulse::Problem& problem, const sensitivity::Jacobians& J,
                    const std::vector<sensitivity::Variable>& variables) {
  require_finite(system, problem, J.result);
  std::vector<std::string> columns, impacts;
  for (const auto& v : variables) columns.push_back(v.name);
  for (const auto& im : problem.impacts()) impacts.push_back(im.name);
  require_finite(J.d_speeds_after, "derivative", system.description().speed_names, columns);
  require_finite(J.d_impulses, "derivative", impacts, columns);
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

}  // namespace kanedyn
