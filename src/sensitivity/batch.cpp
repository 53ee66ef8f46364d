#include "kanedyn/sensitivity/batch.hpp"

#include "kanedyn/kane/configuration.hpp"
#include "kanedyn/sensitivity/move.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <sstream>
#include <thread>

namespace kanedyn::sensitivity {

using Eigen::Index;

namespace {
// Points between two looks at options.cancel (on the calling thread): about a millisecond of
// four-bar solves, so a cancel answers at once and the looks cost nothing.
constexpr Index kCancelBlock = 1024;
// The blocks of points (see batch()): at most kMaxBlocks, so that the seed path to the last one is
// short, and at least kMinBlock points each, so that a block's start costs a fraction of it.
constexpr Index kMaxBlocks = 64;
constexpr Index kMinBlock = 16;

double state_value(const kane::State& st, const Variable& v) {
  const auto i = static_cast<Index>(v.index);
  return v.kind == VariableKind::coordinate ? st.q[i] : v.kind == VariableKind::parameter ? st.parameters[i] : st.u[i];
}

std::string point_text(const std::vector<Variable>& vars, const Eigen::MatrixXd& values, Index i) {
  std::ostringstream os;
  for (std::size_t j = 0; j < vars.size(); ++j) os << (j ? ", " : "") << vars[j].name << " = " << values(i, Index(j));
  return os.str();
}

// Continuation from the state to `target` in steps of at most seed_step in every variable.
void seed(const kane::System& s, SensitivityWorkspace& ws, kane::State& st, const Tangents& t,
          const std::vector<Variable>& vars, const std::vector<double>& seed_step, const Eigen::VectorXd& target) {
  const std::size_t nv = vars.size();
  std::vector<double> start(nv), at(nv);
  int steps = 0;
  for (std::size_t j = 0; j < nv; ++j) {
    start[j] = state_value(st, vars[j]);
    if (j < seed_step.size() && seed_step[j] > 0)
      steps = std::max(steps, static_cast<int>(std::ceil(std::abs(target[Index(j)] - start[j]) / seed_step[j])));
  }
  for (int i = 1; i <= steps; ++i) {
    for (std::size_t j = 0; j < nv; ++j) at[j] = start[j] + (target[Index(j)] - start[j]) * i / steps;
    move_state(s, ws, st, t, vars, at);
  }
}
}  // namespace

BatchResult batch(const kane::System& s, const impulse::Problem& p, const Tangents& t, const kane::State& state,
                  const std::vector<Variable>& vars, const Eigen::MatrixXd& values, const BatchOptions& o) {
  KANEDYN_THROW_UNLESS(values.cols() == Index(vars.size()), values.cols(), " columns for ", vars.size(), " variables");
  KANEDYN_THROW_UNLESS(!o.derivatives || vars.size() == 1, "derivatives along ", vars.size(), " variables");
  const Index n = values.rows(), nu = Index(s.nu()), nq = Index(s.nq()), k = Index(p.impacts().size());
  const Index ma = Index(p.num_activated());
  BatchResult r;
  r.variables = vars;
  r.values = values;
  r.q.resize(n, nq);
  r.u_before.resize(n, nu);
  r.u_after.resize(n, nu);
  r.impulses.resize(n, k);
  r.constraint_impulses.resize(n, ma);
  r.energy.resize(n, 2);
  if (o.derivatives) r.d_u_after.resize(n, nu), r.d_impulses.resize(n, k);
  const std::size_t by_size =
      std::max<std::size_t>(1, static_cast<std::size_t>(n) / std::max<std::size_t>(1, o.min_points_per_thread));
  // Blocks of points, cut by the number of points alone: a point's result is the end of a fixed
  // sequence of Newton solves (its block's start reached along the seed path, then the block's
  // points in order), the same whatever the threads. A point reached from another starting
  // guess would agree only to Newton's tolerance (1e-13), not bit for bit.
  const Index block = std::max(kMinBlock, (n + kMaxBlocks - 1) / kMaxBlocks);
  const Index blocks = (n + block - 1) / block;
  const std::size_t threads =
      std::clamp<std::size_t>(o.threads, 1, std::max<std::size_t>(1, std::min<std::size_t>(by_size, blocks)));
  std::vector<std::exception_ptr> errors(threads);
  std::vector<std::vector<BatchWarning>> warnings(threads);
  std::atomic<bool> stop{false};  // cancelled
  // The lowest point that failed so far: a chunk goes on while its points are below it, so the
  // error reported is the first failing point's whatever the threads' timing.
  std::atomic<Index> first_failure{n};
  auto fail_at = [&](Index i) {
    Index seen = first_failure.load();
    while (i < seen && !first_failure.compare_exchange_weak(seen, i)) {
    }
  };
  std::atomic<std::size_t> done{0};

  // A chunk: the blocks [first_block, last_block). Every thread walks the seed path from the
  // state through the starts of the blocks before its own (continuation: the path is the same
  // for every thread, and each of its steps is short); a block's points start from the path.
  auto run = [&](std::size_t chunk, bool calling) {
    const Index first_block = blocks * Index(chunk) / Index(threads);
    const Index last_block = blocks * Index(chunk + 1) / Index(threads);
    Index i = first_block * block;
    try {
      SensitivityWorkspace ws(s, p, t, 1);
      Jacobians J;
      impulse::Result& res = J.result;
      kane::State path = state, st = state;
      std::vector<double> point(vars.size());
      std::vector<std::string> names;
      for (const Variable& v : vars) names.push_back(v.name);
      Index solved = 0;  // points solved by this chunk, for the looks at options.cancel
      for (Index b = 0; b < last_block && !stop.load(std::memory_order_relaxed); ++b) {
        i = b * block;
        if (i >= first_failure.load(std::memory_order_relaxed)) break;
        seed(s, ws, path, t, vars, o.seed_step, values.row(i).transpose());
        if (b < first_block) continue;
        st = path;
        for (const Index end = std::min(n, i + block);
             i < end && !stop.load(std::memory_order_relaxed) && i < first_failure.load(std::memory_order_relaxed);
             ++i, ++solved) {
          if (calling && o.cancel && solved % kCancelBlock == kCancelBlock - 1 && o.cancel()) {
            r.cancelled = true;
            stop = true;
            break;
          }
          for (std::size_t j = 0; j < vars.size(); ++j) point[j] = values(i, Index(j));
          move_state(s, ws, st, t, vars, point);
          if (!s.state_targets().empty()) {
            // The state's expressions follow the point (as the file's state follows --set); the
            // constraints are then solved again from there.
            kane::follow_state_expressions(s, ws.impulse.kin, st, names);
            move_state(s, ws, st, t, vars, point);
          }
          if (o.derivatives) {
            jacobians(s, ws, st, p, t, {vars.data(), 1}, J);
            r.d_u_after.row(i) = J.d_speeds_after.col(0).transpose();
            if (k > 0) r.d_impulses.row(i) = J.d_impulses.col(0).transpose();
          } else {
            impulse::solve(s, ws.impulse, st, p, res);
          }
          r.q.row(i) = st.q.transpose();
          r.u_before.row(i) = res.u_before.transpose();
          r.u_after.row(i) = res.u_after.transpose();
          r.impulses.row(i) = res.impulses.transpose();
          r.constraint_impulses.row(i) = res.constraint_impulses.transpose();
          r.energy(i, 0) = res.kinetic_energy_before;
          r.energy(i, 1) = res.kinetic_energy_after;
          for (const auto& w : res.warnings) warnings[chunk].push_back({static_cast<std::size_t>(i), w});
        }
      }
    } catch (const Error& e) {
      std::ostringstream os;
      os << o.context << " at point " << i << " (" << point_text(vars, values, i) << "): " << e.message();
      errors[chunk] = std::make_exception_ptr(Error(e.where(), os.str()));
      fail_at(i);
    } catch (...) {
      errors[chunk] = std::current_exception();
      fail_at(i);
    }
    ++done;
  };
  std::vector<std::thread> pool;
  for (std::size_t c = 1; c < threads; ++c) pool.emplace_back(run, c, false);
  run(0, true);
  while (o.cancel && done.load() < threads && !stop.load() && first_failure.load() == n) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (o.cancel()) r.cancelled = true, stop = true;
  }
  for (auto& th : pool) th.join();
  if (r.cancelled) return r;
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  for (auto& w : warnings) r.warnings.insert(r.warnings.end(), w.begin(), w.end());
  return r;
}

}  // namespace kanedyn::sensitivity
