// The extension module kanedyn._kanedyn: load/loads and the classes of model.cpp; the Python
// package (python/kanedyn/) wraps them.
#include "errors.hpp"
#include "gil.hpp"
#include "model.hpp"

#include "kanedyn/io/load.hpp"

#include <pybind11/stl.h>

namespace py = pybind11;

namespace kanedyn::python {

void bind_model(py::module_& mod);
void bind_attitude(py::module_& mod);

namespace {
// Loaded by kanedyn::load, with tangents whenever the model can have them (an impulse problem and
// one `solve:` coordinate per holonomic constraint), so jacobians and impulse_batch are always at
// hand. The GIL stays held: the symbolic compile (GiNaC) is not safe to run in two threads at once.
constexpr CompileOptions kOptions{.tangents_if_possible = true};
}  // namespace

PYBIND11_MODULE(_kanedyn, mod) {
  mod.doc() = "kanedyn's compiled core; use the kanedyn package";
  register_errors(mod);
  register_exit_hook();
  bind_model(mod);
  bind_attitude(mod);
  mod.def(
      "load",
      [](const std::string& path, const Overrides& overrides) {
        return std::make_shared<Model>(kanedyn::load(path, overrides, kOptions));
      },
      py::arg("path"), py::arg("overrides") = Overrides{});
  mod.def(
      "loads",
      [](const std::string& yaml, const std::string& name, const Overrides& overrides) {
        return std::make_shared<Model>(kanedyn::loads(yaml, name, overrides, kOptions));
      },
      py::arg("yaml"), py::arg("name") = "<string>", py::arg("overrides") = Overrides{});
}

}  // namespace kanedyn::python
