// Bindings of kanedyn.Model (the C++ core behind the Python layer in kanedyn/model.py), its State,
// and the results of impulse, jacobians and simulate as NumPy arrays.
#include "model.hpp"

#include "errors.hpp"
#include "gil.hpp"
#include "kanedyn/api/checks.hpp"
#include "kanedyn/io/equations_report.hpp"

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <sstream>

namespace py = pybind11;
using Eigen::Index;

namespace kanedyn::python {

void bind_batch(py::class_<Model, std::shared_ptr<Model>>& cls);
void bind_timing(py::class_<Model, std::shared_ptr<Model>>& cls);

namespace {

impulse::Method parse_method(const std::optional<std::string>& name, const impulse::Problem& own) {
  if (!name) return own.method();
  try {
    return impulse::parse_method(*name);
  } catch (const Error& e) {
    throw py::value_error(e.message());
  }
}

using impulse::method_name;

// A vector argument of the expected size (a clear ValueError instead of Eigen's assertion).
Eigen::VectorXd sized(const Eigen::VectorXd& v, std::size_t n, const char* what) {
  if (static_cast<std::size_t>(v.size()) != n)
    throw py::value_error(std::string(what) + " must have " + std::to_string(n) + " entries, got " +
                          std::to_string(v.size()));
  return v;
}

py::dict named(const std::vector<std::string>& names, const Eigen::VectorXd& v) {
  py::dict d;
  for (std::size_t i = 0; i < names.size() && static_cast<Index>(i) < v.size(); ++i)
    d[py::str(names[i])] = v[static_cast<Index>(i)];
  return d;
}

struct ImpulseView {
  impulse::Result result;
  std::shared_ptr<const Names> names;
};

// 2-norm condition number of T (the nonminimal T or the minimal Q~): how much the solve can
// amplify relative errors in E.
double condition(const Eigen::MatrixXd& T) {
  if (T.size() == 0) return 1;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(T);
  const auto& s = svd.singularValues();
  return s[s.size() - 1] == 0 ? std::numeric_limits<double>::infinity() : s[0] / s[s.size() - 1];
}

struct JacobiansView {
  sensitivity::Jacobians jac;
  std::vector<std::string> variables;
  std::shared_ptr<const Names> names;
};

struct SimulationView {
  dynamics::Result result;
  std::shared_ptr<const Names> names;
};

Eigen::MatrixXd samples(const dynamics::Result& r, bool q) {
  const Index n = static_cast<Index>(r.samples.size());
  const Index w = n == 0 ? 0 : (q ? r.samples[0].q.size() : r.samples[0].u.size());
  Eigen::MatrixXd out(n, w);
  for (Index i = 0; i < n; ++i) out.row(i) = (q ? r.samples[i].q : r.samples[i].u).transpose();
  return out;
}
}  // namespace

Model::Model(CompiledModel m) : compiled(std::move(m)), names(std::make_shared<Names>(model_names(compiled))) {
  if (compiled.has_state()) file_state = kanedyn::file_state(compiled);
  if (compiled.has_impulse()) {
    const impulse::Problem& own = compiled.impulse();
    other_method = own.with_method(own.method() == impulse::Method::minimal ? impulse::Method::nonminimal
                                                                            : impulse::Method::minimal);
  }
}

const impulse::Problem& Model::problem(impulse::Method method) const {
  const impulse::Problem& own = compiled.impulse();
  return method == own.method() ? own : *other_method;
}

Pool<impulse::ImpulseWorkspace>::Handle Model::impulse_workspace(impulse::Method method) {
  return impulse_pool[static_cast<int>(method)].acquire(
      [&] { return std::make_unique<impulse::ImpulseWorkspace>(system(), problem(method)); });
}

Pool<kane::KinematicsWorkspace>::Handle Model::kinematics_workspace() {
  return kinematics_pool.acquire([&] { return std::make_unique<kane::KinematicsWorkspace>(system()); });
}

kane::State Model::base_state() const { return file_state ? *file_state : kane::make_state(system()); }

namespace {
std::string sizes(const Names& n) {
  return "'" + n.model + "' (" + std::to_string(n.coordinates.size()) + " coordinates, " +
         std::to_string(n.speeds.size()) + " speeds, " + std::to_string(n.parameters.size()) + " parameters)";
}
}  // namespace

const kane::State& Model::start(const StateView* given) const {
  if (!given) {
    if (!file_state)
      throw Error(Location{names->file, 0, 0}, "the model has no 'state:' section; pass state=m.state(...)");
    return *file_state;
  }
  // Equal names are the same model loaded again: the same sizes and meaning.
  if (given->names != names && !(given->names && *given->names == *names))
    throw py::value_error("the state belongs to model " + (given->names ? sizes(*given->names) : "?") +
                          ", not to this model " + sizes(*names) + "; make it with this model's state()");
  return given->state;
}

namespace {
using ModelClass = py::class_<Model, std::shared_ptr<Model>>;

void bind_state(py::module_& mod) {
  py::class_<StateView>(mod, "State", "Configuration, speeds, time and parameters of a model.")
      .def_property_readonly(
          "q", [](const StateView& s) { return s.state.q; }, "coordinates (array)")
      .def_property_readonly(
          "u", [](const StateView& s) { return s.state.u; }, "speeds (array)")
      .def_property_readonly(
          "t", [](const StateView& s) { return s.state.t; }, "time")
      .def_property_readonly(
          "parameters", [](const StateView& s) { return s.state.parameters; }, "parameter values (array)")
      .def(
          "as_dict",
          [](const StateView& s) {
            py::dict d;
            d["q"] = named(s.names->coordinates, s.state.q);
            d["u"] = named(s.names->speeds, s.state.u);
            d["t"] = s.state.t;
            d["parameters"] = named(s.names->parameters, s.state.parameters);
            return d;
          },
          "{'q': {name: value}, 'u': {...}, 't': t, 'parameters': {...}}");
}

void bind_impulse_result(py::module_& mod) {
  py::class_<ImpulseView>(mod, "ImpulseResult", "The solution of a model's impulse problem.")
      .def_property_readonly("method", [](const ImpulseView& r) { return method_name(r.result.method); })
      .def_property_readonly("speeds_before", [](const ImpulseView& r) { return r.result.u_before; })
      .def_property_readonly("speeds_after", [](const ImpulseView& r) { return r.result.u_after; })
      .def_property_readonly(
          "impulses", [](const ImpulseView& r) { return r.result.impulses; },
          "impact impulse magnitudes lambda (>= 0 compressive), one per impact")
      .def_property_readonly("constraint_impulses", [](const ImpulseView& r) { return r.result.constraint_impulses; })
      .def_property_readonly(
          "kinetic_energy",
          [](const ImpulseView& r) {
            return py::make_tuple(r.result.kinetic_energy_before, r.result.kinetic_energy_after);
          },
          "(before, after)")
      .def_property_readonly(
          "T", [](const ImpulseView& r) { return r.result.T; },
          "nonminimal: T of T u_after = E (Eq. 29-32); minimal: Q~")
      .def_property_readonly("E", [](const ImpulseView& r) { return r.result.E; })
      .def_property_readonly(
          "condition", [](const ImpulseView& r) { return condition(r.result.T); }, "2-norm condition number of T")
      .def_property_readonly("constraint_residual", [](const ImpulseView& r) { return r.result.constraint_residual; })
      .def_property_readonly("warnings", [](const ImpulseView& r) { return r.result.warnings; })
      .def("as_dict", [](const ImpulseView& r) {
        py::dict d;
        d["method"] = method_name(r.result.method);
        d["speeds_before"] = named(r.names->speeds, r.result.u_before);
        d["speeds_after"] = named(r.names->speeds, r.result.u_after);
        d["impulses"] = named(r.names->impacts, r.result.impulses);
        d["kinetic_energy"] = py::dict(py::arg("before") = r.result.kinetic_energy_before,
                                       py::arg("after") = r.result.kinetic_energy_after);
        d["constraint_residual"] = r.result.constraint_residual;
        d["warnings"] = r.result.warnings;
        return d;
      });
}

void bind_jacobians(py::module_& mod) {
  py::class_<JacobiansView>(mod, "Jacobians", "Derivatives of the exit speeds and impulses (docs/sensitivity.md).")
      .def_readonly("variables", &JacobiansView::variables)
      .def_property_readonly(
          "speeds_after", [](const JacobiansView& j) { return j.jac.d_speeds_after; },
          "nu x nv: d u_after / d variable")
      .def_property_readonly(
          "impulses", [](const JacobiansView& j) { return j.jac.d_impulses; }, "k x nv")
      .def_property_readonly("kinetic_energy_before",
                             [](const JacobiansView& j) { return Eigen::VectorXd(j.jac.d_kinetic_energy_before); })
      .def_property_readonly("kinetic_energy_after",
                             [](const JacobiansView& j) { return Eigen::VectorXd(j.jac.d_kinetic_energy_after); })
      .def_property_readonly("result", [](const JacobiansView& j) {
        return ImpulseView{j.jac.result, j.names};
      });
}

void bind_simulation(py::module_& mod) {
  py::class_<SimulationView>(mod, "Simulation", "A run through time: samples at every output interval and events.")
      .def_property_readonly("t",
                             [](const SimulationView& s) {
                               Eigen::VectorXd t(static_cast<Index>(s.result.samples.size()));
                               for (Index i = 0; i < t.size(); ++i) t[i] = s.result.samples[i].t;
                               return t;
                             })
      .def_property_readonly(
          "q", [](const SimulationView& s) { return samples(s.result, true); }, "n x nq")
      .def_property_readonly(
          "u", [](const SimulationView& s) { return samples(s.result, false); }, "n x nu")
      .def_property_readonly("energy",
                             [](const SimulationView& s) {
                               Eigen::VectorXd e(static_cast<Index>(s.result.samples.size()));
                               for (Index i = 0; i < e.size(); ++i) e[i] = s.result.samples[i].energy;
                               return e;
                             })
      .def_property_readonly(
          "residuals",
          [](const SimulationView& s) {
            Eigen::MatrixXd r(static_cast<Index>(s.result.samples.size()), 2);
            for (Index i = 0; i < r.rows(); ++i)
              r.row(i) << s.result.samples[i].residual.position, s.result.samples[i].residual.velocity;
            return r;
          },
          "n x 2: max |f(q, t)| and max |C u + c| before any projection")
      .def_property_readonly(
          "events",
          [](const SimulationView& s) {
            py::list out;
            for (const auto& e : s.result.events)
              out.append(py::dict(
                  py::arg("name") = e.name, py::arg("kind") = e.kind, py::arg("time") = e.time, py::arg("q") = e.q,
                  py::arg("u_before") = e.u_before, py::arg("u_after") = e.u_after, py::arg("impulse") = e.impulse,
                  py::arg("constraint_impulses") = named(e.constraint_names, e.constraint_impulses),
                  py::arg("energy_before") = e.energy_before, py::arg("energy_after") = e.energy_after));
            return out;
          })
      .def_property_readonly("steps", [](const SimulationView& s) { return s.result.steps; })
      .def_property_readonly("projections", [](const SimulationView& s) { return s.result.projections; });
}

// The names and what the model has.
void bind_model_names(ModelClass& cls) {
  cls.def_property_readonly("name", [](const Model& m) { return m.names->model; })
      .def_property_readonly("file", [](const Model& m) { return m.names->file; })
      .def_property_readonly("coordinates", [](const Model& m) { return m.names->coordinates; })
      .def_property_readonly("speeds", [](const Model& m) { return m.names->speeds; })
      .def_property_readonly("independent_speeds", [](const Model& m) { return m.names->independent_speeds; })
      .def_property_readonly("dependent_speeds", [](const Model& m) { return m.names->dependent_speeds; })
      .def_property_readonly("solved_coordinates", [](const Model& m) { return m.names->solved_coordinates; })
      .def_property_readonly("impacts", [](const Model& m) { return m.names->impacts; })
      .def_property_readonly("points", [](const Model& m) { return m.names->points; })
      .def_property_readonly("bodies", [](const Model& m) { return m.names->bodies; })
      .def_property_readonly("parameter_names", [](const Model& m) { return m.names->parameters; })
      .def_property_readonly("default_parameters",
                             [](const Model& m) {
                               const auto& p = m.system().default_parameters();
                               return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(p.data(), Index(p.size())));
                             })
      .def_property_readonly("has_state", [](const Model& m) { return m.file_state.has_value(); })
      .def_property_readonly("has_impulse", [](const Model& m) { return m.compiled.has_impulse(); })
      .def_property_readonly("has_simulate", [](const Model& m) { return m.compiled.has_equations(); });
}

// States made from the file's or from a caller's values (api::prepare_state).
void bind_model_states(ModelClass& cls) {
  cls.def("base_state",
          [](const Model& m) {
            return StateView{m.base_state(), m.names};
          })
      .def(
          "make_state",
          [](Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& u, double t, const Eigen::VectorXd& p,
             const std::string& prepare, const std::vector<std::string>& given) {
            kane::State st;
            st.q = sized(q, m.system().nq(), "q");
            st.u = sized(u, m.system().nu(), "u");
            st.t = t;
            st.parameters = sized(p, m.system().default_parameters().size(), "parameters");
            const Preparation how = prepare == "solve"   ? Preparation::solve
                                    : prepare == "check" ? Preparation::check
                                    : prepare == "speeds"
                                        ? Preparation::speeds_only
                                        : throw py::value_error("prepare must be solve, check or speeds");
            auto ws = m.kinematics_workspace();
            numeric([&] { prepare_state(m.compiled, *ws, st, how, given); });
            return StateView{std::move(st), m.names};
          },
          py::arg("q"), py::arg("u"), py::arg("t"), py::arg("parameters"), py::arg("prepare") = "solve",
          py::arg("given") = std::vector<std::string>{});
}

// The impulse solve and the kinematics at a configuration.
void bind_model_impulse(ModelClass& cls) {
  cls.def(
         "impulse",
         [](Model& m, const StateView* state, const std::optional<std::string>& method) {
           if (!m.compiled.has_impulse()) m.compiled.impulse();  // throws the located "no impulse:" error
           const kane::State& start = m.start(state);
           const impulse::Method how = parse_method(method, m.compiled.impulse());
           auto ws = m.impulse_workspace(how);
           ImpulseView out{{}, m.names};
           numeric([&] { impulse::solve(m.system(), *ws, start, m.problem(how), out.result); });
           if (!state)
             if (auto w = missing_speeds_warning(m.compiled)) warn({*w});
           warn(out.result.warnings);
           return out;
         },
         py::arg("state") = nullptr, py::arg("method") = std::nullopt)
      .def(
          "kinematics",
          [](Model& m, const StateView& state) {
            // Q, C, c, A, B and the partial velocities at one configuration, from one evaluation.
            auto ws = m.kinematics_workspace();
            const kane::State& st = m.start(&state);
            const Kinematics k = numeric([&] { return kinematics_at(m.compiled, *ws, st); });
            py::dict out;
            out["Q"] = k.Q;
            out["C"] = k.C;
            out["c"] = k.c;
            if (k.constrained) {
              out["A"] = k.A;
              out["B"] = k.B;
            }
            py::dict points, bodies_B, bodies_N;
            for (std::size_t i = 0; i < k.v_r_N.size(); ++i) points[py::str(m.names->points[i])] = k.v_r_N[i];
            for (std::size_t b = 0; b < k.w_r_B.size(); ++b) {
              bodies_B[py::str(m.names->bodies[b])] = k.w_r_B[b];
              bodies_N[py::str(m.names->bodies[b])] = k.w_r_N[b];
            }
            out["v_r_N"] = points;
            out["w_r_B"] = bodies_B;
            out["w_r_N"] = bodies_N;
            return out;
          },
          py::arg("state"));
}

// Jacobians of the impulse problem.
void bind_model_sensitivities(ModelClass& cls) {
  cls.def(
         "jacobians",
         [](Model& m, const StateView* state, const std::vector<std::string>& names) {
           const kane::State& st = m.start(state);
           const std::vector<sensitivity::Variable> all = sensitivity_variables(m.compiled);
           std::vector<sensitivity::Variable> chosen;
           for (const auto& n : names) chosen.push_back(sensitivity::find_variable(all, n, "jacobians"));
           if (chosen.empty()) chosen = all;
           JacobiansView out{{}, {}, m.names};
           for (const auto& v : chosen) out.variables.push_back(v.name);
           {
             ReleasedGil release;
             out.jac = numeric([&] { return kanedyn::jacobians(m.compiled, st, chosen); });
           }
           warn(out.jac.result.warnings);
           return out;
         },
         py::arg("state") = nullptr, py::arg("variables") = std::vector<std::string>{})
      .def_property_readonly("sensitivity_variables", [](const Model& m) {
        std::vector<std::string> out;
        for (const auto& v : sensitivity_variables(m.compiled)) out.push_back(v.name);
        return out;
      });
}

// Linearization, simulation and the equations as text.
void bind_model_runs(ModelClass& cls) {
  cls.def(
         "linearize",
         [](Model& m, const StateView* state, const std::vector<std::string>& keep,
            const std::optional<std::vector<std::string>>& inputs) {
           const kane::State& st = m.start(state);
           if (!m.linearizable) m.linearizable = std::make_shared<const CompiledModel>(with_linearization(m.compiled));
           linearize::Selection sel = file_selection(*m.linearizable);
           if (!keep.empty()) sel.keep = keep;
           if (inputs) sel.inputs = *inputs;
           const linearize::LinearModel lm = numeric([&] { return linearize_at(*m.linearizable, st, sel); });
           py::dict out;
           out["states"] = lm.states;
           out["inputs"] = lm.inputs;
           out["dropped"] = lm.dropped;
           out["A"] = lm.A;
           out["B"] = lm.B;
           out["eigenvalues"] = Eigen::VectorXcd(lm.eigenvalues);
           out["acceleration_residual"] = lm.acceleration_residual;
           if (lm.second_order) {
             out["coordinates"] = lm.coordinates;
             out["M"] = lm.M;
             out["C"] = lm.C;
             out["K"] = lm.K;
             out["F"] = lm.F;
           }
           return out;
         },
         py::arg("state") = nullptr, py::arg("keep") = std::vector<std::string>{}, py::arg("inputs") = std::nullopt)
      .def(
          "simulate",
          [](Model& m, const StateView* state, std::optional<double> duration) {
            if (!m.compiled.has_equations()) m.compiled.equations();  // throws the located "no simulate:" error
            const kane::State* start = state ? &m.start(state) : nullptr;
            dynamics::Options options;
            options.duration = duration;
            // Ctrl-C: looked for after each output sample and every few hundred right-hand sides
            // between them (a run in tiny steps makes no sample for a long time).
            options.poll = [] {
              AcquiredGil gil;
              if (interrupted()) throw Interrupted{};
            };
            options.progress = [poll = options.poll](double) { poll(); };
            SimulationView out{{}, m.names};
            ReleasedGil release;
            out.result = numeric([&] { return kanedyn::simulate(m.compiled, options, start); });
            return out;
          },
          py::arg("state") = nullptr, py::arg("duration") = std::nullopt)
      .def(
          "equations",
          [](const Model& m, bool latex) {
            std::ostringstream os;
            io::print_equations(os, m.compiled, latex ? io::EquationStyle::latex : io::EquationStyle::plain);
            return os.str();
          },
          py::arg("latex") = false);
}

}  // namespace

void bind_model(py::module_& mod) {
  bind_state(mod);
  bind_impulse_result(mod);
  bind_jacobians(mod);
  bind_simulation(mod);
  py::class_<Model, std::shared_ptr<Model>> cls(mod, "Model",
                                                "A compiled model (immutable; share it between threads).");
  bind_model_names(cls);
  bind_model_states(cls);
  bind_model_impulse(cls);
  bind_model_sensitivities(cls);
  bind_model_runs(cls);
  bind_batch(cls);
  bind_timing(cls);
}

}  // namespace kanedyn::python
