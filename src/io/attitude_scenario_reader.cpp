#include "kanedyn/io/attitude_readers.hpp"

#include "kanedyn/attitude/linearization.hpp"

#include "kanedyn/io/yaml.hpp"
#include "kanedyn/model/validate.hpp"
#include "kanedyn/suggest.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

namespace kanedyn::io {
namespace {

using namespace kanedyn::attitude;  // the reader builds attitude types throughout

// Fixed RK4 steps per run at most: 10^7 steps of the attitude plant take about a minute.
constexpr double kMaxSteps = 1e7;

std::string format_number(double v) {
  std::ostringstream os;
  os << std::setprecision(3) << v;
  return os.str();
}

using io::check_keys;
using io::location_of;
using io::read_number;

class ScenarioReader {
 public:
  explicit ScenarioReader(std::string file) : file_(std::move(file)) {}

  Scenario load(const YAML::Node& root) {
    if (!root.IsMap())
      throw Error(Location{file_, 1, 1}, "a scenario file is a YAML map with 'kanedyn: 1' and 'attitude:'");
    check_keys(root, {"kanedyn", "name", "description", "attitude"}, "the scenario", file_);
    if (!root["kanedyn"])
      throw Error(Location{file_, 1, 1}, "missing 'kanedyn: 1' (the format version) at the top of the scenario");
    if (read_number(root["kanedyn"], "kanedyn (format version)", file_) != 1)
      throw Error(at(root["kanedyn"]),
                  "unsupported format version " + root["kanedyn"].Scalar() + "; this kanedyn reads version 1");
    const YAML::Node& a = root["attitude"];
    if (!a || !a.IsMap())
      throw Error(Location{file_, 1, 1}, "missing 'attitude:' section (a map with inertia, initial, controllers, ...)");
    check_keys(a,
               {"inertia", "initial", "disturbance", "saturation", "duration", "step", "tolerance", "output_step",
                "settling", "controllers", "monte_carlo", "sampling"},
               "the attitude section", file_);
    Scenario s;
    s.file = file_;
    if (root["name"]) s.name = read_free_text(root["name"], "the scenario's name", file_);
    s.plant.body = inertia(required(a, "inertia", "the attitude section"));
    if (const YAML::Node& n = a["initial"]) initial(n, s);
    if (const YAML::Node& n = a["disturbance"]) s.plant.disturbance = disturbance(n);
    if (const YAML::Node& n = a["saturation"])
      s.plant.torque_limit_B = positive_vector(n, "saturation (torque limit per axis, N m)");
    integrator(a, s.integrator);
    if (const YAML::Node& n = a["sampling"]) sampling(n, s.integrator.sampling);
    if (s.plant.disturbance.expression) check_disturbance(a["disturbance"]["expression"], s);
    if (const YAML::Node& n = a["settling"]) {
      check_keys(n, {"angle_deg", "rate"}, "settling", file_);
      if (n["angle_deg"]) s.settling.angle_deg = positive(n["angle_deg"], "settling.angle_deg");
      if (n["rate"]) s.settling.rate = positive(n["rate"], "settling.rate (rad/s)");
    }
    monte_carlo(a, s);
    const YAML::Node& c = required(a, "controllers", "the attitude section");
    if (!c.IsSequence() || c.size() == 0)
      throw Error(at(c), "controllers must be a non-empty list of {name, type, gains...}");
    std::set<std::string> names;
    for (const YAML::Node& n : c) {
      s.controllers.push_back(controller(n));
      if (!names.insert(s.controllers.back().name).second)
        throw Error(at(n), "controller name '" + s.controllers.back().name + "' is used twice; names must be unique");
      if (s.integrator.method == Method::rk4) check_rk4_step(a["step"] ? a["step"] : a, s, s.controllers.back());
    }
    return s;
  }

 private:
  std::string file_;

  Location at(const YAML::Node& n) const { return location_of(n, file_); }

  // Returned by value (a copy of the handle, never an assignment into an existing node).
  YAML::Node required(const YAML::Node& map, const char* key, const std::string& where) {
    if (!map[key]) throw Error(at(map), "missing '" + std::string(key) + "' in " + where);
    return map[key];
  }

  double positive(const YAML::Node& n, const std::string& what) {
    const double v = read_number(n, what, file_);
    if (!(v > 0)) throw Error(at(n), what + " must be positive, got " + n.Scalar());
    return v;
  }

  Eigen::Vector3d vector3(const YAML::Node& n, const std::string& what) {
    if (!n.IsSequence() || n.size() != 3) throw Error(at(n), what + " must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = read_number(n[i], what, file_);
    return v;
  }

  // A list of three, or one number for all axes.
  Eigen::Vector3d positive_vector(const YAML::Node& n, const std::string& what) {
    const Eigen::Vector3d v = n.IsScalar() ? Eigen::Vector3d::Constant(read_number(n, what, file_)) : vector3(n, what);
    if (!(v.minCoeff() > 0)) throw Error(at(n), what + " must be positive");
    return v;
  }

  RigidBody inertia(const YAML::Node& n) {
    const std::string what = "inertia (kg m^2: a 3x3 matrix [[..], [..], [..]] or principal moments [J1, J2, J3])";
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    if (n.IsSequence() && n.size() == 3 && n[0].IsScalar()) {
      J.diagonal() = vector3(n, what);
    } else {
      if (!n.IsSequence() || n.size() != 3) throw Error(at(n), what + " must have 3 rows");
      for (int i = 0; i < 3; ++i) J.row(i) = vector3(n[i], "inertia row " + std::to_string(i + 1)).transpose();
    }
    if (const std::string problem = model::inertia_problem(J); !problem.empty())
      throw Error(at(n), "inertia" + problem);
    try {
      return make_rigid_body(J);
    } catch (const Error& e) {
      throw Error(at(n), e.message());
    }
  }

  void initial(const YAML::Node& n, Scenario& s) {
    check_keys(n, {"axis", "angle", "quaternion", "scalar", "mrp", "euler", "rates"}, "initial", file_);
    const int forms = !!n["axis"] + !!n["quaternion"] + !!n["mrp"] + !!n["euler"];
    if (forms > 1)
      throw Error(at(n), "initial: give the attitude in one form only (axis/angle, quaternion, mrp or euler)");
    if (n["angle"] && !n["axis"]) throw Error(at(n["angle"]), "initial.angle needs initial.axis");
    if (n["scalar"] && !n["quaternion"])
      throw Error(at(n["scalar"]), "initial.scalar applies to initial.quaternion only");
    try {
      if (n["axis"]) {
        if (!n["angle"]) throw Error(at(n["axis"]), "initial.axis needs initial.angle (rad)");
        s.q0_NB =
            from_axis_angle(vector3(n["axis"], "initial.axis"), read_number(n["angle"], "initial.angle (rad)", file_));
      } else if (const YAML::Node& q = n["quaternion"]) {
        ScalarPosition where = ScalarPosition::first;
        if (const YAML::Node& sc = n["scalar"]) {
          const std::string v = sc.as<std::string>();
          if (v != "first" && v != "last")
            throw Error(
                at(sc),
                "initial.scalar must be 'first' (kanedyn's convention, [η, ε1, ε2, ε3]) or 'last' ([ε1, ε2, ε3, η]), got '" +
                    v + "'");
          where = v == "first" ? ScalarPosition::first : ScalarPosition::last;
        }
        if (!q.IsSequence() || q.size() != 4)
          throw Error(at(q), "initial.quaternion must be a list of 4 numbers [η, ε1, ε2, ε3]");
        std::array<double, 4> c;
        for (int i = 0; i < 4; ++i) c[i] = read_number(q[i], "initial.quaternion", file_);
        try {
          s.q0_NB = from_components(c, where);
        } catch (const Error& e) {
          throw Error(at(q), "initial.quaternion: " + e.message());
        }
      } else if (n["mrp"]) {
        s.q0_NB = from_mrp(vector3(n["mrp"], "initial.mrp"));
      } else if (const YAML::Node& e = n["euler"]) {
        check_keys(e, {"sequence", "angles"}, "initial.euler", file_);
        if (!e["sequence"] || !e["angles"])
          throw Error(at(e), "initial.euler needs 'sequence' (e.g. zyx) and 'angles' (rad)");
        EulerSequence seq;
        try {
          seq = euler_sequence(e["sequence"].as<std::string>());
        } catch (const Error& err) {
          throw Error(at(e["sequence"]), "initial.euler.sequence: " + err.message());
        }
        s.q0_NB = from_euler(seq, vector3(e["angles"], "initial.euler.angles (rad)"));
      }
    } catch (const Error& e) {
      if (!e.where().file.empty()) throw;
      throw Error(at(n), "initial: " + e.message());
    }
    if (n["rates"]) s.w0_NB_B = vector3(n["rates"], "initial.rates (rad/s)");
  }

  Disturbance disturbance(const YAML::Node& n) {
    check_keys(n, {"constant", "sinusoidal", "expression"}, "disturbance", file_);
    Disturbance d;
    if (n["constant"]) d.constant = vector3(n["constant"], "disturbance.constant (N m)");
    if (const YAML::Node& s = n["sinusoidal"]) {
      check_keys(s, {"amplitude", "frequency", "phase"}, "disturbance.sinusoidal", file_);
      if (!s["amplitude"] || !s["frequency"])
        throw Error(at(s), "disturbance.sinusoidal needs 'amplitude' (N m, 3 numbers) and 'frequency' (rad/s)");
      d.amplitude = vector3(s["amplitude"], "disturbance.sinusoidal.amplitude (N m)");
      d.frequency = read_number(s["frequency"], "disturbance.sinusoidal.frequency (rad/s)", file_);
      if (s["phase"]) d.phase = vector3(s["phase"], "disturbance.sinusoidal.phase (rad)");
    }
    if (const YAML::Node& e = n["expression"]) {
      if (!e.IsSequence() || e.size() != 3)
        throw Error(
            at(e),
            "disturbance.expression must be a list of 3 expressions in t (N m), e.g. [\"0.01*sin(0.1*t)\", 0, 0]");
      std::array<std::string, 3> texts;
      std::array<Location, 3> where;
      for (int i = 0; i < 3; ++i) {
        if (!e[i].IsScalar())
          throw Error(at(e[i]), "disturbance.expression " + std::to_string(i + 1) + " must be an expression in t");
        texts[i] = e[i].Scalar();
        where[i] = at(e[i]);
        if (e[i].Tag() == "!") where[i].column += 1;  // the mark of a quoted scalar is at its quote
      }
      d.expression = compile_disturbance(texts, where);
    }
    return d;
  }

  // A disturbance that is not finite somewhere in the run (sqrt(-1-t), 1/(t-5)) would turn the whole
  // state into NaN with no error: sample it over the run (kDisturbanceSamples points) instead.
  void check_disturbance(const YAML::Node& e, const Scenario& s) {
    static constexpr int kDisturbanceSamples = 1000;
    PlantWorkspace ws(s.plant);
    for (int k = 0; k <= kDisturbanceSamples; ++k) {
      const double t = s.integrator.duration * k / kDisturbanceSamples;
      const Eigen::Vector3d d = disturbance_torque(s.plant.disturbance, t, ws);
      for (int i = 0; i < 3; ++i)
        if (!std::isfinite(d[i]))
          throw Error(at(e[i]), "disturbance.expression " + std::to_string(i + 1) +
                                    " is not finite at t = " + format_number(t) + " s (" + format_number(d[i]) + ")");
    }
  }

  // RK4 is stable for h lambda inside its region, which reaches -2.785 on the negative real axis
  // and +-2.828i on the imaginary one: a step beyond 2.785 / |lambda| of the fastest mode of the
  // closed loop linearized at rest diverges exactly where the run should settle.
  void check_rk4_step(const YAML::Node& step, const Scenario& s, const ControllerSpec& c) {
    static constexpr double kRk4StabilityRadius = 2.785;
    std::complex<double> fastest = 0;
    for (const auto& m : linearize(s.plant.body, c.law).modes)
      if (std::abs(m.eigenvalue) > std::abs(fastest)) fastest = m.eigenvalue;
    const double bound = kRk4StabilityRadius / std::abs(fastest);
    if (s.integrator.step > bound)
      throw Error(at(step), "step " + format_number(s.integrator.step) + " s exceeds the RK4 stability bound " +
                                format_number(bound) + " s = 2.785 / |lambda| of the fastest mode of controller '" +
                                c.name + "' linearized at rest (lambda = " + format_number(fastest.real()) +
                                (fastest.imag() != 0 ? " + " + format_number(fastest.imag()) + "i" : "") +
                                " 1/s); use a step below it or 'tolerance:' (adaptive)");
  }

  void integrator(const YAML::Node& a, IntegratorOptions& o) {
    o.duration = positive(required(a, "duration", "the attitude section"), "duration (s)");
    if (a["step"] && a["tolerance"])
      throw Error(at(a["tolerance"]), "give either 'step' (fixed-step RK4) or 'tolerance' (adaptive CVODE), not both");
    if (a["tolerance"]) {
      o.method = Method::bdf;
      o.tolerance = positive(a["tolerance"], "tolerance");
    } else if (a["step"]) {
      o.step = positive(a["step"], "step (s)");
      if (o.step > o.duration) throw Error(at(a["step"]), "step must not exceed duration");
      // duration/step must fit the step counter and finish: kMaxSteps (docs/reliability.md).
      if (o.duration / o.step > static_cast<double>(kMaxSteps))
        throw Error(at(a["step"]), "step " + format_number(o.step) + " s needs " + format_number(o.duration / o.step) +
                                       " RK4 steps over " + format_number(o.duration) + " s, beyond the limit of " +
                                       format_number(kMaxSteps) + "; use a larger step or 'tolerance:' (adaptive)");
    }
    if (a["output_step"]) o.output_step = positive(a["output_step"], "output_step (s)");
    else o.output_step = std::max(o.method == Method::rk4 ? o.step : 0.0, o.duration / 3000);
  }

  // The digital controller: rate (Hz) and the star tracker's noise (arcseconds, 1σ per axis).
  void sampling(const YAML::Node& n, Sampling& out) {
    check_keys(n, {"rate", "noise_arcsec", "seed"}, "sampling", file_);
    if (!n["rate"]) throw Error(at(n), "sampling needs 'rate' (Hz, the controller's sample rate)");
    out.rate = positive(n["rate"], "sampling.rate (Hz)");
    if (n["noise_arcsec"]) {
      const double v = read_number(n["noise_arcsec"], "sampling.noise_arcsec (1 sigma per axis)", file_);
      if (!(v >= 0))
        throw Error(at(n["noise_arcsec"]),
                    "sampling.noise_arcsec must not be negative, got " + n["noise_arcsec"].Scalar());
      out.noise = v * std::numbers::pi / (180 * 3600);
    }
    if (n["seed"]) {
      const double v = read_number(n["seed"], "sampling.seed", file_);
      if (!(v >= 0) || v != std::floor(v) || v > 9e15)
        throw Error(at(n["seed"]), "sampling.seed must be a non-negative integer, got " + n["seed"].Scalar());
      out.seed = static_cast<std::uint64_t>(v);
    }
  }

  void monte_carlo(const YAML::Node& a, Scenario& s) {
    // Defaults from the case itself: moments ±50 % around its own, its rates and disturbance scale.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(s.plant.body.J_B);
    MonteCarloSpec& m = s.monte_carlo;
    m.principal_moments = {0.5 * eig.eigenvalues()[0], 1.5 * eig.eigenvalues()[2]};
    m.max_rate = s.w0_NB_B.cwiseAbs().maxCoeff();
    m.max_disturbance = s.plant.disturbance.constant.cwiseAbs().maxCoeff();
    const YAML::Node& n = a["monte_carlo"];
    if (!n) return;
    check_keys(n, {"principal_moments", "rates", "disturbance"}, "monte_carlo", file_);
    if (const YAML::Node& p = n["principal_moments"]) {
      if (!p.IsSequence() || p.size() != 2)
        throw Error(at(p), "monte_carlo.principal_moments must be [lo, hi] (kg m^2)");
      m.principal_moments = {positive(p[0], "monte_carlo.principal_moments lo"),
                             positive(p[1], "monte_carlo.principal_moments hi")};
      if (m.principal_moments[1] < m.principal_moments[0])
        throw Error(at(p), "monte_carlo.principal_moments: lo must not exceed hi");
    }
    if (n["rates"]) m.max_rate = read_number(n["rates"], "monte_carlo.rates (rad/s, max per component)", file_);
    if (n["disturbance"])
      m.max_disturbance = read_number(n["disturbance"], "monte_carlo.disturbance (N m, max per component)", file_);
  }

  ControllerSpec controller(const YAML::Node& n) {
    if (!n.IsMap()) throw Error(at(n), "each controller must be a map {name, type, gains...}");
    if (!n["type"])
      throw Error(
          at(n),
          "controller is missing 'type' (one of: full-state-pd, full-state-pid, velocity-free-pd, velocity-free-pi, "
          "velocity-free-pi-bounded)");
    const std::string type = n["type"].as<std::string>();
    const std::vector<std::string> types{"full-state-pd", "full-state-pid", "velocity-free-pd", "velocity-free-pi",
                                         "velocity-free-pi-bounded"};
    const std::map<std::string, std::vector<std::string>> gains{
        {"full-state-pd", {"kp", "kd"}},
        {"full-state-pid", {"kp", "kd", "ki"}},
        {"velocity-free-pd", {"kp", "kd", "a", "b"}},
        {"velocity-free-pi", {"kp", "kd", "ki", "a", "b"}},
        {"velocity-free-pi-bounded", {"kp", "kd", "ki", "a", "b", "xi_max"}}};
    if (!gains.count(type))
      throw Error(at(n["type"]),
                  "unknown controller type '" + type + "'" + did_you_mean(type, types) +
                      " (expected one of: full-state-pd, full-state-pid, velocity-free-pd, velocity-free-pi, "
                      "velocity-free-pi-bounded)");
    ControllerSpec spec;
    spec.name = n["name"] ? read_name(n["name"], NameRule::label, "controller", file_) : type;
    const std::string what = "controller '" + spec.name + "' (" + type + ")";
    std::vector<std::string> allowed{"name", "type"};
    for (const auto& g : gains.at(type)) allowed.push_back(g);
    check_keys(n, allowed, what, file_);
    std::map<std::string, double> v;
    for (const auto& g : gains.at(type)) {
      if (!n[g]) throw Error(at(n), what + " is missing gain '" + g + "'");
      v[g] = read_number(n[g], what + " gain " + g, file_);
    }
    if (type == "full-state-pd") spec.law = FullStatePd{v["kp"], v["kd"]};
    if (type == "full-state-pid") spec.law = FullStatePid{v["kp"], v["kd"], v["ki"]};
    if (type == "velocity-free-pd") spec.law = VelocityFreePd{v["kp"], v["kd"], v["a"], v["b"]};
    if (type == "velocity-free-pi") spec.law = VelocityFreePi{v["kp"], v["kd"], v["ki"], v["a"], v["b"]};
    if (type == "velocity-free-pi-bounded")
      spec.law = VelocityFreePiBounded{v["kp"], v["kd"], v["ki"], v["a"], v["b"], v["xi_max"]};
    if (const auto p = gain_problem(spec.law)) throw Error(at(n[p->gain]), what + ": " + p->message);
    return spec;
  }
};

}  // namespace

attitude::Scenario load_scenario_from_string(const std::string& yaml, const std::string& name_for_errors) {
  attitude::Scenario result;
  read_document(yaml, name_for_errors,
                [&](const YAML::Node& root) { result = ScenarioReader(name_for_errors).load(root); });
  return result;
}

attitude::Scenario load_scenario(const std::string& path) {
  return load_scenario_from_string(read_text_file(path, "scenario file"), path);
}

}  // namespace kanedyn::io
