// The simulate: section of a model file: duration and output, integrator, contacts and events.
#include "kanedyn/impulse/law.hpp"
#include "model_reader.hpp"

#include "kanedyn/model/validate.hpp"
#include "kanedyn/suggest.hpp"

#include <sstream>

namespace kanedyn::io::detail {

void ModelReader::simulate(const YAML::Node& node) {
  if (!node.IsMap())
    throw Error(at(node), "simulate must be a mapping with duration:, output:, integrator:, contacts:, events:");
  check_keys(node, {"duration", "output", "integrator", "active", "contacts", "events"}, "simulate", file_);
  model::SimulateSpec s;
  s.where = at(node);
  if (!node["duration"]) throw Error(at(node), "simulate needs 'duration:' (the simulated time, s)");
  s.duration = read_number(node["duration"], "simulate duration", file_);
  if (!(s.duration > 0))
    throw Error(at(node["duration"]), "simulate duration must be positive, got " + node["duration"].Scalar());
  s.output = s.duration / 1000;
  if (node["output"]) {
    s.output = read_number(node["output"], "simulate output interval", file_);
    if (!(s.output > 0))
      throw Error(at(node["output"]), "simulate output interval must be positive, got " + node["output"].Scalar());
  }
  if (const YAML::Node& in = node["integrator"]) integrator(in, s);
  if (const std::string problem = model::run_length_problem(s, s.duration); !problem.empty()) {
    const bool step = problem.rfind("integrator step", 0) == 0;
    throw Error(at(step             ? node["integrator"]["step"]
                   : node["output"] ? node["output"]
                                    : node["duration"]),
                "simulate: " + problem);
  }
  if (const YAML::Node& list = node["contacts"]) {
    if (!list.IsSequence()) throw Error(at(list), "contacts must be a list of {name, point, gap, normal, restitution}");
    for (std::size_t i = 0; i < list.size(); ++i) s.contacts.push_back(contact(list[i], i));
  }
  if (const YAML::Node& list = node["events"]) {
    if (!list.IsSequence())
      throw Error(at(list), "events must be a list of {name, when, direction, activate, deactivate}");
    for (std::size_t i = 0; i < list.size(); ++i) s.events.push_back(event(list[i], i, list));
  }
  if (const YAML::Node& a = node["active"]) {
    if (!a.IsSequence())
      throw Error(at(a), "simulate active must be a list of names of constraints that events activate");
    std::vector<std::string> known;
    for (const auto& e : s.events)
      for (const auto* set : {&e.activate.holonomic, &e.activate.nonholonomic})
        for (const auto& c : *set) known.push_back(c.name);
    for (const auto& n : a) {
      const std::string name = n.as<std::string>();
      if (std::find(known.begin(), known.end(), name) == known.end())
        throw Error(at(n), "simulate active: '" + name +
                               "' is not a named constraint of any event's activate:" + did_you_mean(name, known));
      s.active.push_back(name);
    }
  }
  d_.simulate = std::move(s);
}

void ModelReader::integrator(const YAML::Node& in, model::SimulateSpec& s) {
  if (!in.IsMap()) throw Error(at(in), "integrator must be {method: erk | bdf | adams | rk4, rtol, atol, step}");
  check_keys(in, {"method", "rtol", "atol", "step"}, "integrator", file_);
  if (const YAML::Node& m = in["method"]) {
    const std::string method = m.as<std::string>();
    if (method == "bdf") s.method = integrate::Method::bdf;
    else if (method == "adams") s.method = integrate::Method::adams;
    else if (method == "rk4") s.method = integrate::Method::rk4;
    else if (method == "erk") s.method = integrate::Method::erk;
    else throw Error(at(m), "integrator method '" + method + "': expected 'erk', 'bdf', 'adams' or 'rk4'");
  }
  auto positive = [&](const char* key, double& out) {
    if (!in[key]) return;
    out = read_number(in[key], std::string("integrator ") + key, file_);
    if (!(out > 0))
      throw Error(at(in[key]), std::string("integrator ") + key + " must be positive, got " + in[key].Scalar());
  };
  positive("rtol", s.rtol);
  positive("atol", s.atol);
  positive("step", s.step);
  if (s.method != integrate::Method::rk4 && in["step"])
    throw Error(
        at(in["step"]),
        "integrator step: only the fixed-step method rk4 takes 'step:' (erk, bdf and adams choose their own steps from rtol, atol)");
}

// The inertial origin (a `fixed_in:` point), struck by one-point contacts. Every chain of
// `from:` points starts at one, so a model with a point has it.
std::string ModelReader::fixed_point() {
  for (const auto& p : d_.points)
    if (p.from.empty()) return p.name;
  KANEDYN_THROW_UNLESS(false, "no fixed_in point although points exist");
}

model::Contact ModelReader::contact(const YAML::Node& v, std::size_t i) {
  const std::string form =
      "{name, point: P (or points: [A, B]), gap: expr, normal: [x, y, z], restitution: e, rest_speed: v}";
  if (!v.IsMap()) throw Error(at(v), "a contact must be " + form);
  check_keys(v, {"name", "point", "points", "gap", "normal", "frame", "restitution", "rest_speed"}, "contact", file_);
  model::Contact c;
  c.where = at(v);
  c.name = v["name"] ? read_name(v["name"], NameRule::label, "contact", file_) : "contact" + std::to_string(i + 1);
  const std::string what = "contact '" + c.name + "'";
  if (v["points"]) {
    const YAML::Node& pts = v["points"];
    if (!pts.IsSequence() || pts.size() != 2)
      throw Error(at(pts), what + ": 'points:' must be [A, B], two points; the normal points from B towards A");
    c.point_a = point_name(pts[0], what);
    c.point_b = point_name(pts[1], what);
    if (c.point_a == c.point_b) throw Error(at(pts), what + ": a point cannot strike itself");
  } else if (v["point"]) {
    c.point_a = point_name(v["point"], what);
    c.point_b = fixed_point();
  } else {
    throw Error(at(v), what + " needs 'point: P' (or 'points: [A, B]'); expected " + form);
  }
  for (const char* key : {"gap", "normal", "restitution"}) required(v, key, what, form);
  c.gap = expression(v["gap"], kGeometry, what + " gap");
  c.normal = vector(v["normal"], v["frame"], kGeometry, what + " normal");
  check_nonzero_normal(v["normal"], c.normal, what);
  // An expression in the parameters, kept symbolic like an impact's.
  c.restitution = expression(v["restitution"], kConstant, what + " restitution");
  const double e = value_of(c.restitution);
  if (const std::string problem = impulse::restitution_problem(impulse::ImpactLaw{}, e); !problem.empty())
    throw Error(at(v["restitution"]), what + problem + ", got " + value_text(v["restitution"], e));
  if (v["rest_speed"]) {
    c.rest_speed = read_number(v["rest_speed"], what + " rest_speed", file_);
    if (c.rest_speed < 0)
      throw Error(at(v["rest_speed"]), what + ": rest_speed must not be negative, got " + v["rest_speed"].Scalar());
  }
  return c;
}

model::Event ModelReader::event(const YAML::Node& v, std::size_t i, const YAML::Node& all) {
  const std::string form =
      "{name, when: expr, direction: rising | falling | any, activate: {...}, deactivate: [names], terminal: true}";
  if (!v.IsMap()) throw Error(at(v), "an event must be " + form);
  check_keys(v, {"name", "when", "direction", "activate", "deactivate", "terminal"}, "event", file_);
  model::Event e;
  e.where = at(v);
  e.name = v["name"] ? read_name(v["name"], NameRule::label, "event", file_) : "event" + std::to_string(i + 1);
  const std::string what = "event '" + e.name + "'";
  required(v, "when", what, "an expression whose zero crossing is the event");
  e.when = expression(v["when"], kGeometry | mask(Kind::speed), what + " when");
  if (const YAML::Node& dir = v["direction"]) {
    const std::string d = dir.as<std::string>();
    if (d == "rising") e.direction = model::EventDirection::rising;
    else if (d == "falling") e.direction = model::EventDirection::falling;
    else if (d == "any") e.direction = model::EventDirection::any;
    else throw Error(at(dir), what + ": direction '" + d + "': expected 'rising', 'falling' or 'any'");
  }
  if (const YAML::Node& a = v["activate"]) e.activate = constraint_set(a, what + " activate", false);
  if (const YAML::Node& list = v["deactivate"]) {
    if (!list.IsSequence()) throw Error(at(list), what + ": 'deactivate:' must be a list of constraint names");
    for (const auto& n : list) {
      const std::string name = n.as<std::string>();
      std::vector<std::string> known;
      auto collect = [&](const model::ConstraintSet& set) {
        for (const auto& c : set.holonomic) known.push_back(c.name);
        for (const auto& c : set.nonholonomic) known.push_back(c.name);
      };
      collect(e.activate);
      // Also the names activated by any event, including those listed after this one.
      for (const auto& ev : all)
        if (ev.IsMap() && ev["activate"] && ev["activate"].IsMap())
          for (const char* kind : {"holonomic", "nonholonomic"})
            if (ev["activate"][kind] && ev["activate"][kind].IsSequence())
              for (const auto& item : ev["activate"][kind])
                if (item.IsMap() && item["name"]) known.push_back(item["name"].as<std::string>());
      if (std::find(known.begin(), known.end(), name) == known.end())
        throw Error(
            at(n),
            what + ": cannot deactivate '" + name +
                "': it is not a named constraint of an event's activate: (the model's own constraints always hold)" +
                did_you_mean(name, known));
      e.deactivate.push_back(name);
    }
  }
  if (const YAML::Node& t = v["terminal"]) e.terminal = t.as<bool>();
  return e;
}

}  // namespace kanedyn::io::detail
