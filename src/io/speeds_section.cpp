// The speeds: and kinematics: sections of a model file: the speed names, then either the
// kinematical equations q' = W u + X as written or the speeds' definitions (expressions in the rates
// or motion variables of frames and points).
#include "model_reader.hpp"

#include "kanedyn/suggest.hpp"

namespace kanedyn::io::detail {

void ModelReader::add_speed(const YAML::Node& where, const std::string& name) {
  GiNaC::symbol u(name);
  add_symbol(where, name, u, Kind::speed, static_cast<int>(d_.speeds.size()));
  d_.speed_names.push_back(name);
  d_.speeds.push_back(u);
}

void ModelReader::speed_names(const YAML::Node& root) {
  const YAML::Node speeds = root["speeds"];
  if (root["kinematics"]) {
    if (!speeds || !speeds.IsSequence())
      throw Error(at(root["kinematics"]), "with 'kinematics:', 'speeds:' must be the list of speed names");
    for (const auto& s : speeds) add_speed(s, s.as<std::string>());
  } else if (speeds) {
    if (!speeds.IsMap())
      throw Error(at(speeds),
                  "speeds must map each speed name to its definition (or, with 'kinematics:', be a list of names)");
    for (const auto& kv : speeds) add_speed(kv.first, kv.first.as<std::string>());
  } else {
    for (std::size_t i = 0; i < d_.coordinates.size(); ++i) add_speed(YAML::Node(), "u" + std::to_string(i + 1));
  }
}

void ModelReader::speed_definitions(const YAML::Node& root) {
  const YAML::Node speeds = root["speeds"];
  if (root["kinematics"]) {
    const YAML::Node k = root["kinematics"];
    if (!k.IsMap()) throw Error(at(k), "kinematics must map each coordinate rate (q1') to an expression in the speeds");
    d_.kinematics.resize(d_.coordinates.size());
    std::vector<bool> seen(d_.coordinates.size(), false);
    for (const auto& kv : k) {
      std::string key = kv.first.as<std::string>();
      std::string coord = key.size() > 1 && key.back() == '\'' ? key.substr(0, key.size() - 1) : key;
      int i = d_.coordinate_index(coord);
      if (i < 0)
        throw Error(at(kv.first), "kinematics: '" + key + "' is not the rate of a coordinate" +
                                      did_you_mean(coord, d_.coordinate_names, "'"));
      d_.kinematics[i] = expression(kv.second, kGeometry | mask(Kind::speed), "kinematics of " + coord + "'");
      seen[i] = true;
    }
    for (std::size_t i = 0; i < seen.size(); ++i)
      if (!seen[i]) throw Error(at(k), "kinematics: missing the rate of coordinate '" + d_.coordinate_names[i] + "'");
    return;
  }
  if (!speeds) {
    for (std::size_t i = 0; i < d_.speeds.size(); ++i)
      d_.speed_definitions.push_back({d_.speed_names[i],
                                      model::SpeedDefinition::Type::expression,
                                      Expr{d_.rates[i], d_.coordinate_names[i] + "'", Location{file_, 0, 0}},
                                      "",
                                      "",
                                      {},
                                      Location{file_, 0, 0}});
    return;
  }
  for (const auto& kv : speeds) {
    model::SpeedDefinition s;
    s.name = kv.first.as<std::string>();
    s.where = at(kv.first);
    const std::string what = "speed '" + s.name + "'";
    if (kv.second.IsMap()) {
      check_keys(kv.second, {"angular_velocity", "velocity", "frame", "axis"}, what, file_);
      if (kv.second["angular_velocity"]) {
        s.type = model::SpeedDefinition::Type::angular_velocity;
        s.target = kv.second["angular_velocity"].as<std::string>();
        if (d_.frame_index(s.target) < 0 && d_.body_index(s.target) < 0 && !has_body_node(root, s.target))
          throw Error(at(kv.second["angular_velocity"]), what + ": '" + s.target + "' is neither a frame nor a body");
      } else if (kv.second["velocity"]) {
        s.type = model::SpeedDefinition::Type::velocity;
        s.target = point_name(kv.second["velocity"], what);
      } else {
        throw Error(at(kv.second), what + ": a motion variable needs 'angular_velocity: B' or 'velocity: P'");
      }
      if (kv.second["frame"]) s.frame = frame_name(kv.second["frame"], what);
      s.axis = unit_axis(kv.second["axis"], what + " axis");
    } else {
      s.expr = expression(kv.second, kGeometry | mask(Kind::rate), what);
    }
    d_.speed_definitions.push_back(std::move(s));
  }
}

bool ModelReader::has_body_node(const YAML::Node& root, const std::string& name) {
  return root["bodies"] && root["bodies"].IsMap() && root["bodies"][name];
}

}  // namespace kanedyn::io::detail
