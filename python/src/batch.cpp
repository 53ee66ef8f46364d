// Model.impulse_batch: the library's batch (sensitivity::batch, the loop behind `kanedyn sweep`)
// at many values of one or more state variables, in C++ threads without the GIL; the calling
// thread looks at Python's signals between blocks of points, so Ctrl-C stops every thread.
#include "model.hpp"

#include "errors.hpp"
#include "gil.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <thread>

namespace py = pybind11;
using Eigen::Index;

namespace kanedyn::python {

namespace {
// Points per thread at the least: about a millisecond of four-bar solves, so that a small batch
// does not pay for starting threads.
constexpr std::size_t kBlock = 1024;

using Array = py::array_t<double, py::array::c_style>;

Array to_numpy(const Eigen::MatrixXd& m) {
  Array a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(a.mutable_data(), m.rows(),
                                                                                     m.cols()) = m;
  return a;
}

py::dict named_columns(const std::vector<std::string>& names, const Eigen::MatrixXd& m) {
  py::dict d;
  for (std::size_t j = 0; j < names.size(); ++j) d[py::str(names[j])] = to_numpy(m.col(static_cast<Index>(j)));
  return d;
}
}  // namespace

void bind_batch(py::class_<Model, std::shared_ptr<Model>>& cls) {
  cls.def(
      "impulse_batch",
      [](Model& m, const std::vector<std::string>& names,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& values, const StateView* state,
         std::size_t threads) {
        const kane::State& start = m.start(state);
        const std::vector<sensitivity::Variable> vars = batch_variables(m.compiled, names, "impulse_batch");
        if (values.ndim() != 2 || static_cast<std::size_t>(values.shape(1)) != names.size())
          throw py::value_error("impulse_batch: values must be an n x (number of variables) array");
        const std::size_t n = static_cast<std::size_t>(values.shape(0)), nv = names.size();
        Eigen::MatrixXd points(static_cast<Index>(n), static_cast<Index>(nv));
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = 0; j < nv; ++j) points(Index(i), Index(j)) = values.data()[i * nv + j];
        sensitivity::BatchOptions options;
        options.threads = threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : threads;
        options.min_points_per_thread = kBlock;
        options.context = "impulse_batch";
        bool signalled = false;
        options.cancel = [&] {
          AcquiredGil gil;
          return signalled = signalled || interrupted();
        };
        sensitivity::BatchResult r;
        {
          ReleasedGil release;
          r = numeric([&] { return kanedyn::batch(m.compiled, start, vars, points, options); });
        }
        if (r.cancelled) throw py::error_already_set();
        const impulse::Problem& p = m.compiled.impulse();
        std::vector<std::string> activated;
        for (const auto& row : p.activated()) activated.push_back(row.name);
        py::list warnings;
        for (const auto& w : r.warnings) {
          warnings.append(py::make_tuple(w.point, w.message));
          warn({w.message}, "impulse_batch at point " + std::to_string(w.point) + ": ");
        }
        py::dict out;
        out["q"] = to_numpy(r.q);
        out["speeds_before"] = to_numpy(r.u_before);
        out["speeds_after"] = to_numpy(r.u_after);
        out["impulses"] = to_numpy(r.impulses);
        out["constraint_impulses"] = named_columns(activated, r.constraint_impulses);
        out["kinetic_energy"] = to_numpy(r.energy);
        out["warnings"] = warnings;
        return out;
      },
      py::arg("names"), py::arg("values"), py::arg("state") = nullptr, py::arg("threads") = 0);
}

}  // namespace kanedyn::python
