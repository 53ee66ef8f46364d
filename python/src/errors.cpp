#include "errors.hpp"

namespace py = pybind11;

namespace kanedyn::python {

bool interrupted() { return PyErr_CheckSignals() != 0; }

void warn(const std::vector<std::string>& messages, const std::string& prefix) {
  if (messages.empty()) return;
  const py::object category = py::module_::import("kanedyn.errors").attr("KanedynWarning");
  for (const auto& m : messages)
    if (PyErr_WarnEx(category.ptr(), (prefix + m).c_str(), 1) != 0) throw py::error_already_set();
}

namespace {
// Raises kanedyn.errors.<kind>(message, file, line, column): the classes are pure Python
// (python/kanedyn/errors.py) so that they read as ordinary exceptions with attributes.
void raise(const char* kind, const Error& e) {
  const py::object cls = py::module_::import("kanedyn.errors").attr(kind);
  const Location& w = e.where();
  const py::object file = w.file.empty() ? py::object(py::none()) : py::object(py::str(w.file));
  const py::object line = w.line > 0 ? py::object(py::int_(w.line)) : py::object(py::none());
  const py::object column = w.column > 0 ? py::object(py::int_(w.column)) : py::object(py::none());
  const py::object instance = cls(e.message(), file, line, column);
  PyErr_SetObject(cls.ptr(), instance.ptr());
}
}  // namespace

void register_errors(py::module_& /*m*/) {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted&) {
      // The Python error (KeyboardInterrupt) is already set by PyErr_CheckSignals.
      if (!PyErr_Occurred()) PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const SolveFailure& f) {
      raise("SolveError", f.error);
    } catch (const Error& e) {
      raise("ModelError", e);
    }
  });
}

}  // namespace kanedyn::python
