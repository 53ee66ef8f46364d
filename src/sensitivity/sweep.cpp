#include "kanedyn/sensitivity/sweep.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/sensitivity/batch.hpp"
#include "kanedyn/symbolic/number_text.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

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
    const double v = symbolic::strtod_c(s.c_str(), &end);
    if (s.empty() || *end != '\0' || !std::isfinite(v)) fail(std::string(what) + " '" + s + "' is not a finite number");
    return v;
  };
  r.from = number(parts[0], "FROM");
  r.to = number(parts[1], "TO");
  if (!(r.from < r.to)) return fail("FROM must be less than TO");
  if (with_count) {
    const double n = number(parts[2], "COUNT");
    if (n < 2 || n != std::floor(n)) return fail("COUNT must be a whole number of grid points, at least 2");
    // The limit bounds the table's memory and the run's time; a larger COUNT is named as over it,
    // not as "not a whole number".
    if (n > 1e7) return fail("COUNT " + parts[2] + " exceeds the limit of 10^7 grid points (1e7)");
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
// Grid steps per continuation step along the seed path (batch.hpp): short enough to stay on the
// assembly branch of the state, long enough that walking the path to a thread's first block costs
// a fraction of the thread's points.
constexpr double kSeedStride = 8;
}  // namespace

SweepResult sweep(const kane::System& s, const impulse::Problem& p, const Tangents& t, const kane::State& state,
                  const Variable& var, const Range& range, std::size_t threads, bool derivatives) {
  const Index n = static_cast<Index>(range.count);
  BatchOptions options;
  options.threads = threads;
  options.derivatives = derivatives;
  options.seed_step = {kSeedStride * (range.to - range.from) / static_cast<double>(n - 1)};
  options.context = "sweep";
  BatchResult b = batch(s, p, t, state, {var}, Eigen::VectorXd::LinSpaced(n, range.from, range.to), options);
  SweepResult r;
  r.variable = var;
  r.values = b.values.col(0);
  r.q = std::move(b.q);
  r.u_before = std::move(b.u_before);
  r.u_after = std::move(b.u_after);
  r.impulses = std::move(b.impulses);
  r.constraint_impulses = std::move(b.constraint_impulses);
  r.energy = std::move(b.energy);
  r.d_u_after = std::move(b.d_u_after);
  r.d_impulses = std::move(b.d_impulses);
  r.warnings = std::move(b.warnings);
  return r;
}

}  // namespace kanedyn::sensitivity
