#include "kanedyn/sensitivity/move.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/constraints.hpp"

namespace kanedyn::sensitivity {

namespace {
double value_of(const kane::State& st, const Variable& v) {
  const auto i = static_cast<Eigen::Index>(v.index);
  return v.kind == VariableKind::coordinate ? st.q[i] : v.kind == VariableKind::parameter ? st.parameters[i] : st.u[i];
}

void set(kane::State& st, std::span<const Variable> vars, std::span<const double> values) {
  for (std::size_t i = 0; i < vars.size(); ++i) {
    const auto at = static_cast<Eigen::Index>(vars[i].index);
    switch (vars[i].kind) {
      case VariableKind::speed_before:
        st.u[at] = values[i];
        break;
      case VariableKind::coordinate:
        st.q[at] = values[i];
        break;
      case VariableKind::parameter:
        st.parameters[at] = values[i];
        break;
      default:
        throw Error("'" + vars[i].name + "' belongs to the impulse problem, not to the state; it cannot be moved here");
    }
  }
}

// Newton from the current solved coordinates; if it fails (the jump left the basin of this
// assembly), move to the midpoint first and continue from there: continuation on the branch
// (allocating only then).
void move(const kane::System& s, SensitivityWorkspace& ws, kane::State& st, const Tangents& t,
          std::span<const Variable> vars, std::span<const double> from, std::span<const double> to, int depth) {
  ws.q_saved = st.q;
  try {
    set(st, vars, to);
    kane::solve_configuration(s, ws.impulse.kin, st, t.solved());
  } catch (const Error&) {
    if (depth == 0) throw;
    st.q = ws.q_saved;
    set(st, vars, from);
    std::vector<double> mid(from.size());
    for (std::size_t i = 0; i < mid.size(); ++i) mid[i] = 0.5 * (from[i] + to[i]);
    move(s, ws, st, t, vars, from, mid, depth - 1);
    move(s, ws, st, t, vars, mid, to, depth - 1);
  }
}
}  // namespace

void move_state(const kane::System& s, SensitivityWorkspace& ws, kane::State& st, const Tangents& t,
                std::span<const Variable> vars, std::span<const double> values) {
  KANEDYN_THROW_UNLESS(vars.size() == values.size(), vars.size(), " variables, ", values.size(), " values");
  if (t.solved().empty()) {
    set(st, vars, values);
  } else {
    ws.from.resize(vars.size());
    for (std::size_t i = 0; i < vars.size(); ++i) ws.from[i] = value_of(st, vars[i]);
    move(s, ws, st, t, vars, ws.from, values, 10);
  }
  if (s.num_constraints() == 0) return;
  kane::evaluate_kinematics(s, ws.impulse.kin, st);
  kane::partition_constraints(s, ws.impulse.kin);
  kane::complete_dependent_speeds(s, ws.impulse.kin, st.u);
}

}  // namespace kanedyn::sensitivity
