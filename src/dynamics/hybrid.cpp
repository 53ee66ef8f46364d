#include "kanedyn/dynamics/simulate.hpp"

#include "kanedyn/dynamics/choose_method.hpp"
#include "kanedyn/integrate/integrator.hpp"
#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/model/description.hpp"
#include "kanedyn/model/validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kanedyn::dynamics {

using Eigen::Index;

namespace {
Mode active_mode(const Equations& eq) {
  Mode m;
  for (std::size_t r = 0; r < eq.rows().size(); ++r)
    if (eq.rows()[r].event >= 0 &&
        std::find(eq.spec().active.begin(), eq.spec().active.end(), eq.rows()[r].name) != eq.spec().active.end()) {
      m.rows.push_back(r);
      m.dependent.push_back(static_cast<std::size_t>(eq.rows()[r].dependent));
    }
  return m;
}

Eigen::VectorXd stack(const kane::State& st) {
  Eigen::VectorXd y(st.q.size() + st.u.size());
  y << st.q, st.u;
  return y;
}
}  // namespace

kane::State initial_state(const Equations& eq, DynamicsWorkspace& ws, const kane::State* start) {
  const kane::System& s = eq.system();
  kane::State st = start ? *start : kane::prepare_state(s, ws.kin);
  set_mode(eq, ws, active_mode(eq));
  ws.state.parameters = st.parameters;
  if (ws.mode.rows.empty()) return st;
  Eigen::VectorXd y = stack(st);
  const Residual r = constraint_residual(eq, ws, st.t, y);
  if (r.position > 1e-9) {
    std::ostringstream os;
    os << "the state violates a holonomic constraint of simulate active: (residual " << r.position
       << "); a constraint in force at the start must hold there";
    throw Error(eq.spec().where, os.str());
  }
  project(eq, ws, st.t, y);  // completes the dependent speeds of the active rows
  st.u = y.tail(static_cast<Index>(s.nu()));
  return st;
}

Result simulate(const Equations& eq, const kane::State& initial, const Options& options) {
  const kane::System& s = eq.system();
  const model::SimulateSpec& spec = eq.spec();
  const Index nq = static_cast<Index>(s.nq()), nu = static_cast<Index>(s.nu());
  DynamicsWorkspace ws(eq);
  ws.state.parameters = initial.parameters;
  set_mode(eq, ws, active_mode(eq));

  // The file's duration was checked by the reader; one given here (Python's) meets the same limits.
  const double duration = options.duration.value_or(spec.duration);
  if (const std::string problem = model::run_length_problem(spec, duration); !problem.empty())
    throw Error(spec.where, "simulate: " + problem);
  const double t0 = initial.t, t_end = initial.t + duration;
  integrate::RootFunctions roots;
  roots.count = num_roots(eq);
  roots.direction = root_directions(eq);
  roots.evaluate = [&](double tr, const double* yr, double* g) { evaluate_roots(eq, ws, tr, yr, g); };

  Result res;
  Eigen::VectorXd y = stack(initial);
  double t = t0;
  auto sample = [&](bool allow_projection) {
    Sample smp;
    smp.t = t;
    smp.residual = constraint_residual(eq, ws, t, y);
    smp.q = y.head(nq);
    smp.u = y.tail(nu);
    smp.energy = energy(eq, ws, smp.u);
    res.max_constraint_residual = std::max(res.max_constraint_residual, smp.residual.max());
    res.samples.push_back(smp);
    // Project once the drift exceeds what the integrator was asked to resolve.
    if (allow_projection && smp.residual.max() > spec.atol) {
      project(eq, ws, t, y);
      ++res.projections;
      return true;
    }
    return false;
  };

  JumpProblems jumps;
  std::vector<int> crossed;
  // Contacts at the start. A root finder sees no sign change from a gap that is already 0, so a
  // touching, closing contact gets its impact (or comes to rest) here; a penetrating one is an
  // input error. The tolerance is that of the constraints a resting contact would hold (atol).
  {
    std::vector<double> g(roots.count);
    evaluate_roots(eq, ws, t, y.data(), g.data());
    const std::size_t ne = spec.events.size(), nc = spec.contacts.size();
    std::vector<int> touching(roots.count, 0);
    for (std::size_t c = 0; c < nc; ++c) {
      const double gap = g[ne + c];
      if (gap < -spec.atol) {
        std::ostringstream os;
        os << "contact '" << spec.contacts[c].name << "' is violated at the start: gap = " << gap
           << " < 0 (the bodies interpenetrate); start from a state where the gap is >= 0";
        throw Error(spec.contacts[c].where, os.str());
      }
      if (gap <= spec.atol) touching[ne + c] = -1;
    }
    if (std::any_of(touching.begin(), touching.end(), [](int c) { return c != 0; }) &&
        handle_roots(eq, ws, jumps, t, y, touching, res.events).changed)
      project(eq, ws, t, y);
  }
  // The method: the model's, or chosen from the damping at the start (choose_method.hpp), in the
  // mode the run starts in.
  res.method = spec.method ? *spec.method : default_method(eq, ws, t, y, spec.output);
  unsigned rhs_calls = 0;
  integrate::Settings settings;
  settings.method = res.method;
  settings.rtol = spec.rtol;
  settings.atol = spec.atol;
  settings.step = spec.step > 0 ? spec.step : spec.output / 10;
  settings.t_end = t_end;
  Eigen::VectorXd projected(static_cast<Index>(eq.state_size()));
  // CVODE's projection with bdf; rk4, adams and erk drift and are projected between outputs below.
  if (res.method == integrate::Method::bdf && (s.num_constraints() > 0 || !eq.rows().empty()))
    settings.post_step = [&](double tp, double* yp, double*) {
      projected = Eigen::Map<const Eigen::VectorXd>(yp, projected.size());
      project(eq, ws, tp, projected);
      std::copy(projected.data(), projected.data() + projected.size(), yp);
    };
  auto integrator = integrate::make_integrator(
      settings, eq.state_size(),
      [&](double tr, const double* yr, double* yd) {
        if (options.poll && ++rhs_calls % Options::kPollInterval == 0) options.poll();
        evaluate_rhs(eq, ws, tr, yr, yd);
      },
      roots);
  integrator->reset(t, y);
  sample(false);
  res.energy_initial = res.samples.front().energy;
  // Output times as multiples of the interval from t0, so long runs do not accumulate round-off.
  long k = 1;
  bool stop = false;
  while (!stop && t < t_end) {
    const double t_out = std::min(t0 + static_cast<double>(k) * spec.output, t_end);
    t = integrator->advance(t_out, y, crossed);
    bool restart = false;
    if (std::any_of(crossed.begin(), crossed.end(), [](int c) { return c != 0; })) {
      const Crossings done = handle_roots(eq, ws, jumps, t, y, crossed, res.events);
      stop = done.stop;
      if (done.changed) {
        project(eq, ws, t, y);
        restart = true;
      }
    }
    if (t >= t_out) {
      check_open_gaps(eq, ws, t, y);
      restart = sample(true) || restart;
      ++k;
      if (options.progress) options.progress(t);
    }
    if (restart) integrator->reset(t, y);
  }
  if (res.samples.back().t != t) sample(false);
  res.final = res.samples.back();
  res.energy_final = res.final.energy;
  res.steps = integrator->steps;
  return res;
}

}  // namespace kanedyn::dynamics
