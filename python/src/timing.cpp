// C++ timings in the same process as the Python ones, for bench/python_impulse.py: the impulse
// solve in a C++ loop (one workspace, the file's state) and the C++ sweep over a grid on one
// thread (kanedyn::sweep, the path of `kanedyn sweep`).
#include "model.hpp"

#include "errors.hpp"
#include "gil.hpp"

#include <pybind11/pybind11.h>

#include <chrono>

namespace py = pybind11;

namespace kanedyn::python {

void bind_timing(py::class_<Model, std::shared_ptr<Model>>& cls) {
  cls.def(
      "_time_impulse",
      [](Model& m, long n) {
        const impulse::Problem& p = m.compiled.impulse();
        const kane::State& state = m.start(nullptr);
        impulse::ImpulseWorkspace ws(m.system(), p);
        impulse::Result r;
        ReleasedGil release;
        const auto start = std::chrono::steady_clock::now();
        for (long i = 0; i < n; ++i) impulse::solve(m.system(), ws, state, p, r);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / double(n);
      },
      py::arg("n"), "seconds per impulse solve at the file's state, in a C++ loop");
  cls.def(
      "_time_sweep",
      [](Model& m, const std::string& range) {
        ReleasedGil release;
        const auto start = std::chrono::steady_clock::now();
        const sensitivity::SweepResult r =
            numeric([&] { return kanedyn::sweep(m.compiled, range, "_time_sweep", 1, false); });
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() /
               double(r.values.size());
      },
      py::arg("range"), "seconds per grid point of kanedyn::sweep on one thread (range NAME=FROM:TO:COUNT)");
}

}  // namespace kanedyn::python
