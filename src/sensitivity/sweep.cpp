#include "kanedyn/sensitivity/sweep.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/sensitivity/move.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <thread>

namespace kanedyn::sensitivity {

using Eigen::Index;

Range parse_range(const std::string& text, const std::string& option, bool with_count) {
  const std::string form = with_count ? "NAME=FROM:TO:COUNT (e.g. q1=0:1.2:200)" : "NAME=FROM:TO (e.g. q1=0:1.2)";
  const auto fail = [&](const std::string& why) -> Range {
    throw Error(option + " " + text + ": " + why + "; expected " + form);
  };
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) return fail("no variable name before '='");
  Range r;
  r.name = text.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream ss(text.substr(eq + 1));
  for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
  if (parts.size() != (with_count ? 3u : 2u)) return fail("wrong number of ':'-separated fields");
  auto number = [&](const std::string& s, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(std::string(what) + " '" + s + "' is not a finite number");
    return v;
  };
  r.from = number(parts[0], "FROM");
  r.to = number(parts[1], "TO");
  if (!(r.from < r.to)) return fail("FROM must be less than TO");
  if (with_count) {
    const double n = number(parts[2], "COUNT");
    if (n < 2 || n != std::floor(n) || n > 1e7) return fail("COUNT must be a whole number of grid points, at least 2");
    r.count = static_cast<std::size_t>(n);
  }
  return r;
}

const Variable& state_variable(const kane::System& s, const Tangents& t, const std::vector<Variable>& vars,
                               const std::string& name, const std::string& option) {
  const model::Description& d = s.description();
  const int q = d.coordinate_index(name);
  if (q >= 0 && std::find(t.solved().begin(), t.solved().end(), static_cast<std::size_t>(q)) != t.solved().end())
    throw Error(option + ": '" + name +
                "' is solved from the holonomic constraints (state: solve:); vary an independent coordinate instead");
  const int u = d.speed_index(name);
  if (u >= 0 &&
      std::find(s.independent().begin(), s.independent().end(), static_cast<std::size_t>(u)) == s.independent().end())
    throw Error(option + ": speed '" + name +
                "' is dependent (it follows from the constraints); vary an independent speed instead");
  std::vector<Variable> movable;
  for (const auto& v : vars)
    if (v.kind == VariableKind::coordinate || v.kind == VariableKind::parameter || v.kind == VariableKind::speed_before)
      movable.push_back(v);
  if (name.rfind("restitution:", 0) == 0 || name.find("impulse:") != std::string::npos)
    throw Error(option + ": '" + name + "' belongs to the impulse problem; use --set or the model file to change it");
  const Variable& found = find_variable(movable, name, option);
  return *std::find_if(vars.begin(), vars.end(), [&](const Variable& v) { return v.name == found.name; });
}

namespace {
// Grid steps per continuation step on the way to a chunk's first point: short enough to stay on
// the assembly branch of the state (the sweep tests compare one and two threads), long enough that
// reaching the second chunk costs a fraction of its points.
constexpr double kSeedStride = 8;

double state_value(const kane::State& st, const Variable& v) {
  const auto i = static_cast<Index>(v.index);
  return v.kind == VariableKind::coordinate ? st.q[i] : v.kind == VariableKind::parameter ? st.parameters[i] : st.u[i];
}
}  // namespace

SweepResult sweep(const kane::System& s, const impulse::Problem& p, const Tangents& t, const kane::State& state,
                  const Variable& var, const Range& range, std::size_t threads, bool derivatives) {
  const Index n = static_cast<Index>(range.count), k = static_cast<Index>(p.impacts().size());
  const Index nu = static_cast<Index>(s.nu()), nq = static_cast<Index>(s.nq());
  SweepResult r;
  r.variable = var;
  r.values = Eigen::VectorXd::LinSpaced(n, range.from, range.to);
  r.q.resize(n, nq);
  r.u_after.resize(n, nu);
  r.impulses.resize(n, k);
  r.energy.resize(n, 2);
  if (derivatives) r.d_u_after.resize(n, nu), r.d_impulses.resize(n, k);
  const double step = (range.to - range.from) / static_cast<double>(n - 1);
  threads = std::clamp<std::size_t>(threads, 1, static_cast<std::size_t>(n));
  std::vector<std::exception_ptr> errors(threads);

  auto run = [&](std::size_t chunk) {
    const Index first = n * static_cast<Index>(chunk) / static_cast<Index>(threads);
    const Index last = n * static_cast<Index>(chunk + 1) / static_cast<Index>(threads);
    SensitivityWorkspace ws(s, p, t, 1);
    Jacobians J;
    kane::State st = state;
    double at = state_value(st, var);
    try {
      // Continuation from the state to the chunk's first point in steps of at most kSeedStride
      // grid steps (move_state halves a step Newton cannot make).
      const double x0 = r.values[first];
      const int steps = static_cast<int>(std::ceil(std::abs(x0 - at) / (kSeedStride * step)));
      const double start = at;
      for (int i = 1; i <= steps; ++i) {
        at = start + (x0 - start) * i / steps;
        move_state(s, ws, st, t, {&var, 1}, {&at, 1});
      }
      for (Index i = first; i < last; ++i) {
        at = r.values[i];
        move_state(s, ws, st, t, {&var, 1}, {&at, 1});
        if (derivatives) {
          jacobians(s, ws, st, p, t, {&var, 1}, J);
          r.d_u_after.row(i) = J.d_speeds_after.col(0).transpose();
          if (k > 0) r.d_impulses.row(i) = J.d_impulses.col(0).transpose();
        } else {
          impulse::solve(s, ws.impulse, st, p, J.result);
        }
        r.q.row(i) = st.q.transpose();
        r.u_after.row(i) = J.result.u_after.transpose();
        r.impulses.row(i) = J.result.impulses.transpose();
        r.energy(i, 0) = J.result.kinetic_energy_before;
        r.energy(i, 1) = J.result.kinetic_energy_after;
      }
    } catch (const Error& e) {
      std::ostringstream os;
      os << "sweep at " << var.name << " = " << at << ": " << e.message();
      errors[chunk] = std::make_exception_ptr(Error(e.where(), os.str()));
    } catch (...) {
      errors[chunk] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t c = 1; c < threads; ++c) pool.emplace_back(run, c);
  run(0);
  for (auto& th : pool) th.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  return r;
}

}  // namespace kanedyn::sensitivity
