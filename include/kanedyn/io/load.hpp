// Loading is io: a model file read (io::load_model) and compiled (kanedyn::compile_model) in one
// call. It lives here, above api, because api does not read files: the io reports read compiled
// models (io → api), so api including io would close a cycle (docs/architecture.md).
//
//   const kanedyn::CompiledModel m = kanedyn::load("examples/fourbar.yaml");
#pragma once

#include "kanedyn/api/tasks.hpp"

#include <string>
#include <utility>
#include <vector>

namespace kanedyn {

// NAME=VALUE overrides (--set) of parameters and state values, applied as the file is read (the
// type of io::Overrides).
using Overrides = std::vector<std::pair<std::string, double>>;

// Loads a model file (docs/model-format.md) and compiles it. Throws kanedyn::Error located in
// the file for anything wrong with it.
CompiledModel load(const std::string& path, const Overrides& overrides = {}, const CompileOptions& options = {});
// The same from YAML text; `name` stands for the file in messages.
CompiledModel loads(const std::string& yaml, const std::string& name = "<string>", const Overrides& overrides = {},
                    const CompileOptions& options = {});

// The design study (api/tasks.hpp) of a model file, compiled with tangents.
DesignStudy design_study(const std::string& path, const Overrides& overrides = {});

}  // namespace kanedyn
