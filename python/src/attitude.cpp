// kanedyn.attitude's core: a scenario's studies (kanedyn::attitude_studies: run, metrics,
// linearization, J_max by formula and bisection) or its Monte Carlo summary
// (kanedyn::attitude_monte_carlo), the pipelines the `attitude` command runs, as the JSON the
// command writes, plus each study's time history as arrays; their warnings as KanedynWarning.
#include "errors.hpp"
#include "gil.hpp"

#include "kanedyn/api/attitude_tasks.hpp"
#include "kanedyn/io/attitude_readers.hpp"
#include "kanedyn/io/attitude_report.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

namespace py = pybind11;
using Eigen::Index;

namespace kanedyn::python {

namespace {
attitude::Scenario scenario_of(const std::string& source, bool is_text, const std::string& name) {
  return is_text ? io::load_scenario_from_string(source, name) : io::load_scenario(source);
}

// Each sample as a row [t, η, ε (3), ω_NB_B (3), x (3), ξ (3), u_B (3)].
Eigen::MatrixXd history(const attitude::Trajectory& run) {
  Eigen::MatrixXd h(static_cast<Index>(run.samples.size()), 17);
  for (Index i = 0; i < h.rows(); ++i) {
    const auto& s = run.samples[static_cast<std::size_t>(i)];
    h(i, 0) = s.t;
    h.row(i).segment<13>(1) = s.s.transpose();
    h.row(i).segment<3>(14) = s.u_B.transpose();
  }
  return h;
}
}  // namespace

void bind_attitude(py::module_& mod) {
  mod.def(
      "attitude_studies",
      [](const std::string& source, bool is_text, const std::string& name) {
        const attitude::Scenario sc = scenario_of(source, is_text, name);
        AttitudeStudyOptions options;
        options.after_controller = [] {  // Ctrl-C stops between controllers
          AcquiredGil acquire;
          if (interrupted()) throw Interrupted{};
        };
        std::vector<attitude::Study> studies;
        {
          ReleasedGil release;
          studies = numeric([&] { return attitude_studies(sc, options); });
        }
        for (const auto& s : studies) warn(s.warnings);
        py::list histories;
        for (const auto& s : studies) histories.append(history(s.run));
        return py::make_tuple(io::studies_json(sc, studies).dump(), histories);
      },
      py::arg("source"), py::arg("is_text"), py::arg("name") = "<dict>");
  mod.def(
      "attitude_monte_carlo",
      [](const std::string& source, bool is_text, const std::string& name, long runs, std::uint64_t seed) {
        const attitude::Scenario sc = scenario_of(source, is_text, name);
        AttitudeMonteCarloOptions options{runs, seed};
        options.after_controller = [] {  // Ctrl-C stops between controllers
          AcquiredGil acquire;
          if (interrupted()) throw Interrupted{};
        };
        io::MonteCarloSummary mc;
        {
          ReleasedGil release;
          mc = numeric([&] { return attitude_monte_carlo(sc, options); });
        }
        warn(mc.warnings);
        return io::monte_carlo_json(mc).dump();
      },
      py::arg("source"), py::arg("is_text"), py::arg("name"), py::arg("runs"), py::arg("seed") = 1);
}

}  // namespace kanedyn::python
