// Fixed-step classical RK4 of the integrator layer; roots by bisection on the length of a re-taken
// partial step. The slope at each accepted state is evaluated once, before the observer sees that
// state, and is the first stage of every step (and trial step) taken from it: four right-hand sides
// per step.
//
// make_integrator gives the type-erased Rk4<Eigen::Dynamic, Function>. A caller with a small state
// of known size and a hot right-hand side (the attitude closed loop: 13 states, microseconds per
// run) instantiates Rk4<N, Rhs> with its own callable: the stages are then fixed-size Eigen
// expressions and the right-hand side is inlined, the same algorithm without the indirection.
#pragma once

#include "kanedyn/error.hpp"
#include "kanedyn/integrate/integrator.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <utility>

namespace kanedyn::integrate {

// Rhs: callable as rhs(t, const double* y, double* rate).
template <int N, class Rhs>
class Rk4 final : public Integrator {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;

  Rk4(const Settings& s, std::size_t n, Rhs rhs, RootFunctions roots)
      : s_(s),
        f_(std::move(rhs)),
        roots_(std::move(roots)),
        y_(static_cast<Eigen::Index>(n)),
        k1_(static_cast<Eigen::Index>(n)),
        k2_(static_cast<Eigen::Index>(n)),
        k3_(static_cast<Eigen::Index>(n)),
        k4_(static_cast<Eigen::Index>(n)),
        tmp_(static_cast<Eigen::Index>(n)),
        trial_(static_cast<Eigen::Index>(n)),
        g0_(roots_.count),
        g1_(roots_.count),
        gm_(roots_.count) {
    if (!(s.step > 0)) throw Error("rk4 needs a positive step");
    KANEDYN_THROW_UNLESS(N == Eigen::Dynamic || static_cast<int>(n) == N, "state size ", n, " for Rk4<", N, ">");
  }

  void reset(double t, const Eigen::VectorXd& y) override {
    t_ = t;
    y_ = y;
    f_(t_, y_.data(), k1_.data());
    if (roots_.count) roots_.evaluate(t_, y_.data(), g0_.data());
  }

  double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) override {
    roots.assign(roots_.count, 0);
    while (t_ < t_stop) {
      // Land exactly on t_stop; a remainder below 1e-9 steps would only add round-off steps.
      double h = std::min(s_.step, t_stop - t_);
      if (t_stop - (t_ + h) < 1e-9 * s_.step) h = t_stop - t_;
      step(h, trial_);
      ++steps;
      if (roots_.count) {
        roots_.evaluate(t_ + h, trial_.data(), g1_.data());
        if (locate(h, roots)) {
          accepted();
          y = y_;
          return t_;
        }
        std::swap(g0_, g1_);
      }
      t_ += h;
      y_ = trial_;
      accepted();
    }
    y = y_;
    return t_;
  }

 private:
  Settings s_;
  Rhs f_;
  RootFunctions roots_;
  double t_ = 0;
  // y_ the state at t_; k1_ the slope there; k2_..k4_ the other stage slopes; tmp_ a stage's
  // argument; trial_ the end of a (partial) step before it is accepted (all of the state's size).
  Vector y_, k1_, k2_, k3_, k4_, tmp_, trial_;
  // g0_, g1_, gm_: the root functions at the start, end and a bisection point of the step.
  Eigen::VectorXd g0_, g1_, gm_;

  static bool crossed(double before, double after, int direction) {
    const bool rise = before < 0 && after >= 0, fall = before > 0 && after <= 0;
    return direction > 0 ? rise : direction < 0 ? fall : rise || fall;
  }

  // (t_, y_) is a new accepted state: its slope, then the observer (which may reuse what the
  // right-hand side just computed at that very state).
  [[gnu::flatten]] void accepted() {
    f_(t_, y_.data(), k1_.data());
    if (s_.observer) s_.observer(t_, y_.data());
  }

  // One RK4 step from (t_, y_) of length h (k1_ its slope), then the post-step hook on the result.
  [[gnu::flatten]] void step(double h, Vector& out) {
    const double t = t_;
    tmp_ = y_ + 0.5 * h * k1_;
    f_(t + 0.5 * h, tmp_.data(), k2_.data());
    tmp_ = y_ + 0.5 * h * k2_;
    f_(t + 0.5 * h, tmp_.data(), k3_.data());
    tmp_ = y_ + h * k3_;
    f_(t + h, tmp_.data(), k4_.data());
    out = y_ + (h / 6) * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
    if (s_.post_step) s_.post_step(t + h, out.data(), nullptr);
  }

  // Earliest crossing within (t_, t_ + h]: bisection on the length of a single RK4 step from
  // (t_, y_), so the located state is the RK4 solution itself. On success t_, y_ move just past it.
  bool locate(double h, std::vector<int>& roots) {
    bool any = false;
    for (std::size_t i = 0; i < roots_.count; ++i) any = any || crossed(g0_[i], g1_[i], roots_.direction[i]);
    if (!any) return false;
    double lo = 0, hi = h;
    // 60 halvings take the bracket to round-off of t.
    for (int it = 0; it < 60 && hi - lo > 4e-16 * (std::abs(t_) + h); ++it) {
      const double mid = 0.5 * (lo + hi);
      step(mid, trial_);
      roots_.evaluate(t_ + mid, trial_.data(), gm_.data());
      bool in_first = false;
      for (std::size_t i = 0; i < roots_.count; ++i)
        in_first = in_first || crossed(g0_[i], gm_[i], roots_.direction[i]);
      (in_first ? hi : lo) = mid;
    }
    step(hi, trial_);
    roots_.evaluate(t_ + hi, trial_.data(), g1_.data());
    for (std::size_t i = 0; i < roots_.count; ++i)
      if (crossed(g0_[i], g1_[i], roots_.direction[i])) roots[i] = g1_[i] >= g0_[i] ? 1 : -1;
    t_ += hi;
    y_ = trial_;
    g0_ = g1_;
    return true;
  }
};

}  // namespace kanedyn::integrate
