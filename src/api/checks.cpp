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

}  // namespace kanedyn
