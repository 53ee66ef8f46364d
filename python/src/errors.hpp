// How kanedyn's C++ failures reach Python: kanedyn.ModelError for a model that cannot be read or
// compiled (with the file, line and column), kanedyn.SolveError for a numeric call that fails (a
// singular matrix, Newton not converging), KeyboardInterrupt when Ctrl-C stops a long call.
#pragma once

#include "kanedyn/error.hpp"

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace kanedyn::python {

// A kanedyn::Error raised by a numeric call: translated to kanedyn.SolveError, keeping its
// location (e.g. the `state:` section whose `solve:` Newton could not meet).
struct SolveFailure {
  Error error;
};

// Thrown by a long call once PyErr_CheckSignals has set the Python error (KeyboardInterrupt).
struct Interrupted {};

// Runs f, turning kanedyn::Error into SolveFailure.
template <typename F>
auto numeric(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error& e) {
    throw SolveFailure{e};
  }
}

// With the GIL held: true (and the Python error set) when a signal handler raised, e.g. Ctrl-C.
bool interrupted();

void register_errors(pybind11::module_& m);

// With the GIL held: each of a solve's warnings as a kanedyn.KanedynWarning (what the command line
// prints as "kanedyn: warning: ..."), `prefix` before each.
void warn(const std::vector<std::string>& messages, const std::string& prefix = "");

}  // namespace kanedyn::python
