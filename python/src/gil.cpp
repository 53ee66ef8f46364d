#include "gil.hpp"

#include <atomic>
#include <chrono>
#include <thread>

namespace kanedyn::python {

namespace {
std::atomic<bool> exiting{false};  // set by the atexit hook, before the interpreter finalizes
}

bool finalizing() {
#if PY_VERSION_HEX >= 0x030D0000
  return exiting.load() || Py_IsFinalizing() != 0;
#else
  return exiting.load() || _Py_IsFinalizing() != 0;
#endif
}

void wait_for_exit() {
  for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}

void register_exit_hook() {
  // atexit runs after the non-daemon threads are joined and before finalization. From here on no
  // thread of ours waits for the GIL; one already waiting gets it while the hook sleeps without
  // it (a thread blocked for the GIL when finalization begins is ended inside the wait).
  pybind11::module_::import("atexit").attr("register")(pybind11::cpp_function([] {
    exiting = true;
    PyThreadState* state = PyEval_SaveThread();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    PyEval_RestoreThread(state);
  }));
}

ReleasedGil::ReleasedGil() : state_(PyEval_SaveThread()) {}

ReleasedGil::~ReleasedGil() noexcept(false) {
  if (finalizing()) wait_for_exit();
  PyEval_RestoreThread(state_);  // may end the thread by pthread_exit: its unwinding passes here
}

AcquiredGil::AcquiredGil() {
  if (finalizing()) wait_for_exit();
  state_ = PyGILState_Ensure();
}

AcquiredGil::~AcquiredGil() { PyGILState_Release(state_); }

}  // namespace kanedyn::python
