// Model files into a Description: the order of the sections (each read in its own file, see
// model_reader.hpp), --set overrides, and the entry points.
#include "kanedyn/io/model_loader.hpp"

#include "kanedyn/suggest.hpp"
#include "kanedyn/symbolic/number_text.hpp"
#include "model_reader.hpp"

#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace kanedyn::io {

namespace {
// A --set value, from the command line or from Python's set={...}: GiNaC turns a NaN, an infinity
// or a subnormal into a bare "floating point NaN occurred." / "underflow." with no location, so
// they are refused here, by name. `text` is what the user wrote.
void check_override(const std::string& name, double v, const std::string& text) {
  if (!std::isfinite(v)) throw Error("--set " + name + ": expected a finite number, got '" + text + "'");
  // GiNaC's floats cannot hold subnormals: 1e-320 would fail later as a bare "underflow".
  if (v != 0 && std::fabs(v) < DBL_MIN)
    throw Error("--set " + name + ": " + text + " is below the smallest normal double (2.2e-308)");
}

// The shortest text that reads back as `v` ("1e-320", "nan"), whatever the locale.
std::string shortest_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

Overrides parse_overrides(const std::vector<std::string>& assignments) {
  Overrides out;
  for (const auto& a : assignments) {
    auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0) throw Error("--set expects NAME=VALUE, got '" + a + "'");
    const std::string name = a.substr(0, eq);
    std::string value = a.substr(eq + 1);
    char* end = nullptr;
    double v = symbolic::strtod_c(value.c_str(), &end);
    if (value.empty() || *end != '\0')
      throw Error("--set " + name + ": expected a number after '=', got '" + value + "'");
    check_override(name, v, value);
    out.emplace_back(name, v);
  }
  return out;
}

namespace detail {

ModelReader::ModelReader(std::string file, const Overrides& overrides) : file_(std::move(file)) {
  for (const auto& [name, value] : overrides) {
    check_override(name, value, shortest_text(value));
    // The later value used to win only for the first name found, and the second was then
    // reported as "no parameter of that name; did you mean 'm3'?".
    for (const auto& [earlier, earlier_value, used] : overrides_)
      if (earlier == name)
        throw Error("--set " + name + ": '" + name + "' is given twice (" + name + "=" + shortest_text(earlier_value) +
                    " and " + name + "=" + shortest_text(value) + "); give each name once");
    overrides_.emplace_back(name, value, false);
  }
}

Description ModelReader::load(const YAML::Node& root) {
  d_.file = file_;
  if (!root.IsMap())
    throw Error(Location{file_, 1, 1},
                "a model file must be a YAML mapping of sections (kanedyn: 1, coordinates: ..., ...)");
  check_keys(
      root,
      {"kanedyn", "name", "description", "parameters", "definitions", "coordinates", "speeds", "kinematics", "frames",
       "points", "particles", "bodies", "constraints", "state", "impulse", "loads", "simulate", "linearize"},
      "the model", file_);
  if (!root["kanedyn"])
    throw Error(Location{file_, 1, 1}, "missing 'kanedyn: 1' (the format version) at the top of the model");
  if (read_number(root["kanedyn"], "kanedyn (format version)", file_) != 1)
    throw Error(at(root["kanedyn"]),
                "unsupported format version " + root["kanedyn"].Scalar() + "; this kanedyn reads version 1");
  if (root["name"]) d_.name = read_free_text(root["name"], "the model's name", file_);
  if (root["description"]) d_.description = read_free_text(root["description"], "the model's description", file_);

  d_.symbols.add("t", d_.time, Kind::time);
  d_.symbols.add("pi", GiNaC::Pi, Kind::constant);
  parameters(root["parameters"]);
  coordinates(root["coordinates"]);
  speed_names(root);
  definitions(root["definitions"]);
  frames(root["frames"]);
  points(root["points"]);
  speed_definitions(root);
  particles(root["particles"]);
  bodies(root["bodies"]);
  if (root["constraints"]) d_.constraints = constraint_set(root["constraints"], "constraints", true);
  if (root["state"]) state(root["state"]);
  if (root["impulse"]) impulse(root["impulse"]);
  if (root["loads"]) loads(root["loads"]);
  if (root["simulate"]) simulate(root["simulate"]);
  if (root["linearize"]) linearize(root["linearize"]);
  for (const auto& [name, value, used] : overrides_)
    if (!used) {
      std::vector<std::string> names = d_.parameter_names;
      names.insert(names.end(), d_.coordinate_names.begin(), d_.coordinate_names.end());
      names.insert(names.end(), d_.speed_names.begin(), d_.speed_names.end());
      names.push_back("time");
      throw Error("--set " + name + ": no parameter, coordinate, speed or 'time' of that name in " + file_ +
                  did_you_mean(name, names));
    }
  return std::move(d_);
}

}  // namespace detail

model::Description load_model_from_string(const std::string& yaml, const std::string& name_for_errors,
                                          const Overrides& overrides) {
  model::Description d;
  read_document(yaml, name_for_errors,
                [&](const YAML::Node& root) { d = detail::ModelReader(name_for_errors, overrides).load(root); });
  return d;
}

model::Description load_model(const std::string& path, const Overrides& overrides) {
  return load_model_from_string(read_text_file(path, "model file"), path, overrides);
}

}  // namespace kanedyn::io
