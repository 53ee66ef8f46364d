// Adaptive integration by SUNDIALS CVODE: BDF with Newton iteration on a dense 13x13 system
// (difference-quotient Jacobian), and CVODE's projection onto |q| = 1 after every step (the
// projection feature requires BDF).
#include "kanedyn/attitude/integrate.hpp"

#include <cvode/cvode.h>
#include <cvode/cvode_proj.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <memory>
#include <string>

namespace kanedyn::attitude {

namespace {

template <class Law>
struct Problem {
  const Plant& plant;
  const Law& law;
  PlantWorkspace& ws;
  double max_drift = 0;
};

StateVector to_state(N_Vector v) { return Eigen::Map<const StateVector>(N_VGetArrayPointer(v)); }

template <class Law>
int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* p = static_cast<Problem<Law>*>(data);
  Eigen::Map<StateVector>(N_VGetArrayPointer(ydot)) = closed_loop(p->plant, p->law, t, to_state(y), p->ws).rate;
  return 0;
}

template <class Law>
int project(sunrealtype, N_Vector y, N_Vector corr, sunrealtype, N_Vector err, void* data) {
  auto* p = static_cast<Problem<Law>*>(data);
  const double* s = N_VGetArrayPointer(y);
  double* c = N_VGetArrayPointer(corr);
  const Eigen::Map<const Eigen::Vector4d> q(s);
  const double n = q.norm();
  p->max_drift = std::max(p->max_drift, std::abs(n - 1));
  for (int i = 0; i < 13; ++i) c[i] = 0;
  Eigen::Map<Eigen::Vector4d> c_q(c);
  c_q = q / n - q;
  if (err) {  // keep only the error component tangent to the unit sphere
    Eigen::Map<Eigen::Vector4d> e(N_VGetArrayPointer(err));
    const Eigen::Vector4d u = q / n;
    e -= u * u.dot(e);
  }
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw Error(std::string("CVODE failed in ") + what + " (flag " + std::to_string(flag) + ")");
}

struct Sundials {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr, dky = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver ls = nullptr;
  void* mem = nullptr;
  ~Sundials() {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (A) SUNMatDestroy(A);
    if (dky) N_VDestroy(dky);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

template <class Law>
Trajectory cvode(const Plant& plant, const Law& law, const StateVector& s0, const IntegratorOptions& o, PlantWorkspace& ws) {
  KANEDYN_THROW_UNLESS(o.tolerance > 0 && o.duration > 0, "tolerance ", o.tolerance, " duration ", o.duration);
  Problem<Law> p{plant, law, ws};
  Sundials sd;
  check(SUNContext_Create(nullptr, &sd.ctx), "SUNContext_Create");
  sd.y = N_VNew_Serial(13, sd.ctx);
  sd.dky = N_VNew_Serial(13, sd.ctx);
  Eigen::Map<StateVector>(N_VGetArrayPointer(sd.y)) = s0;
  sd.mem = CVodeCreate(CV_BDF, sd.ctx);
  check(CVodeInit(sd.mem, rhs<Law>, 0.0, sd.y), "CVodeInit");
  check(CVodeSetUserData(sd.mem, &p), "CVodeSetUserData");
  check(CVodeSStolerances(sd.mem, o.tolerance, o.tolerance), "CVodeSStolerances");
  sd.A = SUNDenseMatrix(13, 13, sd.ctx);
  sd.ls = SUNLinSol_Dense(sd.y, sd.A, sd.ctx);
  check(CVodeSetLinearSolver(sd.mem, sd.ls, sd.A), "CVodeSetLinearSolver");
  check(CVodeSetProjFn(sd.mem, project<Law>), "CVodeSetProjFn");
  check(CVodeSetStopTime(sd.mem, o.duration), "CVodeSetStopTime");
  check(CVodeSetMaxNumSteps(sd.mem, 10000000), "CVodeSetMaxNumSteps");

  Trajectory run;
  const double out_dt = o.output_step > 0 ? o.output_step : o.duration / 1000;
  auto record = [&](double t, const StateVector& s) {
    StateVector sn = s;
    sn.head<4>().normalize();
    run.samples.push_back({t, sn, closed_loop(plant, law, t, sn, ws).u_B});
  };
  record(0, s0);
  double t = 0, u_prev = closed_loop(plant, law, 0, s0, ws).u_B.norm();
  run.peak_torque = closed_loop(plant, law, 0, s0, ws).u_B.cwiseAbs().maxCoeff();
  long next_sample = 1;
  while (t < o.duration) {
    const double t_prev = t;
    check(CVode(sd.mem, o.duration, sd.y, &t, CV_ONE_STEP), "CVode");
    const StateVector s = to_state(sd.y);
    const Eigen::Vector3d u = closed_loop(plant, law, t, s, ws).u_B;
    run.peak_torque = std::max(run.peak_torque, u.cwiseAbs().maxCoeff());
    run.effort += 0.5 * (u_prev + u.norm()) * (t - t_prev);
    u_prev = u.norm();
    for (double ts = out_dt * next_sample; ts < t && ts < o.duration; ts = out_dt * ++next_sample) {
      check(CVodeGetDky(sd.mem, ts, 0, sd.dky), "CVodeGetDky");
      record(ts, to_state(sd.dky));
    }
  }
  record(o.duration, to_state(sd.y));
  long nst = 0, nfe = 0, nfels = 0;
  CVodeGetNumSteps(sd.mem, &nst);
  CVodeGetNumRhsEvals(sd.mem, &nfe);
  CVodeGetNumLinRhsEvals(sd.mem, &nfels);
  run.steps = nst;
  run.rhs_evaluations = nfe + nfels;
  run.max_norm_drift = p.max_drift;
  return run;
}

}  // namespace

Trajectory simulate_cvode(const Plant& plant, const Controller& law, const StateVector& s0, const IntegratorOptions& o,
                   PlantWorkspace& ws) {
  return std::visit([&](const auto& l) { return cvode(plant, l, s0, o, ws); }, law);
}

}  // namespace kanedyn::attitude
