// What the SUNDIALS integrators (CVODE, ARKODE's ERKStep) share: the solution vector, the C
// callbacks (exceptions are parked and rethrown after SUNDIALS returns), and the two ways of
// advancing. Without an observer the solver runs to each t_stop in its normal mode; with one it
// steps one step at a time so that every accepted step is seen, and interpolates the state at
// t_stop. Private to src/integrate.
#pragma once

#include "stages.hpp"

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::integrate::detail {

class SundialsDriver : public Integrator {
 public:
  void reset(double t, const Eigen::VectorXd& y) final;
  double advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) final;

 protected:
  enum class Stop { reached, root };

  // name: the solver's name in error messages ("CVODE", "ARKODE").
  SundialsDriver(const char* name, const Settings& s, std::size_t n, Function rhs, RootFunctions roots);
  ~SundialsDriver() override;
  SundialsDriver(const SundialsDriver&) = delete;
  SundialsDriver& operator=(const SundialsDriver&) = delete;

  // The solver's own calls, by the derived class. evolve: towards tout in normal mode or one step,
  // y_ and t the state reached; throws on failure (through finish()).
  virtual Stop evolve(double tout, bool one_step, double& t) = 0;
  virtual void dky(double t, N_Vector out) = 0;  // the interpolated state at t
  virtual void root_info(int* found) = 0;        // the solver's root information
  virtual long num_steps() = 0;                  // accepted steps since the last reset
  virtual void reinit(double t) = 0;             // start again from (t, y_), stop time t_end

  // After each solver call: rethrows a callback's exception, throws on flag < 0, counts steps.
  void finish(int flag, double t);
  void check(int flag, const char* what);

  // C callbacks, with this object as user data. rhs returns 1 (recoverable: the solver retries
  // with a smaller step) for a non-finite derivative.
  static int rhs(double t, N_Vector y, N_Vector ydot, void* self);
  static int root(double t, N_Vector y, double* g, void* self);
  static void on_error(int code, const char* module, const char* function, char* msg, void* self);

  const char* name_;
  Settings s_;
  std::size_t n_;
  Function f_;
  RootFunctions roots_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;        // the solver's solution vector
  std::exception_ptr pending_;  // an exception thrown inside a callback

 private:
  // A root the solver reported beyond the t_stop of a stepwise advance, returned by a later one.
  struct PendingRoot {
    double t;
    Eigen::VectorXd y;
    std::vector<int> found;
  };

  double advance_normal(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots);
  double advance_stepwise(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots);
  void found_roots(std::vector<int>& roots);

  std::vector<int> found_;       // the solver's root information of the last root return
  N_Vector dky_ = nullptr;       // the interpolated state at t_stop (observer runs only)
  std::string message_;          // the solver's last error message
  long total_before_reset_ = 0;  // steps before the last reset (the solver counts from it)
  double t_reached_ = 0;         // stepwise: time of the last step seen by the observer
  std::optional<PendingRoot> pending_root_;
};

}  // namespace kanedyn::integrate::detail
