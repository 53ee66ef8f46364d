// Output of `kanedyn linearize`: the linear model as a table, JSON (stable keys,
// docs/model-format.md) and CSV; eigenvalues against a parameter as CSV, JSON and a plot.
#pragma once

#include "kanedyn/linearize/linearize.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <string>

namespace kanedyn::io {

void print_linearization(std::ostream& os, const std::string& model_name, const linearize::LinearModel& lm);
nlohmann::json linearization_json(const std::string& model_name, const linearize::LinearModel& lm);
// One row per matrix entry: matrix,row,column,value (A, B, then M, C, K, F when second order),
// then the eigenvalues: eigenvalue,k,,re,im.
void write_linearization_csv(std::ostream& os, const linearize::LinearModel& lm);

// The crossings of zero by real parts, as lines of text.
void print_crossings(std::ostream& os, const linearize::VaryResult& r);
nlohmann::json vary_json(const std::string& model_name, const linearize::VaryResult& r);
// A header row, then per value: the value, then re, im of each eigenvalue (decreasing real part).
void write_vary_csv(std::ostream& os, const linearize::VaryResult& r);
// Real and imaginary parts of the eigenvalues against the variable, the crossings marked.
void plot_eigenvalues(const std::string& output, const std::string& model_name, const linearize::VaryResult& r);

}  // namespace kanedyn::io
