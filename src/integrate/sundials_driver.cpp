#include "sundials_driver.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace kanedyn::integrate::detail {

SundialsDriver::SundialsDriver(const char* name, const Settings& s, std::size_t n, Function rhs, RootFunctions roots)
    : name_(name), s_(s), n_(n), f_(std::move(rhs)), roots_(std::move(roots)), found_(roots_.count) {
  check(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create");
  y_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
  N_VConst(0.0, y_);
  if (s.observer) dky_ = N_VNew_Serial(static_cast<sunindextype>(n), ctx_);
}

SundialsDriver::~SundialsDriver() {
  if (dky_) N_VDestroy(dky_);
  N_VDestroy(y_);
  SUNContext_Free(&ctx_);
}

void SundialsDriver::reset(double t, const Eigen::VectorXd& y) {
  std::copy(y.data(), y.data() + n_, N_VGetArrayPointer(y_));
  total_before_reset_ = steps;
  reinit(t);
  t_reached_ = t;
  pending_root_.reset();
}

double SundialsDriver::advance(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) {
  roots.assign(roots_.count, 0);
  return s_.observer ? advance_stepwise(t_stop, y, roots) : advance_normal(t_stop, y, roots);
}

double SundialsDriver::advance_normal(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) {
  double t = 0;
  const Stop stop = evolve(t_stop, false, t);
  std::copy(N_VGetArrayPointer(y_), N_VGetArrayPointer(y_) + n_, y.data());
  if (stop == Stop::root) found_roots(roots);
  return t;
}

// One step at a time towards t_end (the initial step size is chosen for t_end, not t_stop), each
// accepted step handed to the observer; y(t_stop) from the solver's interpolant.
double SundialsDriver::advance_stepwise(double t_stop, Eigen::VectorXd& y, std::vector<int>& roots) {
  if (pending_root_ && pending_root_->t <= t_stop) {
    y = pending_root_->y;
    roots = pending_root_->found;
    const double t = pending_root_->t;
    pending_root_.reset();
    return t;
  }
  while (t_reached_ < t_stop && !pending_root_) {
    double t = 0;
    if (evolve(s_.t_end, true, t) == Stop::root) {
      std::vector<int> found;
      found_roots(found);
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
    dky(t_stop, dky_);
    std::copy(N_VGetArrayPointer(dky_), N_VGetArrayPointer(dky_) + n_, y.data());
  }
  return t_stop;
}

void SundialsDriver::found_roots(std::vector<int>& roots) {
  root_info(found_.data());
  roots.assign(found_.begin(), found_.end());
}

void SundialsDriver::finish(int flag, double t) {
  if (pending_) std::rethrow_exception(std::exchange(pending_, nullptr));
  if (flag < 0) throw Error(std::string(name_) + " failed at t = " + std::to_string(t) + ": " + message_);
  steps = total_before_reset_ + num_steps();
}

void SundialsDriver::check(int flag, const char* what) {
  if (flag < 0)
    throw Error(std::string(name_) + ": " + what + " failed (" + std::to_string(flag) + ")" +
                (message_.empty() ? "" : ": " + message_));
}

int SundialsDriver::rhs(double t, N_Vector y, N_Vector ydot, void* self_) {
  auto* self = static_cast<SundialsDriver*>(self_);
  try {
    self->f_(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
  const double* d = N_VGetArrayPointer(ydot);
  for (std::size_t i = 0; i < self->n_; ++i)
    if (!std::isfinite(d[i])) return 1;
  return 0;
}

int SundialsDriver::root(double t, N_Vector y, double* g, void* self_) {
  auto* self = static_cast<SundialsDriver*>(self_);
  try {
    self->roots_.evaluate(t, N_VGetArrayPointer(y), g);
  } catch (...) {
    self->pending_ = std::current_exception();
    return -1;
  }
  return 0;
}

void SundialsDriver::on_error(int, const char*, const char* function, char* msg, void* self_) {
  static_cast<SundialsDriver*>(self_)->message_ = std::string(function) + ": " + msg;
}

}  // namespace kanedyn::integrate::detail
