// SUNDIALS CVODE: BDF (dense Newton) or Adams (fixed-point), roots by CVODE's root finder, the
// post-step hook as CVODE's projection (BDF only). Without an observer CVODE runs to each t_stop
// in its normal mode; with one it steps one step at a time so that every accepted step is seen,
// and interpolates the state at t_stop.
#include "stages.hpp"

#include "kanedyn/error.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

namespace kanedyn::integrate {

namespace {

class Cvode final : public Integrator {
 public:
  Cvode(const Settings& s, std::size_t n, Function rhs, RootFunctions roots)
      : s_(s), n_(n), f_(std::move(rhs)), roots_(std::move(roots)), found_(roots_.count) {
    check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
    y_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
    N_VConst(0.0, y_);
    mem_ = CVodeCreate(s.method == Method::bdf ? CV_BDF : CV_ADAMS, ctx_);
    if (!mem_) throw Error("CVODE could not be created");
    check(CVodeInit(mem_, &Cvode::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetErrHandlerFn(mem_, &Cvode::on_error, this), "CVodeSetErrHandlerFn");
    check(CVodeSetUserData(mem_, this), "CVodeSetUserData");
    check(CVodeSStolerances(mem_, s.rtol, s.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem_, 100000000), "CVodeSetMaxNumSteps");
    if (s.method == Method::bdf) {
      A_ = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), ctx_);
      ls_ = SUNLinSol_Dense(y_, A_, ctx_);
      check(CVodeSetLinearSolver(mem_, ls_, A_), "CVodeSetLinearSolver");
      if (s.post_step) {
        projected_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
        check(CVodeSetProjFn(mem_, &Cvode::proj), "CVodeSetProjFn");
      }
    } else {
      nls_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
      check(CVodeSetNonlinearSolver(mem_, nls_), "CVodeSetNonlinearSolver");
    }
    if (s.observer) dky_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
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
    if (dky_) N_VDestroy(dky_);
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
  }

  void reset(double t, const Eigen::VectorXd& y) override {
    std::copy(y.data(), y.data() + n_, N_VGetArrayPointer(y_));
    total_before_reset_ = steps;
    check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    check(CVodeSetStopTime(mem_, s_.t_end), "CVodeSetStopTime");
    t_reached_ = t;
    pending_root_.reset();
  }

  double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) override {
    roots.assign(roots_.count, 0);
    return s_.observer ? advance_stepwise(t_stop, y, roots) : advance_normal(t_stop, y, roots);
  }

 private:
  // A root CVODE reported beyond the t_stop of a stepwise advance, returned by a later one.
  struct PendingRoot {
    double t;
    Eigen::VectorXd y;
    std::vector<int> found;
  };

  Settings s_;
  std::size_t n_;
  Function f_;
  RootFunctions roots_;
  std::vector<int> found_;  // CVODE's root information of the last root return
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;    // CVODE's solution vector
  N_Vector dky_ = nullptr;  // the interpolated state at t_stop (observer runs only)
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  Eigen::VectorXd projected_;    // the post-step hook's copy of y inside the projection
  std::string message_;          // CVODE's last error message
  std::exception_ptr pending_;   // an exception thrown inside a callback
  long total_before_reset_ = 0;  // steps before the last reset (CVODE counts from it)
  double t_reached_ = 0;         // stepwise: time of the last step seen by the observer
  std::optional<PendingRoot> pending_root_;

  double advance_normal(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) {
    double t = 0;
    const int flag = CVode(mem_, t_stop, y_, &t, CV_NORMAL);
    finish(flag, t);
    std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, y.data());
    if (flag == CV_ROOT_RETURN) root_info(roots);
    return t;
  }

  // One step at a time towards t_end (the initial step size is chosen for t_end, not t_stop),
  // each accepted step handed to the observer; y(t_stop) from CVODE's interpolant.
  double advance_stepwise(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) {
    if (pending_root_ && pending_root_->t <= t_stop) {
      y = pending_root_->y;
      roots = pending_root_->found;
      const double t = pending_root_->t;
      pending_root_.reset();
      return t;
    }
    while (t_reached_ < t_stop && !pending_root_) {
      double t = 0;
      const int flag = CVode(mem_, s_.t_end, y_, &t, CV_ONE_STEP);
      finish(flag, t);
      if (flag == CV_ROOT_RETURN) {
        std::vector<int> found;
        root_info(found);
        const Eigen::Map<const Eigen::VectorXd> y_root(N_VGetArrayPointer(y_), static_cast<Eigen::Index>(n_));
        if (t <= t_stop) {
          y = y_root;
          roots = found;
          return t;
        }
        pending_root_ = PendingRoot{t, y_root, found};
        break;
      }
      t_reached_ = t;
      s_.observer(t, N_VGetArrayPointer(y_));
    }
    if (t_reached_ == t_stop) {
      std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, y.data());
    } else {
      check(CVodeGetDky(mem_, t_stop, 0, dky_), "CVodeGetDky");
      std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, y.data());
    }
    return t_stop;
  }

  void finish(int flag, double t) {
    rethrow();
    if (flag < 0) throw Error("CVODE failed at t = " + std::to_string(t) + ": " + message_);
    long nst = 0;
    CVodeGetNumSteps(mem_, &nst);
    steps = total_before_reset_ + nst;
  }
  void root_info(std::vector<int>& roots) {
    check(CVodeGetRootInfo(mem_, found_.data()), "CVodeGetRootInfo");
    roots.assign(found_.begin(), found_.end());
  }
  void check(int flag, const char* what) {
    if (flag < 0)
      throw Error(std::string("CVODE: ") + what + " failed (" + std::to_string(flag) + ")" +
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
  // corr = P(y) - y with P the post-step hook; the hook projects err itself (or leaves it).
  static int proj(double t, N_Vector y, N_Vector corr, double, N_Vector err, void* self_) {
    auto* self = static_cast<Cvode*>(self_);
    const double* v = N_VGetArrayPointer(y);
    std::copy(v, v + self->n_, self->projected_.data());
    try {
      self->s_.post_step(t, self->projected_.data(), err ? N_VGetArrayPointer(err) : nullptr);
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

}  // namespace

std::unique_ptr<Integrator> make_cvode(const Settings& s, std::size_t n, Function rhs, RootFunctions roots) {
  return std::make_unique<Cvode>(s, n, std::move(rhs), std::move(roots));
}

}  // namespace kanedyn::integrate
