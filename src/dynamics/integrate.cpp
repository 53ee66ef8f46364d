#include "kanedyn/dynamics/integrate.hpp"

#include "kanedyn/error.hpp"

#include <cmath>
#include <string>
#include <utility>

#if __has_include(<cvode/cvode.h>)
#define KANEDYN_HAVE_CVODE 1
#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>
#endif

namespace kanedyn::dynamics {

namespace {

bool crossed(double before, double after, int direction) {
  const bool rise = before < 0 && after >= 0, fall = before > 0 && after <= 0;
  return direction > 0 ? rise : direction < 0 ? fall : rise || fall;
}

class Rk4 final : public Integrator {
 public:
  Rk4(const IntegratorSettings& s, std::size_t n, Function rhs, RootFunctions roots)
      : s_(s), f_(std::move(rhs)), roots_(std::move(roots)), y_(n), k1_(n), k2_(n), k3_(n), k4_(n), tmp_(n), trial_(n),
        g0_(roots_.count), g1_(roots_.count), gm_(roots_.count) {
    if (!(s.step > 0)) throw Error("rk4 needs a positive step");
  }

  void reset(double t, const Eigen::VectorXd& y) override {
    t_ = t;
    y_ = y;
    if (roots_.count) roots_.evaluate(t_, y_.data(), g0_.data());
  }

  double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) override {
    roots.assign(roots_.count, 0);
    while (t_ < t_stop) {
      // Land exactly on t_stop; a remainder below 1e-9 steps would only add round-off steps.
      double h = std::min(s_.step, t_stop - t_);
      if (t_stop - (t_ + h) < 1e-9 * s_.step) h = t_stop - t_;
      step(t_, y_, h, trial_);
      ++steps;
      if (roots_.count) {
        roots_.evaluate(t_ + h, trial_.data(), g1_.data());
        if (locate(h, roots)) {
          y = y_;
          return t_;
        }
        std::swap(g0_, g1_);
      }
      t_ += h;
      y_ = trial_;
    }
    y = y_;
    return t_;
  }

 private:
  IntegratorSettings s_;
  Function f_;
  RootFunctions roots_;
  double t_ = 0;
  Eigen::VectorXd y_, k1_, k2_, k3_, k4_, tmp_, trial_, g0_, g1_, gm_;

  void step(double t, const Eigen::VectorXd& y, double h, Eigen::VectorXd& out) {
    f_(t, y.data(), k1_.data());
    tmp_ = y + 0.5 * h * k1_;
    f_(t + 0.5 * h, tmp_.data(), k2_.data());
    tmp_ = y + 0.5 * h * k2_;
    f_(t + 0.5 * h, tmp_.data(), k3_.data());
    tmp_ = y + h * k3_;
    f_(t + h, tmp_.data(), k4_.data());
    out = y + (h / 6) * (k1_ + 2 * k2_ + 2 * k3_ + k4_);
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
      step(t_, y_, mid, trial_);
      roots_.evaluate(t_ + mid, trial_.data(), gm_.data());
      bool in_first = false;
      for (std::size_t i = 0; i < roots_.count; ++i) in_first = in_first || crossed(g0_[i], gm_[i], roots_.direction[i]);
      (in_first ? hi : lo) = mid;
    }
    step(t_, y_, hi, trial_);
    roots_.evaluate(t_ + hi, trial_.data(), g1_.data());
    for (std::size_t i = 0; i < roots_.count; ++i)
      if (crossed(g0_[i], g1_[i], roots_.direction[i])) roots[i] = g1_[i] >= g0_[i] ? 1 : -1;
    t_ += hi;
    y_ = trial_;
    g0_ = g1_;
    return true;
  }
};

#ifdef KANEDYN_HAVE_CVODE
class Cvode final : public Integrator {
 public:
  Cvode(const IntegratorSettings& s, std::size_t n, Function rhs, RootFunctions roots)
      : s_(s), n_(n), f_(std::move(rhs)), roots_(std::move(roots)), found_(roots_.count) {
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
    N_VConst(0.0, y_);
    mem_ = CVodeCreate(s.method == model::IntegratorMethod::bdf ? CV_BDF : CV_ADAMS, ctx_);
    if (!mem_) throw Error("CVODE could not be created");
    check(CVodeInit(mem_, &Cvode::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetErrHandlerFn(mem_, &Cvode::on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, s.rtol, s.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem_, 100000000), "CVodeSetMaxNumSteps");
    check(CVodeSetStopTime(mem_, s.t_end), "CVodeSetStopTime");
    if (s.method == model::IntegratorMethod::bdf) {
      A_ = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      if (s.project) {
        projected_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
        check(CVodeSetProjFn(mem_, &Cvode::proj), "CVodeSetProjFn");
      }
    } else {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
    if (roots_.count) {
      check(CVodeRootInit(mem_, static_cast<int>(roots_.count), &Cvode::root), "CVodeRootInit");
      std::vector<int> dir = roots_.direction;
      check(CVodeSetRootDirection(mem_, dir.data()), "CVodeSetRootDirection");
      check(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
    }
  }

  ~Cvode() override {
    CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (nls_) SUNNonlinSolFree(nls_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }

  void reset(double t, const Eigen::VectorXd& y) override {
    std::copy(y.data(), y.data() + n_, N_VGetArrayPointer(y_));
    total_before_reset_ = steps;
    check(CVodeReInit(mem_, t, y_), "CVodeReInit");
  }

  double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) override {
    roots.assign(roots_.count, 0);
    double t = 0;
    const int flag = CVode(mem_, t_stop, y_, &t, CV_NORMAL);
    rethrow();
    if (flag < 0) throw Error("CVODE failed at t = " + std::to_string(t) + ": " + message_);
    std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, y.data());
    if (flag == CV_ROOT_RETURN) {
      check(CVodeGetRootInfo(mem_, found_.data()), "CVodeGetRootInfo");
      roots.assign(found_.begin(), found_.end());
    }
    long nst = 0;
    CVodeGetNumSteps(mem_, &nst);
    steps = total_before_reset_ + nst;
    return t;
  }

 private:
  IntegratorSettings s_;
  std::size_t n_;
  Function f_;
  RootFunctions roots_;
  std::vector<int> found_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  Eigen::VectorXd projected_;
  std::string message_;
  std::exception_ptr pending_;
  long total_before_reset_ = 0;

  void check(int flag, const char* what) {
    if (flag < 0) throw Error(std::string("CVODE: ") + what + " failed (" + std::to_string(flag) + ")" +
                              (message_.empty() ? "" : ": " + message_));
  }
  void rethrow() {
    if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
  }

  // C callbacks: exceptions must not cross CVODE, so they are parked and rethrown after it returns.
  static int rhs(double t, N_Vector y, N_Vector ydot, void* self_) {
    auto* self = static_cast<Cvode*>(self_);
    try {
      self->f_(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
    const double* d = N_VGetArrayPointer(ydot);
    for (std::size_t i = 0; i < self->n_; ++i)
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a smaller step
    return 0;
  }
  static int root(double t, N_Vector y, double* g, void* self_) {
    auto* self = static_cast<Cvode*>(self_);
    try {
      self->roots_.evaluate(t, N_VGetArrayPointer(y), g);
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
    return 0;
  }
  // corr = P(y) - y; the error estimate is left as it is (CVODE allows it).
  static int proj(double t, N_Vector y, N_Vector corr, double, N_Vector, void* self_) {
    auto* self = static_cast<Cvode*>(self_);
    const double* v = N_VGetArrayPointer(y);
    std::copy(v, v + self->n_, self->projected_.data());
    try {
      self->s_.project(t, self->projected_.data());
    } catch (...) {
      self->pending_ = std::current_exception();
      return -1;
    }
    double* c = N_VGetArrayPointer(corr);
    for (std::size_t i = 0; i < self->n_; ++i) c[i] = self->projected_[static_cast<Eigen::Index>(i)] - v[i];
    return 0;
  }
  static void on_error(int code, const char* module, const char* function, char* msg, void* self_) {
    static_cast<Cvode*>(self_)->message_ = std::string(function) + ": " + msg;
  }
};
#endif

}  // namespace

std::unique_ptr<Integrator> make_integrator(const IntegratorSettings& s, std::size_t n, Function rhs, RootFunctions roots) {
  if (s.method == model::IntegratorMethod::rk4) return std::make_unique<Rk4>(s, n, std::move(rhs), std::move(roots));
#ifdef KANEDYN_HAVE_CVODE
  return std::make_unique<Cvode>(s, n, std::move(rhs), std::move(roots));
#else
  throw Error("this kanedyn was built without SUNDIALS CVODE (Debian: libsundials-dev); use integrator method rk4");
#endif
}

}  // namespace kanedyn::dynamics
