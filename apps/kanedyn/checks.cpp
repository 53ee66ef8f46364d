#include "checks.hpp"

#include <iostream>

namespace kanedyn::app {

void check_output_options(const CLI::App& cmd, const std::vector<OutputOption>& options) {
  std::vector<io::OutputPath> given;
  for (const OutputOption& o : options) {
    const CLI::Option* opt = cmd.get_option(o.name);
    if (opt->count() == 0) continue;
    given.push_back({o.name, opt->results().empty() ? std::string() : opt->results().back(), o.kind});
  }
  io::check_output_paths(given);
}

void print_warnings(const std::vector<std::string>& warnings, const std::string& prefix) {
  for (const auto& w : warnings) std::cerr << "kanedyn: warning: " << prefix << w << "\n";
}

void print_warnings(const std::vector<sensitivity::BatchWarning>& warnings, const sensitivity::Variable& variable,
                    const Eigen::VectorXd& values, const std::string& option) {
  // A grid of 10^6 points may warn at each: the first few say what, the count says how widely.
  constexpr std::size_t kShown = 5;
  for (std::size_t i = 0; i < warnings.size() && i < kShown; ++i)
    std::cerr << "kanedyn: warning: at " << option << " " << variable.name << " = "
              << values[static_cast<Eigen::Index>(warnings[i].point)] << ": " << warnings[i].message << "\n";
  if (warnings.size() > kShown)
    std::cerr << "kanedyn: warning: ... and " << warnings.size() - kShown << " more warnings at other grid points\n";
}

void warn_missing_speeds(const CompiledModel& model) {
  if (auto w = missing_speeds_warning(model)) print_warnings({*w});
}

}  // namespace kanedyn::app
