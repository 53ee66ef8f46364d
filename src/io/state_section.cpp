// The state: section of a model file: time, coordinates, speeds (numbers or expressions) and the
// coordinates the holonomic constraints solve for.
#include "model_reader.hpp"

#include "kanedyn/symbolic/guard.hpp"

#include <cmath>

namespace kanedyn::io::detail {

void ModelReader::state(const YAML::Node& node) {
  if (!node.IsMap()) throw Error(at(node), "state must be a mapping with coordinates:, speeds:, solve:, time:");
  check_keys(node, {"time", "coordinates", "solve", "speeds"}, "state", file_);
  model::StateSpec s;
  s.where = at(node);
  if (node["time"]) s.time = read_number(node["time"], "state time", file_);
  if (const double* o = override_for("time")) s.time = *o;
  // Values given as expressions are evaluated once the numbers and the --set values are in, in
  // the order of the file, so that `y3: L1*sin(q1)` follows `--set q1=0.3`.
  std::vector<std::pair<std::string, YAML::Node>> coordinate_expressions;
  if (const YAML::Node c = node["coordinates"]) {
    if (!c.IsMap()) throw Error(at(c), "state coordinates must be a mapping name: value");
    for (const auto& kv : c) {
      const std::string name = known_name(kv.first, d_.coordinate_names, "coordinate", "state");
      if (is_number(kv.second)) s.coordinates[name] = read_number(kv.second, "state coordinate '" + name + "'", file_);
      else coordinate_expressions.emplace_back(name, kv.second);
    }
  }
  for (const auto& name : d_.coordinate_names)
    if (const double* o = override_for(name)) {
      s.coordinates[name] = *o;
      std::erase_if(coordinate_expressions, [&](const auto& e) { return e.first == name; });
    }
  if (const YAML::Node v = node["solve"]) {
    if (!v.IsSequence()) throw Error(at(v), "state solve must be a list of coordinates");
    for (const auto& c : v) {
      s.solve.push_back(known_name(c, d_.coordinate_names, "coordinate", "state solve"));
    }
    if (s.solve.size() != d_.constraints.holonomic.size())
      throw Error(at(v), "state solve lists " + std::to_string(s.solve.size()) + " coordinate(s) but there are " +
                             std::to_string(d_.constraints.holonomic.size()) +
                             " holonomic constraint(s); list one coordinate per constraint");
  }
  for (const auto& [name, value] : coordinate_expressions) {
    model::Expr e;
    s.coordinates[name] = state_value(value, "state coordinate '" + name + "'", s.coordinates, s.solve, &e);
    s.expressions.push_back({name, false, std::move(e)});
  }
  if (const YAML::Node v = node["speeds"]) {
    if (!v.IsMap()) throw Error(at(v), "state speeds must be a mapping name: value");
    for (const auto& kv : v) {
      std::string name = speed_name(kv.first, "state speeds");
      if (std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) !=
          d_.constraints.dependent.end())
        throw Error(at(kv.first),
                    "state speeds: '" + name +
                        "' is a dependent speed; it follows from the constraints, give only independent speeds");
      if (is_number(kv.second)) {
        s.speeds[name] = read_number(kv.second, "state speed '" + name + "'", file_);
      } else {
        model::Expr e;
        s.speeds[name] = state_value(kv.second, "state speed '" + name + "'", s.coordinates, s.solve, &e);
        s.expressions.push_back({name, true, std::move(e)});
      }
    }
  }
  for (const auto& name : d_.speed_names)
    if (const double* o = override_for(name)) {
      const auto& dep = d_.constraints.dependent;
      if (std::find(dep.begin(), dep.end(), name) != dep.end()) {
        std::string independent;
        for (const auto& n : d_.speed_names)
          if (std::find(dep.begin(), dep.end(), n) == dep.end()) independent += (independent.empty() ? "" : ", ") + n;
        throw Error(
            "--set " + name + ": '" + name +
            "' is a dependent speed (listed in constraints: dependent:); it is recomputed from the independent speeds (" +
            independent + "), so set those instead");
      }
      s.speeds[name] = *o;
      std::erase_if(s.expressions, [&](const auto& e) { return e.speed && e.name == name; });
    }
  d_.state = std::move(s);
}

double ModelReader::state_value(const YAML::Node& node, const std::string& what,
                                const std::map<std::string, double>& known, const std::vector<std::string>& solved,
                                Expr* expr) {
  const Expr e = expression(node, kConstant | mask(Kind::coordinate), what);
  if (expr) *expr = e;
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
  for (std::size_t j = 0; j < d_.coordinates.size(); ++j) {
    const std::string& q = d_.coordinate_names[j];
    if (!e.value.has(d_.coordinates[j])) continue;
    const bool is_solved = std::find(solved.begin(), solved.end(), q) != solved.end();
    const auto it = known.find(q);
    if (is_solved || it == known.end())
      throw Error(e.where, what + " = " + e.text + " uses coordinate '" + q + "', " +
                               (is_solved ? "which state solve: finds from the constraints (its value here is a guess)"
                                          : "which has no value before it in state coordinates"));
    values[d_.coordinates[j]] = it->second;
  }
  const double x = symbolic::number_at(e.value, values, e.where, what);
  if (!std::isfinite(x)) throw Error(e.where, what + " = " + e.text + " is not a finite number at the state");
  return x;
}

}  // namespace kanedyn::io::detail
