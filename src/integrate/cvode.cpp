// SUNDIALS CVODE: BDF (dense Newton, finite-difference Jacobian) or Adams (fixed-point), roots by
// CVODE's root finder, the post-step hook as CVODE's projection (BDF only).
#include "sundials_driver.hpp"

#include "kanedyn/error.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <utility>

namespace kanedyn::integrate {

namespace {

class Cvode final : public detail::SundialsDriver {
 public:
  Cvode(const Settings& s, std::size_t n, Function rhs, RootFunctions roots)
      : SundialsDriver("CVODE", s, n, std::move(rhs), std::move(roots)) {
    mem_ = CVodeCreate(s.method == Method::bdf ? CV_BDF : CV_ADAMS, ctx_);
    if (!mem_) throw Error("CVODE could not be created");
    check(CVodeInit(mem_, &SundialsDriver::rhs, 0.0, y_), "CVodeInit");
    check(CVodeSetErrHandlerFn(mem_, &SundialsDriver::on_error, this), "CVodeSetErrHandlerFn");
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
    if (roots_.count) {
      check(CVodeRootInit(mem_, static_cast<int>(roots_.count), &SundialsDriver::root), "CVodeRootInit");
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
  }
  Cvode(const Cvode&) = delete;
  Cvode& operator=(const Cvode&) = delete;

 private:
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  SUNNonlinearSolver nls_ = nullptr;
  Eigen::VectorXd projected_;  // the post-step hook's copy of y inside the projection

  Stop evolve(double tout, bool one_step, double& t) override {
    const int flag = CVode(mem_, tout, y_, &t, one_step ? CV_ONE_STEP : CV_NORMAL);
    finish(flag, t);
    return flag == CV_ROOT_RETURN ? Stop::root : Stop::reached;
  }
  void dky(double t, N_Vector out) override { check(CVodeGetDky(mem_, t, 0, out), "CVodeGetDky"); }
  void root_info(int* found) override { check(CVodeGetRootInfo(mem_, found), "CVodeGetRootInfo"); }
  long num_steps() override {
    long nst = 0;
    CVodeGetNumSteps(mem_, &nst);
    return nst;
  }
  void reinit(double t) override {
    check(CVodeReInit(mem_, t, y_), "CVodeReInit");
    check(CVodeSetStopTime(mem_, s_.t_end), "CVodeSetStopTime");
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
};

}  // namespace

std::unique_ptr<Integrator> make_cvode(const Settings& s, std::size_t n, Function rhs, RootFunctions roots) {
  return std::make_unique<Cvode>(s, n, std::move(rhs), std::move(roots));
}

}  // namespace kanedyn::integrate
