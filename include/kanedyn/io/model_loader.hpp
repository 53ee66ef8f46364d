// Model files (format 1, docs/model-format.md) into a Description. Every error names the file,
// the line and column, the offending name and what was expected.
#pragma once

#include "kanedyn/io/yaml.hpp"
#include "kanedyn/model/description.hpp"

#include <string>
#include <utility>
#include <vector>

namespace kanedyn::io {

// NAME=VALUE pairs from the command line (--set): a parameter, a state coordinate or speed, or
// `time`. Applied as the file is read, so checks see the overridden values.
using Overrides = std::vector<std::pair<std::string, double>>;
Overrides parse_overrides(const std::vector<std::string>& assignments);

model::Description load_model(const std::string& path, const Overrides& overrides = {});
model::Description load_model_from_string(const std::string& yaml, const std::string& name_for_errors,
                                          const Overrides& overrides = {});

}  // namespace kanedyn::io
