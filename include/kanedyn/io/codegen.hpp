// `kanedyn codegen`: a model's impulse solve as C++ with its sizes and layout fixed, for a caller
// that solves one mechanism many times (a sweep, an optimizer, a controller). The header it writes
// defines NAME::Model (the tapes as straight-line functions, the layout as constants) and
// NAME::solve_impulse / NAME::assemble over kanedyn/codegen/impulse.hpp (docs/codegen.md).
#pragma once

#include "kanedyn/api/compiled_model.hpp"

#include <string>

namespace kanedyn::io {

struct CodegenOptions {
  std::string name;    // the namespace of the generated code: a C++ identifier
  std::string source;  // the model file, for the header's comment
};

// Throws kanedyn::Error for a model the generated code does not cover (no impulse: section, the
// minimal method) or a name that is no identifier.
std::string generate_impulse_header(const CompiledModel& model, const CodegenOptions& options);

}  // namespace kanedyn::io
