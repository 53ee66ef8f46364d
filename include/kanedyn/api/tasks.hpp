// The common tasks over a compiled model, each written once: load (io/load.hpp) → compile → state → impulse / simulate
// / sensitivity / sweep. The command line, the tests' support code and the benchmarks go through these; a new front end
// (Python, a web page) should too. Each call makes its own workspace; for hot loops use the stage functions with a
// workspace kept by the caller (impulse::solve, dynamics::simulate, sensitivity::jacobians), then api/checks.hpp:
// solve_impulse, jacobians and sweep throw kanedyn::Error for a value that is not finite or a grid's unphysical mass.
#pragma once

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/linearize/linearize.hpp"
#include "kanedyn/sensitivity/jacobians.hpp"
#include "kanedyn/sensitivity/optimize.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace kanedyn {

// The model file's `state:` prepared: coordinates solved, constraints checked, dependent speeds
// completed. Throws kanedyn::Error when the model has no `state:` section or it is inconsistent.
kane::State file_state(const CompiledModel& model);

// A state of a caller's values (Python, a program) made ready for a solve: the values the file's
// `state:` writes as expressions followed (but those in `given`: kane::follow_state_expressions),
// then kane::complete_state (solve: the `solve:` coordinates found by Newton from their values;
// check: none solved, the constraints checked), or for kinematic quantities at any configuration
// only the dependent speeds (kane::complete_speeds).
enum class Preparation { solve, check, speeds_only };
void prepare_state(const CompiledModel& model, kane::KinematicsWorkspace& ws, kane::State& state, Preparation how,
                   const std::vector<std::string>& given = {});

// Kane's kinematic quantities at one configuration, each named for its frames (monogram rule):
// Q; C, c of C u + c = 0 and, with constraints, A, B of u_D = A u_I + B; per point its partial
// velocities v_r in N with N components (3 x nu); per body its partial angular velocities w_r in N
// with body components (w_r_B, as the engine keeps them) and with N components (w_r_N = R_NB w_r_B).
struct Kinematics {
  Eigen::MatrixXd Q, C, A;
  Eigen::VectorXd c, B;
  bool constrained = false;                          // A and B are set
  std::vector<Eigen::MatrixXd> v_r_N, w_r_B, w_r_N;  // by point, by body, by body
};
Kinematics kinematics_at(const CompiledModel& model, kane::KinematicsWorkspace& ws, const kane::State& state);

// The model's impulse problem by `method` when given, else the file's (a copy: the problem the
// model holds is by its file's method).
impulse::Problem impulse_problem(const CompiledModel& model, std::optional<impulse::Method> method = std::nullopt);

// The model's impulse problem solved at `state` (by `method` when given, else the file's), or
// `problem` (one of impulse_problem's) solved there.
impulse::Result solve_impulse(const CompiledModel& model, const kane::State& state,
                              std::optional<impulse::Method> method = std::nullopt);
impulse::Result solve_impulse(const CompiledModel& model, const kane::State& state, const impulse::Problem& problem);

// The model's `simulate:` run from `start` (a state made ready by kane::complete_state; the file's
// state when null), with `simulate.active` in force.
dynamics::Result simulate(const CompiledModel& model, const dynamics::Options& options = {},
                          const kane::State* start = nullptr);

// Every sensitivity variable of the model's impulse problem (needs CompileOptions::tangents).
std::vector<sensitivity::Variable> sensitivity_variables(const CompiledModel& model);

// The exit speeds' and impulses' derivatives with respect to `variables` (all when empty) at `state`.
sensitivity::Jacobians jacobians(const CompiledModel& model, const kane::State& state,
                                 const std::vector<sensitivity::Variable>& variables = {});

// What a design study over the model's impulse problem starts from: the model compiled with
// tangents, its file state and every sensitivity variable (the sensitivity, sweep and optimize
// commands). The references point into the model's shared, immutable parts. A model file's:
// kanedyn::design_study (io/load.hpp).
struct DesignStudy {
  explicit DesignStudy(CompiledModel compiled);
  CompiledModel model;
  const kane::System& system;
  const impulse::Problem& problem;
  const sensitivity::Tangents& tangents;
  kane::State state;
  std::vector<sensitivity::Variable> variables;
};

// The impulse problem on a grid of one state variable ("NAME=FROM:TO:COUNT", named `option` in
// messages), from the file's state.
sensitivity::SweepResult sweep(const CompiledModel& model, const std::string& range, const std::string& option,
                               std::size_t threads, bool derivatives);

// A design study's optimum: `objective` (an expression in exit speeds, impulses and energies)
// minimized or maximized over the bounds "NAME=FROM:TO" of `over` (independent coordinates,
// parameters, independent speeds before; each named once, each checked physical over its range)
// by NLopt's `algorithm` (slsqp or mma). The option names appear in messages.
struct OptimizeRequest {
  std::string objective;
  bool maximize = false;
  std::vector<std::string> over;
  std::string algorithm = "slsqp";
  std::string objective_option = "--minimize", over_option = "--over";
};
struct Optimization {
  sensitivity::Objective objective;
  std::vector<sensitivity::Bound> bounds;
  sensitivity::OptimizeOptions options;
  sensitivity::OptimizeResult result;  // with the warnings of the solve at the optimum
};
Optimization optimize(const DesignStudy& study, const OptimizeRequest& request);

// The impulse problem at each row of `values` (a column per name of `names`: independent
// coordinates, parameters, independent speeds before) from `state`: the loop of every sweep and
// batch (sensitivity::batch), with its checks and warnings. Needs CompileOptions::tangents.
// `options.context` names the caller in messages ("impulse_batch at point 3 (q1 = 0.2): ...").
sensitivity::BatchResult batch(const CompiledModel& model, const kane::State& state,
                               const std::vector<sensitivity::Variable>& variables, const Eigen::MatrixXd& values,
                               const sensitivity::BatchOptions& options);
// The variables of a batch by name; throws kanedyn::Error naming what a name is instead (a solved
// coordinate, a dependent speed, unknown: with the nearest name), `context` first.
std::vector<sensitivity::Variable> batch_variables(const CompiledModel& model, const std::vector<std::string>& names,
                                                   const std::string& context);

// Linearization (needs CompileOptions::linearization): the coordinates the state's `solve:`
// determines, the selection of the file's `linearize:` section, the linear model at `state`, and
// the linear models on a grid "NAME=FROM:TO:COUNT" of a parameter, coordinate or speed.
std::vector<std::size_t> solved_coordinates(const CompiledModel& model);
linearize::Selection file_selection(const CompiledModel& model);
linearize::LinearModel linearize_at(const CompiledModel& model, const kane::State& state,
                                    const linearize::Selection& selection);
linearize::VaryResult linearize_along(const CompiledModel& model, const kane::State& state,
                                      const linearize::Selection& selection, const std::string& range,
                                      const std::string& option);

}  // namespace kanedyn
