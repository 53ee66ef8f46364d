// The GIL released around long C++ work and taken back, safely at interpreter exit. CPython ends
// a thread that takes the GIL while the interpreter finalizes (a daemon thread still in a batch,
// a simulation or a loop of calls) with pthread_exit, whose forced unwinding through C++ frames —
// a noexcept destructor, a catch (...) storing the exception of a worker, a std::thread still
// joinable — aborts the process. From the atexit hook on, such a thread waits here instead, and
// the process's exit ends it, as Python ends daemon threads; where it is already waiting for the
// GIL, the unwinding passes only through frames that let it (ReleasedGil's destructor).
#pragma once

#include <pybind11/pybind11.h>

namespace kanedyn::python {

// With or without the GIL: the interpreter is finalizing (no thread may take the GIL again).
bool finalizing();

// Never returns: the calling thread sleeps until the process exits.
[[noreturn]] void wait_for_exit();

// Registers the atexit hook after which finalizing() is true (in the module's init).
void register_exit_hook();

// Releases the GIL for its lifetime (pybind11's gil_scoped_release, but for finalization).
class ReleasedGil {
 public:
  ReleasedGil();
  ~ReleasedGil() noexcept(false);
  ReleasedGil(const ReleasedGil&) = delete;
  ReleasedGil& operator=(const ReleasedGil&) = delete;

 private:
  PyThreadState* state_;
};

// Takes the GIL for its lifetime from any thread (pybind11's gil_scoped_acquire, but for
// finalization): a callback of the C++ stages checking for Ctrl-C.
class AcquiredGil {
 public:
  AcquiredGil();
  ~AcquiredGil();
  AcquiredGil(const AcquiredGil&) = delete;
  AcquiredGil& operator=(const AcquiredGil&) = delete;

 private:
  PyGILState_STATE state_;
};

}  // namespace kanedyn::python
