// "Did you mean" for every name a user types (model and scenario keys, frames, points, speeds,
// bodies, coordinates, parameters, functions, command-line names): one rule for what counts as
// close and one wording, so all look-ups read alike. Depends on nothing but error.hpp, so every
// module may use it.
#pragma once

#include "kanedyn/error.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace kanedyn {

// Levenshtein distance (insertions, deletions, substitutions).
std::size_t edit_distance(const std::string& a, const std::string& b);

// The candidate nearest to `name`, or "" when none is within max(2, |name| / 2) edits.
std::string nearest_of(const std::string& name, const std::vector<std::string>& candidates);

// "; did you mean 'X<suffix>'?" for the nearest candidate X, or "" when none is close. `suffix`
// decorates the suggestion (a coordinate suggested as its rate: "q1" + "'").
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates,
                         const std::string& suffix = "");

// `name` when it is one of `names`; otherwise an Error at `where`:
// "<what>: unknown <kind> '<name>'; did you mean '<nearest>'?".
const std::string& known_name(const std::string& name, const std::vector<std::string>& names, const std::string& kind,
                              const std::string& what, const Location& where);

}  // namespace kanedyn
