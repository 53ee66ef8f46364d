#include "kanedyn/sensitivity/move.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"

namespace kanedyn::sensitivity {

void move_state(const kane::System& s, kane::Workspace& ws, kane::State& st, const Tangents& t,
                std::span<const Variable> vars, std::span<const double> values) {
  KANEDYN_THROW_UNLESS(vars.size() == values.size(), vars.size(), " variables, ", values.size(), " values");
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const auto at = static_cast<Eigen::Index>(vars[i].index);
    switch (vars[i].kind) {
      case VariableKind::speed_before: st.u[at] = values[i]; break;
      case VariableKind::coordinate: st.q[at] = values[i]; break;
      case VariableKind::parameter: st.parameters[at] = values[i]; break;
      default: throw Error("'" + vars[i].name + "' belongs to the impulse problem, not to the state; it cannot be moved here");
    }
  }
  if (!t.solved().empty()) kane::solve_configuration(s, ws, st, t.solved());
  if (s.num_constraints() == 0) return;
  kane::evaluate_kinematics(s, ws, st);
  kane::partition_constraints(s, ws);
  kane::complete_dependent_speeds(s, ws, st.u);
}

}  // namespace kanedyn::sensitivity
