// SUNDIALS ARKODE ERKStep: the Dormand–Prince 5(4) pair with adaptive steps, roots by ARKODE's
// root finder on its Hermite interpolant. For non-stiff motion: no Jacobian, no nonlinear solve,
// six right-hand sides per step (first same as last). Dormand–Prince, not ARKODE's Verner 6(5):
// on the whipping chain of bench_dynamics Verner takes more steps and conserves energy worse
// (docs/performance.md, "Figures behind choices in the code").
#include "sundials_driver.hpp"

#include "kanedyn/error.hpp"

#include <arkode/arkode_erkstep.h>

#include <utility>

namespace kanedyn::integrate {

namespace {

class Erk final : public detail::SundialsDriver {
 public:
  Erk(const Settings& s, std::size_t n, Function rhs, RootFunctions roots)
      : SundialsDriver("ARKODE", s, n, std::move(rhs), std::move(roots)) {
    mem_ = ERKStepCreate(&SundialsDriver::rhs, 0.0, y_, ctx_);
    if (!mem_) throw Error("ARKODE could not be created");
    check(ERKStepSetErrHandlerFn(mem_, &SundialsDriver::on_error, this), "ERKStepSetErrHandlerFn");
    check(ERKStepSetUserData(mem_, this), "ERKStepSetUserData");
    check(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSStolerances(mem_, s.rtol, s.atol), "ERKStepSStolerances");
    check(ERKStepSetMaxNumSteps(mem_, 100000000), "ERKStepSetMaxNumSteps");
    if (roots_.count) {
      check(ERKStepRootInit(mem_, static_cast<int>(roots_.count), &SundialsDriver::root), "ERKStepRootInit");
      std::vector<int> dir = roots_.direction;
      check(ERKStepSetRootDirection(mem_, dir.data()), "ERKStepSetRootDirection");
      check(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
    }
  }

  ~Erk() override { ERKStepFree(&mem_); }
  Erk(const Erk&) = delete;
  Erk& operator=(const Erk&) = delete;

 private:
  void* mem_ = nullptr;

  Stop evolve(double tout, bool one_step, double& t) override {
    const int flag = ERKStepEvolve(mem_, tout, y_, &t, one_step ? ARK_ONE_STEP : ARK_NORMAL);
    finish(flag, t);
    return flag == ARK_ROOT_RETURN ? Stop::root : Stop::reached;
  }
  void dky(double t, N_Vector out) override { check(ERKStepGetDky(mem_, t, 0, out), "ERKStepGetDky"); }
  void root_info(int* found) override { check(ERKStepGetRootInfo(mem_, found), "ERKStepGetRootInfo"); }
  long num_steps() override {
    long nst = 0;
    ERKStepGetNumSteps(mem_, &nst);
    return nst;
  }
  // ReInit, unlike Reset, also forgets the step size: a jump of the state or the mode needs a new
  // initial step estimate, as CVODE's CVodeReInit gives.
  void reinit(double t) override {
    check(ERKStepReInit(mem_, &SundialsDriver::rhs, t, y_), "ERKStepReInit");
    check(ERKStepSetStopTime(mem_, s_.t_end), "ERKStepSetStopTime");
  }
};

}  // namespace

std::unique_ptr<Integrator> make_erk(const Settings& s, std::size_t n, Function rhs, RootFunctions roots) {
  return std::make_unique<Erk>(s, n, std::move(rhs), std::move(roots));
}

}  // namespace kanedyn::integrate
