// Stage: study. Everything a sensitivity, sweep or optimization of a model's impulse problem needs,
// built once from a Description: the System, the prepared state, the Problem, the Tangents and the
// variables. Immutable after construction; each thread adds its own sensitivity::Workspace.
#pragma once

#include "kanedyn/sensitivity/jacobians.hpp"

namespace kanedyn::sensitivity {

struct Study {
  // Throws kanedyn::Error (with the file) when the model has no impulse: or no state: section.
  explicit Study(const model::Description& description);

  kane::System system;
  kane::State state;
  impulse::Problem problem;
  Tangents tangents;
  std::vector<Variable> variables;
};

}  // namespace kanedyn::sensitivity
