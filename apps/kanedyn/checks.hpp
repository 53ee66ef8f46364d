// What the command line adds to the library's checks (kanedyn/api/checks.hpp): the --set values
// repeated in a solve's error, and the warning for a state without speeds.
#pragma once

#include "kanedyn/api/checks.hpp"
#include "kanedyn/api/tasks.hpp"
#include "kanedyn/error.hpp"
#include "kanedyn/io/output_path.hpp"

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace kanedyn::app {

// Runs f; an unlocated kanedyn::Error from it (a result that is not finite, an unphysical grid
// value) is rethrown with the --set assignments in force appended: "(inputs given: --set u4=1e308)".
template <typename F>
auto naming_sets(const std::vector<std::string>& sets, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    if (sets.empty() || !e.where().file.empty()) throw;
    std::string message = e.message() + " (inputs given:";
    for (const auto& s : sets) message += " --set " + s;
    throw Error(message + ")");
  }
}

// The output options of `cmd` that the user gave (an option given as '' counts: CLI11 leaves its
// string empty, as if it were not given), checked by io::check_output_paths before the run.
struct OutputOption {
  const char* name;  // the option's long name: "--csv"
  io::OutputKind kind = io::OutputKind::file;
};
void check_output_options(const CLI::App& cmd, const std::vector<OutputOption>& options);

// The stage's warnings on stderr as "kanedyn: warning: PREFIX MESSAGE".
void print_warnings(const std::vector<std::string>& warnings, const std::string& prefix = "");

// A batch's or sweep's warnings, by grid point: the first few in full, then how many more.
void print_warnings(const std::vector<sensitivity::BatchWarning>& warnings, const sensitivity::Variable& variable,
                    const Eigen::VectorXd& values, const std::string& option);

// A warning on stderr when the model has speeds but its state: gives none (all start at 0).
void warn_missing_speeds(const CompiledModel& model);

}  // namespace kanedyn::app
