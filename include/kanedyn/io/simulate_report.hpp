// Output of `kanedyn simulate`: the JSON summary (stable keys, docs/model-format.md), the time
// series as CSV (t, q, u, energy, constraint residuals), the event log, and plots of chosen
// signals through gnuplot.
#pragma once

#include "kanedyn/dynamics/simulate.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <vector>

namespace kanedyn::io {

nlohmann::json simulate_json(const dynamics::Equations& eq, const dynamics::Result& result);

// Header t, q..., u..., energy, residual_position, residual_velocity; one row per sample.
void write_csv(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& result);

void print_event_log(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& result);

// The readable summary: model, final time, steps, energy, constraint residual, final state, then
// the event log.
void print_summary(std::ostream& os, const dynamics::Equations& eq, const dynamics::Result& result);

// One panel per signal (a column name of the CSV) against t; default: the coordinates.
void plot_signals(const dynamics::Equations& eq, const dynamics::Result& result,
                  const std::vector<std::string>& signals, const std::string& output);

}  // namespace kanedyn::io
