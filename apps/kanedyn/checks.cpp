#include "checks.hpp"

#include <iostream>

namespace kanedyn::app {

void warn_missing_speeds(const model::Description& d) {
  if (!d.state || !d.state->speeds.empty() || d.speed_names.empty()) return;
  std::cerr << "kanedyn: warning: " << d.state->where.str()
            << ": the state gives no speeds, so every speed starts at 0 (write state: speeds: {"
            << d.speed_names.front() << ": ...} to set them, or {" << d.speed_names.front() << ": 0} to say so)\n";
}

}  // namespace kanedyn::app
