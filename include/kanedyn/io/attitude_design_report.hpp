// Output of `kanedyn attitude design`: the chosen gains, their trade-offs and the Monte Carlo
// check, as text and JSON (stable keys, docs/attitude.md "Gain design").
#pragma once

#include "kanedyn/attitude/design.hpp"

#include <nlohmann/json.hpp>

#include <iosfwd>
#include <optional>

namespace kanedyn::io {

nlohmann::json design_json(const attitude::DesignSpec& spec, const attitude::Design& design,
                           const std::optional<attitude::DesignCheck>& check);
void print_design(std::ostream& os, const attitude::DesignSpec& spec, const attitude::Design& design,
                  const std::optional<attitude::DesignCheck>& check);

}  // namespace kanedyn::io
