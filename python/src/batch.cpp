// Model.impulse_batch: the impulse problem at many values of one or more state variables, in C++
// threads without the GIL. The values are cut into one contiguous part per thread; each thread
// moves its own copy of the state from value to value (sensitivity::move_state: the solved
// coordinates follow by Newton from the previous point, the dependent speeds follow) and solves.
// The calling thread checks for Ctrl-C between blocks of points and stops every thread.
#include "model.hpp"

#include "errors.hpp"
#include "kanedyn/api/checks.hpp"
#include "kanedyn/sensitivity/move.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <sstream>
#include <thread>

namespace py = pybind11;
using Eigen::Index;

namespace kanedyn::python {

namespace {
// Points between two looks at the stop flag (and, on the calling thread, at Python's signals):
// about a millisecond of four-bar solves, so Ctrl-C answers at once and the checks cost nothing.
constexpr std::size_t kBlock = 1024;

using Array = py::array_t<double, py::array::c_style>;

double* rows(Array& a) { return a.mutable_data(); }
}  // namespace

void bind_batch(py::class_<Model, std::shared_ptr<Model>>& cls) {
  cls.def(
      "impulse_batch",
      [](Model& m, const std::vector<std::string>& names,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& values, const StateView* state,
         std::size_t threads) {
        const std::vector<sensitivity::Variable> all = sensitivity_variables(m.compiled);
        std::vector<sensitivity::Variable> vars;
        for (const auto& n : names)
          vars.push_back(sensitivity::state_variable(m.system(), m.compiled.tangents(), all, n, "impulse_batch"));
        if (values.ndim() != 2 || static_cast<std::size_t>(values.shape(1)) != vars.size())
          throw py::value_error("impulse_batch: values must be an n x (number of variables) array");
        if (!state && !m.file_state)
          throw Error(Location{m.names->file, 0, 0}, "the model has no 'state:' section; pass state=m.state(...)");
        const kane::State start = state ? state->state : *m.file_state;
        const std::size_t n = static_cast<std::size_t>(values.shape(0)), nv = vars.size();
        const kane::System& s = m.system();
        const impulse::Problem& p = m.compiled.impulse();
        const sensitivity::Tangents& t = m.compiled.tangents();
        const auto nq = static_cast<py::ssize_t>(s.nq()), nu = static_cast<py::ssize_t>(s.nu());
        const auto k = static_cast<py::ssize_t>(p.impacts().size()), ni = static_cast<py::ssize_t>(n);
        Array q({ni, nq}), u_before({ni, nu}), u_after({ni, nu}), impulses({ni, k}), energy({ni, py::ssize_t(2)});
        double *Q = rows(q), *UB = rows(u_before), *UA = rows(u_after), *L = rows(impulses), *K = rows(energy);
        const double* V = values.data();

        if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
        threads = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(1, n / kBlock));
        std::vector<std::exception_ptr> errors(threads);
        std::atomic<bool> stop{false};
        std::atomic<std::size_t> done{0};

        // Points [first, last) of part `part`; `check` runs between blocks (the calling thread's
        // look at Python's signals).
        auto run = [&](std::size_t part, auto&& check) {
          const std::size_t first = n * part / threads, last = n * (part + 1) / threads;
          std::size_t i = first;
          try {
            sensitivity::SensitivityWorkspace ws(s, p, t, 1);
            impulse::Result r;
            kane::State st = start;
            for (; i < last && !stop.load(std::memory_order_relaxed); ++i) {
              if ((i - first) % kBlock == kBlock - 1) check();
              sensitivity::move_state(s, ws, st, t, vars, {V + i * nv, nv});
              impulse::solve(s, ws.impulse, st, p, r);
              require_finite(s, p, r);
              std::copy(st.q.data(), st.q.data() + nq, Q + i * nq);
              std::copy(r.u_before.data(), r.u_before.data() + nu, UB + i * nu);
              std::copy(r.u_after.data(), r.u_after.data() + nu, UA + i * nu);
              std::copy(r.impulses.data(), r.impulses.data() + k, L + i * k);
              K[2 * i] = r.kinetic_energy_before;
              K[2 * i + 1] = r.kinetic_energy_after;
            }
          } catch (const Error& e) {
            std::ostringstream os;
            os << "impulse_batch at point " << i << " (";
            for (std::size_t j = 0; j < nv; ++j) os << (j ? ", " : "") << vars[j].name << " = " << V[i * nv + j];
            os << "): " << e.message();
            errors[part] = std::make_exception_ptr(SolveFailure{Error(e.where(), os.str())});
            stop = true;
          } catch (...) {
            errors[part] = std::current_exception();
            stop = true;
          }
          ++done;
        };
        bool signalled = false;
        auto look = [&] {
          py::gil_scoped_acquire gil;
          if (interrupted()) signalled = true, stop = true;
        };
        {
          py::gil_scoped_release release;
          std::vector<std::thread> pool;
          for (std::size_t c = 1; c < threads; ++c) pool.emplace_back([&, c] { run(c, [] {}); });
          run(0, look);
          while (done.load() < threads && !signalled) {
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
            look();
          }
          for (auto& th : pool) th.join();
        }
        if (signalled) throw py::error_already_set();
        for (const auto& e : errors)
          if (e) std::rethrow_exception(e);
        py::dict out;
        out["q"] = q;
        out["speeds_before"] = u_before;
        out["speeds_after"] = u_after;
        out["impulses"] = impulses;
        out["kinetic_energy"] = energy;
        return out;
      },
      py::arg("names"), py::arg("values"), py::arg("state") = nullptr, py::arg("threads") = 0);
}

}  // namespace kanedyn::python
