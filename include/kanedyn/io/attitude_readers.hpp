// Readers of the attitude module's input files (docs/attitude.md): scenario files ("Scenario
// files": one plant and initial state, the laws to compare, integration settings, Monte Carlo
// ranges) and gain-design files ("Gain design"). Every error names the file, line and column, the
// offending key and what was expected.
#pragma once

#include "kanedyn/attitude/design.hpp"
#include "kanedyn/attitude/scenario.hpp"

#include <string>

namespace kanedyn::io {

attitude::Scenario load_scenario(const std::string& path);
attitude::Scenario load_scenario_from_string(const std::string& yaml, const std::string& name_for_errors);

attitude::DesignSpec load_design_spec(const std::string& path);
attitude::DesignSpec load_design_spec_from_string(const std::string& yaml, const std::string& name_for_errors);

}  // namespace kanedyn::io
