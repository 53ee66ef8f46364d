#include "kanedyn/api/checks.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/model/validate.hpp"

#include <sstream>

namespace kanedyn {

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

std::optional<std::string> missing_speeds_warning(const CompiledModel& model) {
  const model::Description& d = model.description();
  if (!d.state || !d.state->speeds.empty() || d.speed_names.empty()) return std::nullopt;
  return d.state->where.str() + ": the state gives no speeds, so every speed starts at 0 (write state: speeds: {" +
         d.speed_names.front() + ": ...} to set them, or {" + d.speed_names.front() + ": 0} to say so)";
}

}  // namespace kanedyn
