// The viewer page of a run (`--html FILE`): the web/FORMAT.md document built from kanedyn's own
// compiled kinematics (point positions from the pose tape, R_NB from the kinematic tape, at every
// sample), inlined into the template web/dist/template.html embedded in the library at build time.
#pragma once

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/attitude/study.hpp"
#include "kanedyn/dynamics/simulate.hpp"
#include "kanedyn/impulse/solve.hpp"
#include "kanedyn/io/attitude_report.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace kanedyn::io {

// Kind `simulate`: every sample of the run (samples at a repeated time keep the last one, so
// that t increases strictly), its events, and the signals; `signals` are the plotted ones
// (CSV column names; default: the coordinates).
nlohmann::json simulate_view(const CompiledModel& model, const dynamics::Result& result,
                             const std::vector<std::string>& signals);

// Kind `impulse`: the configuration at `state`, every point's velocity before and after, the
// impact impulses (each along the normal the solve evaluated, Result::n_N), speeds and energy.
nlohmann::json impulse_view(const CompiledModel& model, const kane::State& state, const impulse::Problem& problem,
                            const impulse::Result& result);

// Kind `attitude`: one run per controller (the same output times), the target frame (N itself in
// kanedyn's scenarios), settling times as events, and, when given, the Monte Carlo cases.
nlohmann::json attitude_view(const attitude::Scenario& scenario, const std::vector<attitude::Study>& studies,
                             const attitude::MonteCarloSpec* spec = nullptr,
                             const std::vector<MonteCarloReport>* monte_carlo = nullptr);

// The template with `document` inlined (FORMAT.md, "Inlining").
std::string view_page(const nlohmann::json& document);

// view_page written to `path`; throws kanedyn::Error when it cannot be written.
void write_view_page(const std::string& path, const nlohmann::json& document);

}  // namespace kanedyn::io
