#include "kanedyn/sensitivity/optimize.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/sensitivity/move.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>

namespace kanedyn::sensitivity {

namespace {
double value_of(const kane::State& st, const Variable& v) {
  const auto i = static_cast<Eigen::Index>(v.index);
  return v.kind == VariableKind::coordinate ? st.q[i] : v.kind == VariableKind::parameter ? st.parameters[i] : st.u[i];
}

const char* result_name(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS:
      return "success";
    case nlopt::STOPVAL_REACHED:
      return "stop value reached";
    case nlopt::FTOL_REACHED:
      return "objective tolerance reached";
    case nlopt::XTOL_REACHED:
      return "variable tolerance reached";
    case nlopt::MAXEVAL_REACHED:
      return "evaluation limit reached";
    case nlopt::MAXTIME_REACHED:
      return "time limit reached";
    default:
      return "stopped";
  }
}
}  // namespace

OptimizeResult optimize(const kane::System& s, const impulse::Problem& p, const Tangents& t, const kane::State& state,
                        const Objective& objective, const std::vector<Bound>& bounds, const OptimizeOptions& o) {
  if (bounds.empty()) throw Error("optimize: no variables to optimize over; give at least one --over NAME=FROM:TO");
  nlopt::algorithm algorithm;
  if (o.algorithm == "slsqp") algorithm = nlopt::LD_SLSQP;
  else if (o.algorithm == "mma") algorithm = nlopt::LD_MMA;
  else throw Error("optimize: unknown algorithm '" + o.algorithm + "'; expected slsqp or mma");

  const std::size_t n = bounds.size();
  std::vector<Variable> vars;
  std::vector<double> lower, upper, x;
  for (const Bound& b : bounds) {
    vars.push_back(b.variable);
    lower.push_back(b.lower);
    upper.push_back(b.upper);
    x.push_back(std::clamp(value_of(state, b.variable), b.lower, b.upper));
  }

  struct Context {
    const kane::System& s;
    const impulse::Problem& p;
    const Tangents& t;
    const Objective& objective;
    const std::vector<Variable>& vars;
    kane::State st;
    SensitivityWorkspace ws;
    Jacobians J;
    ObjectiveScratch scratch;
    Eigen::VectorXd g;
    int evaluations = 0;
    std::exception_ptr error;
  } ctx{s,
        p,
        t,
        objective,
        vars,
        state,
        SensitivityWorkspace(s, p, t, n),
        {},
        ObjectiveScratch(objective),
        Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n)),
        0,
        nullptr};

  nlopt::opt opt(algorithm, static_cast<unsigned>(n));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_xtol_rel(o.x_tolerance);
  std::vector<double> xtol_abs(n);
  for (std::size_t i = 0; i < n; ++i) xtol_abs[i] = o.x_tolerance * (upper[i] - lower[i]);
  opt.set_xtol_abs(xtol_abs);  // a relative tolerance alone never stops at an optimum at zero
  opt.set_maxeval(o.max_evaluations);
  auto f = [](unsigned, const double* xv, double* grad, void* data) -> double {
    auto& c = *static_cast<Context*>(data);
    try {
      move_state(c.s, c.ws, c.st, c.t, c.vars, {xv, c.vars.size()});
      jacobians(c.s, c.ws, c.st, c.p, c.t, c.vars, c.J);
      const double v = objective_gradient(c.objective, c.scratch, c.J, c.g);
      ++c.evaluations;
      if (grad) std::copy(c.g.data(), c.g.data() + c.g.size(), grad);
      return v;
    } catch (...) {
      c.error = std::current_exception();
      throw nlopt::forced_stop();
    }
  };
  if (o.maximize) opt.set_max_objective(f, &ctx);
  else opt.set_min_objective(f, &ctx);

  OptimizeResult r;
  double best = 0;
  nlopt::result status = nlopt::FAILURE;
  try {
    status = opt.optimize(x, best);
  } catch (const nlopt::forced_stop&) {
  } catch (const std::exception& e) {
    if (!ctx.error) throw Error(std::string("optimize: NLopt failed: ") + e.what());
  }
  if (ctx.error) std::rethrow_exception(ctx.error);
  // Evaluate at the returned point: the last iterate need not be the best one.
  move_state(s, ctx.ws, ctx.st, t, vars, x);
  jacobians(s, ctx.ws, ctx.st, p, t, vars, ctx.J);
  r.objective = objective_gradient(objective, ctx.scratch, ctx.J, ctx.g);
  r.x = x;
  r.gradient = ctx.g;
  r.gradient_norm = ctx.g.norm();
  Eigen::VectorXd free = ctx.g;
  const double sign = o.maximize ? -1.0 : 1.0;  // descent direction is -sign * g
  for (std::size_t i = 0; i < n; ++i) {
    const double span = upper[i] - lower[i], descent = -sign * ctx.g[static_cast<Eigen::Index>(i)];
    const bool at_lower = x[i] <= lower[i] + 1e-9 * span, at_upper = x[i] >= upper[i] - 1e-9 * span;
    if ((at_lower && descent < 0) || (at_upper && descent > 0)) free[static_cast<Eigen::Index>(i)] = 0;
  }
  r.projected_gradient_norm = free.norm();
  r.evaluations = ctx.evaluations;
  r.status = result_name(status);
  r.state = ctx.st;
  r.warnings = ctx.J.result.warnings;
  return r;
}

}  // namespace kanedyn::sensitivity
