// "Did you mean" for every name a user types (model and scenario keys, frames, points, speeds,
// bodies, coordinates, parameters, command-line names): one rule for what counts as close and one
// wording, so all look-ups read alike.
#pragma once

#include "kanedyn/error.hpp"

#include <string>
#include <vector>

namespace kanedyn::io {

// "; did you mean 'X<suffix>'?" for the candidate X nearest to `name` (edit distance, the rule of
// symbolic::nearest_of), or "" when none is reasonably close. `suffix` decorates the suggestion
// (a coordinate suggested as its rate: "q1" + "'").
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates,
                         const std::string& suffix = "");

// `name` when it is one of `names`; otherwise an Error at `where`:
// "<what>: unknown <kind> '<name>'; did you mean '<nearest>'?".
const std::string& known_name(const std::string& name, const std::vector<std::string>& names, const std::string& kind,
                              const std::string& what, const Location& where);

}  // namespace kanedyn::io
