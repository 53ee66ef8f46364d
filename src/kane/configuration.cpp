#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/kane/mass_matrix.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/symbolic/guard.hpp"

#include "kanedyn/kane/constraints.hpp"
#include "kanedyn/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace kanedyn::kane {

namespace {
using Eigen::Index;

// Accepted when Newton can make no further progress: the state check demands 1e-9, and a
// residual this far below it is round-off, not an unsolved constraint.
constexpr double kRoundOffResidual = 1e-11;

void evaluate_holonomic(const System& s, KinematicsWorkspace& ws, const Eigen::VectorXd& q, const State& st) {
  const Index nq = static_cast<Index>(s.nq());
  ws.inputs.head(nq) = q;
  ws.inputs[nq] = st.t;
  ws.inputs.tail(st.parameters.size()) = st.parameters;
  s.holonomic_tape().evaluate_varying({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.hol_slots,
                                      {ws.hol.data(), static_cast<std::size_t>(ws.hol.size())});
}

// max_i |f_i| / (1 + sum_j |df_i/dq_j q_j|): the residual relative to the size of the constraint's
// terms (for a constraint homogeneous in q, sum_j q_j df/dq_j is its degree times its terms), so
// that a mechanism measured in millimetres converges like one measured in metres.
double relative_residual(const System& s, const KinematicsWorkspace& ws, const Eigen::VectorXd& q) {
  const Index m = static_cast<Index>(s.num_holonomic()), nq = static_cast<Index>(s.nq());
  double worst = 0;
  for (Index i = 0; i < m; ++i) {
    double scale = 1;
    for (Index j = 0; j < nq; ++j) scale += std::abs(ws.hol[m + j * m + i] * q[j]);
    const double v = std::abs(ws.hol[i]) / scale;
    worst = std::isnan(v) ? INFINITY : std::max(worst, v);
  }
  return worst;
}

double max_abs_f(const System& s, const KinematicsWorkspace& ws) {
  double r = 0;
  for (std::size_t i = 0; i < s.num_holonomic(); ++i) {
    const double v = ws.hol[static_cast<Index>(i)];
    r = std::isnan(v) ? INFINITY : std::max(r, std::abs(v));
  }
  return r;
}
// Why df/dq of the solved coordinates is singular: redundant constraints, or coordinates the
// constraints do not determine.
std::string singular_jacobian(const System& s, const KinematicsWorkspace& ws, const std::vector<std::size_t>& solve) {
  const auto& d = s.description();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(ws.F_s.transpose());
  qr.setThreshold(1e-10);
  std::ostringstream os;
  const Index m = ws.F_s.rows();
  if (qr.rank() < m) {
    os << "the holonomic constraints are redundant at this configuration: ";
    for (Index k = qr.rank(); k < m; ++k)
      os << (k > qr.rank() ? ", " : "")
         << d.constraints.holonomic[static_cast<std::size_t>(qr.colsPermutation().indices()[k])].name;
    os << " depend(s) on the others; remove the duplicate";
  } else {
    os << "the holonomic constraints do not determine the coordinates [";
    for (std::size_t i = 0; i < solve.size(); ++i) os << (i ? ", " : "") << d.coordinate_names[solve[i]];
    os << "] here (their Jacobian is singular); solve for other coordinates";
  }
  return os.str();
}

// A unit quaternion typed to 9 digits, or integrated with a tight tolerance, is unit to ~1e-10.
constexpr double kQuaternionNormTolerance = 1e-9;

[[noreturn]] void throw_quaternion_norm(const model::Frame& f, double norm) {
  std::ostringstream os;
  // Enough digits that a norm of 1 - 2e-9 does not print as "1".
  os << "frame '" << f.name << "': the quaternion has norm " << std::setprecision(17) << norm
     << " (|q| - 1 = " << std::setprecision(3) << norm - 1
     << ") at the state; it must be of unit norm (within 1e-9): divide its components by the norm";
  throw Error(f.rotation.where, os.str());
}
}  // namespace

std::pair<double, std::size_t> holonomic_residual(const System& s, KinematicsWorkspace& ws, const State& st) {
  evaluate_holonomic(s, ws, st.q, st);
  double worst = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < s.num_holonomic(); ++i) {
    const double v = std::abs(ws.hol[static_cast<Index>(i)]);
    if (std::isnan(v) || v > worst) worst = std::isnan(v) ? INFINITY : v, at = i;
  }
  return {worst, at};
}

NewtonReport solve_configuration(const System& s, KinematicsWorkspace& ws, State& st,
                                 const std::vector<std::size_t>& solve, const NewtonOptions& opt) {
  const Index m = static_cast<Index>(s.num_holonomic());
  KANEDYN_THROW_UNLESS(static_cast<Index>(solve.size()) == m, "solve ", solve.size(), " coordinates for ", m,
                       " holonomic constraints");
  NewtonReport report;
  if (m == 0) return report;
  const Index nq = static_cast<Index>(s.nq());
  evaluate_holonomic(s, ws, st.q, st);
  double r = max_abs_f(s, ws);
  bool at_round_off = false;
  bool converged = false;  // then ws.hol is at st.q (the last evaluation was the accepted step)
  for (report.iterations = 0; report.iterations < opt.max_iterations; ++report.iterations) {
    if (relative_residual(s, ws, st.q) <= opt.tolerance) {
      converged = true;
      break;
    }
    for (Index i = 0; i < m; ++i) {
      ws.f[i] = ws.hol[i];
      for (Index k = 0; k < m; ++k) ws.F_s(i, k) = ws.hol[m + static_cast<Index>(solve[k]) * m + i];
    }
    if (!ws.F_s.allFinite()) break;  // a constraint is undefined here (e.g. sqrt of a negative)
    ws.F_s_lu.compute(ws.F_s);
    if (!(ws.F_s_lu.pivot_ratio() > kSingularPivotRatio))
      throw Error(s.description().state ? s.description().state->where : Location{}, singular_jacobian(s, ws, solve));
    ws.F_s_lu.solve(ws.f, ws.dq);
    // A Newton step at the round-off level of q: the residual cannot fall further (large
    // mechanisms have terms well above 1, so their floor sits above an absolute tolerance).
    if (ws.dq.cwiseAbs().maxCoeff() <= 1e-14 * (1 + st.q.cwiseAbs().maxCoeff())) {
      at_round_off = true;
      break;
    }
    // Backtracking on max |f|: halve the Newton step until the residual decreases.
    double alpha = 1.0, trial = INFINITY;
    for (int k = 0; k < 40; ++k, alpha *= 0.5) {
      ws.q_trial = st.q;
      for (Index i = 0; i < m; ++i) ws.q_trial[static_cast<Index>(solve[i])] -= alpha * ws.dq[i];
      evaluate_holonomic(s, ws, ws.q_trial, st);
      trial = max_abs_f(s, ws);
      if (trial < r * (1 - 1e-4 * alpha) || relative_residual(s, ws, ws.q_trial) <= opt.tolerance) break;
    }
    if (!(trial < r) && !(relative_residual(s, ws, ws.q_trial) <= opt.tolerance)) break;
    st.q.head(nq) = ws.q_trial;
    r = trial;
  }
  if (!converged) evaluate_holonomic(s, ws, st.q, st);
  const double relative = relative_residual(s, ws, st.q);
  report.residual = r;
  if (!(relative <= opt.tolerance) && !(at_round_off && relative <= kRoundOffResidual)) {
    std::ostringstream os;
    os << "the holonomic constraints could not be solved for [";
    const auto& names = s.description().coordinate_names;
    for (std::size_t i = 0; i < solve.size(); ++i) os << (i ? ", " : "") << names[solve[i]];
    os << "]: Newton stopped after " << report.iterations << " iteration(s) with max |f| = " << r
       << (std::isfinite(r) ? "" : " (a constraint is undefined there, e.g. the square root of a negative number)")
       << "; the guesses may be far from an assembly of the mechanism, or none exists for the given coordinates";
    throw Error(s.description().state ? s.description().state->where : Location{}, os.str());
  }
  return report;
}

void follow_state_expressions(const System& s, KinematicsWorkspace& ws, State& st,
                              const std::vector<std::string>& given) {
  const auto& targets = s.state_targets();
  if (targets.empty()) return;
  const model::Description& d = s.description();
  // Each expression uses only values before it in the file: evaluated in order, each sees the
  // ones it uses already followed.
  for (std::size_t k = 0; k < targets.size(); ++k) {
    const auto& name = d.state->expressions[k].name;
    if (std::find(given.begin(), given.end(), name) != given.end()) continue;
    load_inputs(s, ws, st);
    s.state_tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.state_slots,
                            {ws.state_out.data(), static_cast<std::size_t>(ws.state_out.size())});
    (targets[k].speed ? st.u : st.q)[static_cast<Index>(targets[k].index)] = ws.state_out[static_cast<Index>(k)];
  }
}

void require_unit_quaternions(const System& s, const State& st) {
  for (const QuaternionLayout& ql : s.quaternions()) {
    double n2 = 0;
    for (std::size_t i : ql.coordinates) n2 += st.q[static_cast<Index>(i)] * st.q[static_cast<Index>(i)];
    if (!(std::abs(std::sqrt(n2) - 1) <= kQuaternionNormTolerance))
      throw_quaternion_norm(s.description().frames[ql.frame], std::sqrt(n2));
  }
}

void require_regular_kinematics(const System& s, KinematicsWorkspace& ws, const State& st) {
  const std::vector<KinematicalBlock>& blocks = s.kinematical_blocks();
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    const KinematicalBlock& kb = blocks[b];
    Eigen::MatrixXd& W = ws.W_blocks[b];
    for (std::size_t c = 0; c < kb.speeds.size(); ++c)
      for (std::size_t r = 0; r < kb.coordinates.size(); ++r)
        W(static_cast<Index>(r), static_cast<Index>(c)) =
            ws.kin[static_cast<Index>(s.W_offset() + kb.speeds[c] * s.nq() + kb.coordinates[r])];
    ws.W_lus[b].compute(W);
    const double ratio = W.allFinite() ? ws.W_lus[b].pivot_ratio() : 0.0;
    if (ratio > kKinematicalPivotRatio) continue;
    const model::Description& d = s.description();
    std::ostringstream os;
    os << "at this state the speeds";
    for (std::size_t i : kb.speeds) os << " " << d.speed_names[i];
    os << " do not determine the rates of";
    for (std::size_t i : kb.coordinates) os << " " << d.coordinate_names[i] << " = " << st.q[static_cast<Index>(i)];
    os << ": q' = W u is singular there (pivot ratio of W " << ratio << ", below " << kKinematicalPivotRatio
       << "; a rotation sequence's middle angle at +-pi/2, or at 0 or pi for a repeated axis, is gimbal lock); "
          "start away from it, or use another sequence or quaternion coordinates";
    throw Error(d.speed_definitions.empty() ? d.state ? d.state->where : Location{d.file, 0, 0}
                                            : d.speed_definitions[kb.speeds.front()].where,
                os.str());
  }
}

State prepare_state(const System& s, KinematicsWorkspace& ws) {
  const model::Description& d = s.description();
  State st = make_state(s);
  if (!d.state) return st;
  const model::StateSpec& spec = *d.state;
  st.t = spec.time;
  const std::vector<std::size_t> solve = model::solved_coordinate_indices(d);
  for (std::size_t i = 0; i < d.coordinate_names.size(); ++i) {
    auto it = spec.coordinates.find(d.coordinate_names[i]);
    const bool solved = std::find(solve.begin(), solve.end(), i) != solve.end();
    if (it == spec.coordinates.end() && !solved)
      throw Error(spec.where,
                  "state: coordinate '" + d.coordinate_names[i] + "' has no value (give one, or list it under solve:)");
    st.q[static_cast<Index>(i)] = it == spec.coordinates.end() ? 0.0 : it->second;
  }
  for (const auto& [name, value] : spec.speeds) st.u[d.speed_index(name)] = value;
  complete_state(s, ws, st, solve);
  // Quaternion rotations written with expressions too (complete_state checks those of coordinates).
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d.coordinates.size(); ++i) values[d.coordinates[i]] = st.q[static_cast<Index>(i)];
  for (std::size_t i = 0; i < d.parameters.size(); ++i) values[d.parameters[i]] = st.parameters[static_cast<Index>(i)];
  values[d.time] = st.t;
  for (const auto& f : d.frames) {
    if (f.parent.empty() || f.rotation.type != model::Rotation::Type::quaternion) continue;
    double n2 = 0;
    for (const auto& e : f.rotation.quaternion) {
      const double v = symbolic::number_at(e.value, values, e.where, "frame '" + f.name + "' quaternion");
      n2 += v * v;
    }
    if (std::abs(std::sqrt(n2) - 1) > kQuaternionNormTolerance) throw_quaternion_norm(f, std::sqrt(n2));
  }
  return st;
}

void require_holonomic(const System& s, KinematicsWorkspace& ws, const State& st) {
  if (s.num_holonomic() == 0) return;
  const model::Description& d = s.description();
  auto [residual, worst] = holonomic_residual(s, ws, st);
  // On the constraint manifold: the residual small against the size of the constraints' terms.
  if (!(relative_residual(s, ws, st.q) <= 1e-9)) {
    std::ostringstream os;
    os << "state violates holonomic constraint '" << d.constraints.holonomic[worst].name << "' (residual " << residual
       << "); correct the coordinates or list the dependent ones under solve:";
    throw Error(d.state ? d.state->where : Location{d.file, 0, 0}, os.str());
  }
}

void complete_state(const System& s, KinematicsWorkspace& ws, State& st, const std::vector<std::size_t>& solve) {
  if (!solve.empty()) solve_configuration(s, ws, st, solve);
  require_holonomic(s, ws, st);
  require_unit_quaternions(s, st);
  complete_speeds(s, ws, st);
  require_physical_masses(s, ws);
}

void complete_speeds(const System& s, KinematicsWorkspace& ws, State& st) {
  const model::Description& d = s.description();
  evaluate_kinematics(s, ws, st);
  require_regular_kinematics(s, ws, st);
  if (s.num_constraints() > 0) {
    try {
      partition_constraints(s, ws);
    } catch (const Error& e) {
      throw Error(d.constraints.where, e.message());
    }
    complete_dependent_speeds(s, ws, st.u);
  }
}

}  // namespace kanedyn::kane
