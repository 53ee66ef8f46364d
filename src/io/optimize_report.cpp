#include "kanedyn/io/optimize_report.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/io/plot.hpp"
#include "kanedyn/sensitivity/sweep.hpp"

#include <algorithm>
#include <iomanip>
#include <ostream>

namespace kanedyn::io {

nlohmann::json optimize_json(const sensitivity::Objective& objective, const std::vector<sensitivity::Bound>& bounds,
                             const sensitivity::OptimizeOptions& opt, const sensitivity::OptimizeResult& r) {
  nlohmann::json out;
  out["objective"] = {
      {"expression", objective.text()}, {"sense", opt.maximize ? "maximize" : "minimize"}, {"value", r.objective}};
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    out["optimum"][bounds[i].variable.name] = r.x[i];
    out["gradient"][bounds[i].variable.name] = r.gradient[static_cast<Eigen::Index>(i)];
  }
  out["gradient_norm"] = r.gradient_norm;
  out["projected_gradient_norm"] = r.projected_gradient_norm;
  out["evaluations"] = r.evaluations;
  out["status"] = r.status;
  return out;
}

void print_optimize(std::ostream& os, const sensitivity::Objective& objective,
                    const std::vector<sensitivity::Bound>& bounds, const sensitivity::OptimizeOptions& opt,
                    const sensitivity::OptimizeResult& r) {
  os << std::setprecision(10) << (opt.maximize ? "maximize " : "minimize ") << objective.text() << " (" << opt.algorithm
     << ", analytic gradient)\n";
  for (std::size_t i = 0; i < bounds.size(); ++i)
    os << "  " << bounds[i].variable.name << " = " << r.x[i] << "   in [" << bounds[i].lower << ", " << bounds[i].upper
       << "], d objective/d " << bounds[i].variable.name << " = " << r.gradient[static_cast<Eigen::Index>(i)] << "\n";
  os << "  objective = " << r.objective << "\n  gradient norm = " << r.gradient_norm
     << " (without components held by an active bound: " << r.projected_gradient_norm << ")\n  " << r.evaluations
     << " evaluations, " << r.status << "\n";
}

void plot_optimize(const std::string& output, const kane::System& system, const impulse::Problem& problem,
                   const sensitivity::Tangents& tangents, const sensitivity::Objective& objective,
                   const std::vector<sensitivity::Bound>& bounds, const sensitivity::OptimizeOptions& opt,
                   const sensitivity::OptimizeResult& r, std::size_t points) {
  Figure fig;
  fig.title = (opt.maximize ? "maximize " : "minimize ") + objective.text();
  sensitivity::ObjectiveScratch scratch(objective);
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    const sensitivity::Range range{bounds[i].variable.name, bounds[i].lower, bounds[i].upper, points};
    const auto s = sensitivity::sweep(system, problem, tangents, r.state, bounds[i].variable, range, 2, false);
    Series curve{objective.text(), {}, {}};
    for (Eigen::Index p = 0; p < s.values.size(); ++p) {
      curve.x.push_back(s.values[p]);
      curve.y.push_back(sensitivity::objective_value(objective, scratch, s.u_after.row(p).transpose(),
                                                     s.impulses.row(p).transpose(), s.energy(p, 0), s.energy(p, 1)));
    }
    // The optimum as a vertical line across the curve's range.
    const auto [lo, hi] = std::minmax_element(curve.y.begin(), curve.y.end());
    Series optimum{"optimum", {r.x[i], r.x[i]}, {*lo, *hi}};
    fig.panels.push_back(
        {"along " + bounds[i].variable.name, bounds[i].variable.name, objective.text(), {curve, optimum}});
  }
  fig.columns = static_cast<int>(std::min<std::size_t>(bounds.size(), 3));
  write_plot(fig, output);
}

}  // namespace kanedyn::io
