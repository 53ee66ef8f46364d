// The extension module kanedyn._kanedyn: load/loads and the classes of model.cpp; the Python
// package (python/kanedyn/) wraps them.
#include "errors.hpp"
#include "model.hpp"

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/model/description.hpp"

#include <pybind11/stl.h>

namespace py = pybind11;

namespace kanedyn::python {

void bind_model(py::module_& mod);
void bind_attitude(py::module_& mod);

namespace {
// Compiled with tangents whenever the model can have them (an impulse problem and one `solve:`
// coordinate per holonomic constraint), so jacobians and impulse_batch are always at hand. The GIL
// stays held: the symbolic compile (GiNaC) is not safe to run in two threads at once.
std::shared_ptr<Model> compile(model::Description d) {
  const bool tangents = d.impulse && d.state && d.state->solve.size() == d.constraints.holonomic.size();
  return std::make_shared<Model>(compile_model(std::move(d), {.tangents = tangents}));
}
}  // namespace

PYBIND11_MODULE(_kanedyn, mod) {
  mod.doc() = "kanedyn's compiled core; use the kanedyn package";
  register_errors(mod);
  bind_model(mod);
  bind_attitude(mod);
  mod.def(
      "load",
      [](const std::string& path, const Overrides& overrides) { return compile(io::load_model(path, overrides)); },
      py::arg("path"), py::arg("overrides") = Overrides{});
  mod.def(
      "loads",
      [](const std::string& yaml, const std::string& name, const Overrides& overrides) {
        return compile(io::load_model_from_string(yaml, name, overrides));
      },
      py::arg("yaml"), py::arg("name") = "<string>", py::arg("overrides") = Overrides{});
}

}  // namespace kanedyn::python
