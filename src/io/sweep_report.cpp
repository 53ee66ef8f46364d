#include "kanedyn/io/sweep_report.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/io/plot.hpp"

#include <ostream>

namespace kanedyn::io {

using Eigen::Index;

void write_csv(std::ostream& os, const kane::System& s, const impulse::Problem& p, const sensitivity::SweepResult& r) {
  const model::Description& d = s.description();
  std::vector<std::string> outputs;
  for (const auto& u : d.speed_names) outputs.push_back(u + "_after");
  for (const auto& im : p.impacts()) outputs.push_back(im.name);
  os << csv_field(r.variable.name);
  for (const auto& q : d.coordinate_names)
    if (q != r.variable.name) os << ',' << csv_field(q);
  for (const auto& o : outputs) os << ',' << csv_field(o);
  os << ",KE_before,KE_after,energy_lost";
  const bool derivatives = r.d_u_after.size() > 0;
  if (derivatives)
    for (const auto& o : outputs) os << ',' << csv_field("d(" + o + ")/d(" + r.variable.name + ")");
  os << '\n';
  os.precision(10);
  for (Index i = 0; i < r.values.size(); ++i) {
    os << r.values[i];
    for (Index j = 0; j < r.q.cols(); ++j)
      if (d.coordinate_names[static_cast<std::size_t>(j)] != r.variable.name) os << ',' << r.q(i, j);
    for (Index j = 0; j < r.u_after.cols(); ++j) os << ',' << r.u_after(i, j);
    for (Index j = 0; j < r.impulses.cols(); ++j) os << ',' << r.impulses(i, j);
    os << ',' << r.energy(i, 0) << ',' << r.energy(i, 1) << ',' << r.energy(i, 0) - r.energy(i, 1);
    if (derivatives) {
      for (Index j = 0; j < r.d_u_after.cols(); ++j) os << ',' << r.d_u_after(i, j);
      for (Index j = 0; j < r.d_impulses.cols(); ++j) os << ',' << r.d_impulses(i, j);
    }
    os << '\n';
  }
}

namespace {
std::vector<double> column(const Eigen::MatrixXd& m, Index j) { return {m.col(j).data(), m.col(j).data() + m.rows()}; }
}  // namespace

void plot_sweep(const std::string& output, const kane::System& system, const impulse::Problem& problem,
                const sensitivity::SweepResult& r) {
  const std::string& var = r.variable.name;
  const std::vector<double> x(r.values.data(), r.values.data() + r.values.size());
  Figure fig;
  fig.title = system.description().name;
  Panel speeds{"exit speeds", var, "speed after", {}};
  for (Index j = 0; j < r.u_after.cols(); ++j)
    speeds.series.push_back({system.description().speed_names[static_cast<std::size_t>(j)], x, column(r.u_after, j)});
  fig.panels.push_back(speeds);
  if (r.impulses.cols() > 0) {
    Panel impulses{"impact impulses", var, "impulse", {}};
    for (Index j = 0; j < r.impulses.cols(); ++j)
      impulses.series.push_back({problem.impacts()[static_cast<std::size_t>(j)].name, x, column(r.impulses, j)});
    fig.panels.push_back(impulses);
  }
  const Eigen::VectorXd lost = r.energy.col(0) - r.energy.col(1);
  fig.panels.push_back({"kinetic energy",
                        var,
                        "energy",
                        {{"before", x, column(r.energy, 0)},
                         {"after", x, column(r.energy, 1)},
                         {"lost", x, std::vector<double>(lost.data(), lost.data() + lost.size())}}});
  fig.columns = static_cast<int>(fig.panels.size());
  write_plot(fig, output);
}

}  // namespace kanedyn::io
