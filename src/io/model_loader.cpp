#include "kanedyn/io/model_loader.hpp"

#include "kanedyn/symbolic/parse.hpp"

#include <Eigen/Dense>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace kanedyn::io {

using model::Description;
using model::Expr;
using symbolic::Kind;
using symbolic::mask;

Location location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return Location{file, 0, 0};
  return Location{file, m.line + 1, m.column + 1};
}

void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& what,
                const std::string& file) {
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
    std::string near = symbolic::nearest_of(key, allowed);
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    throw Error(location_of(kv.first, file),
                "unknown key '" + key + "' in " + what +
                    (near.empty() ? "" : "; did you mean '" + near + "'?") + " (expected one of: " + list + ")");
  }
}

double read_number(const YAML::Node& node, const std::string& what, const std::string& file) {
  if (!node.IsScalar()) throw Error(location_of(node, file), what + " must be a number");
  const std::string text = node.Scalar();
  char* end = nullptr;
  double v = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw Error(location_of(node, file), what + " must be a finite number, got '" + text + "'");
  return v;
}

Overrides parse_overrides(const std::vector<std::string>& assignments) {
  Overrides out;
  for (const auto& a : assignments) {
    auto eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      throw Error("--set expects NAME=VALUE, got '" + a + "'");
    std::string value = a.substr(eq + 1);
    char* end = nullptr;
    double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v))
      throw Error("--set " + a.substr(0, eq) + ": expected a number after '=', got '" + value + "'");
    out.emplace_back(a.substr(0, eq), v);
  }
  return out;
}

namespace {

constexpr symbolic::KindMask kGeometry = mask(Kind::coordinate) | mask(Kind::time) | mask(Kind::parameter) |
                                         mask(Kind::definition) | mask(Kind::constant);
constexpr symbolic::KindMask kConstant = mask(Kind::parameter) | mask(Kind::definition) | mask(Kind::constant);

class Loader {
 public:
  Loader(std::string file, const Overrides& overrides) : file_(std::move(file)) {
    for (const auto& [name, value] : overrides) overrides_.emplace_back(name, value, false);
  }

  Description load(const YAML::Node& root) {
    d_.file = file_;
    if (!root.IsMap()) throw Error(Location{file_, 1, 1}, "a model file must be a YAML mapping of sections (kanedyn: 1, coordinates: ..., ...)");
    check_keys(root, {"kanedyn", "name", "description", "parameters", "definitions", "coordinates", "speeds",
                      "kinematics", "frames", "points", "particles", "bodies", "constraints", "state", "impulse",
                      "loads", "simulate"},
               "the model", file_);
    if (!root["kanedyn"]) throw Error(Location{file_, 1, 1}, "missing 'kanedyn: 1' (the format version) at the top of the model");
    if (read_number(root["kanedyn"], "kanedyn (format version)", file_) != 1)
      throw Error(at(root["kanedyn"]), "unsupported format version " + root["kanedyn"].Scalar() + "; this kanedyn reads version 1");
    if (root["name"]) d_.name = root["name"].as<std::string>();
    if (root["description"]) d_.description = root["description"].as<std::string>();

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
    for (const auto& [name, value, used] : overrides_)
      if (!used) {
        std::vector<std::string> names = d_.parameter_names;
        names.insert(names.end(), d_.coordinate_names.begin(), d_.coordinate_names.end());
        names.insert(names.end(), d_.speed_names.begin(), d_.speed_names.end());
        names.push_back("time");
        std::string near = symbolic::nearest_of(name, names);
        throw Error("--set " + name + ": no parameter, coordinate, speed or 'time' of that name in " + file_ +
                    (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
    return std::move(d_);
  }

 private:
  std::string file_;
  Description d_;
  std::vector<std::tuple<std::string, double, bool>> overrides_;

  Location at(const YAML::Node& n) const { return location_of(n, file_); }

  const double* override_for(const std::string& name) {
    for (auto& [n, v, used] : overrides_)
      if (n == name) {
        used = true;
        return &v;
      }
    return nullptr;
  }

  Expr expression(const YAML::Node& node, symbolic::KindMask allowed, const std::string& what) {
    if (!node || !node.IsScalar()) throw Error(at(node), what + " must be an expression (a string or a number)");
    symbolic::ParseContext ctx{&d_.symbols, at(node), allowed, what};
    // A quoted scalar's mark is at the quote; the expression starts one column later.
    if (node.Tag() == "!") ctx.where.column += 1;
    Expr e{symbolic::parse(node.Scalar(), ctx), node.Scalar(), at(node)};
    // Definitions are inlined, so check what they brought in too.
    auto forbid = [&](const std::vector<GiNaC::symbol>& syms, Kind kind, const std::vector<std::string>& names) {
      if (allowed & mask(kind)) return;
      for (std::size_t i = 0; i < syms.size(); ++i)
        if (e.value.has(syms[i]))
          throw Error(e.where, what + " may not depend on " + symbolic::kind_name(kind) + " '" + names[i] +
                                   "' (it enters through a definition) in \"" + e.text + "\"");
    };
    forbid(d_.speeds, Kind::speed, d_.speed_names);
    std::vector<std::string> rate_names;
    for (const auto& n : d_.coordinate_names) rate_names.push_back(n + "'");
    forbid(d_.rates, Kind::rate, rate_names);
    forbid(d_.coordinates, Kind::coordinate, d_.coordinate_names);
    if (!(allowed & mask(Kind::time)) && e.value.has(d_.time))
      throw Error(e.where, what + " may not depend on time 't' in \"" + e.text + "\"");
    return e;
  }

  model::Vector vector(const YAML::Node& node, const YAML::Node& frame, symbolic::KindMask allowed,
                       const std::string& what) {
    if (!node || !node.IsSequence() || node.size() != 3)
      throw Error(at(node), what + " must be a list of 3 components [x, y, z]");
    model::Vector v;
    for (std::size_t i = 0; i < 3; ++i)
      v.components[i] = expression(node[i], allowed, what + " component " + std::to_string(i + 1));
    v.where = at(node);
    if (frame) v.frame = frame_name(frame, what);
    return v;
  }

  std::array<double, 3> unit_axis(const YAML::Node& node, const std::string& what) {
    if (!node || !node.IsSequence() || node.size() != 3)
      throw Error(at(node), what + " must be a list of 3 numbers [x, y, z]");
    std::array<double, 3> a{};
    double n2 = 0;
    for (std::size_t i = 0; i < 3; ++i) n2 += (a[i] = read_number(node[i], what, file_)) * a[i];
    if (n2 < 1e-24) throw Error(at(node), what + " must not be the zero vector");
    for (double& c : a) c /= std::sqrt(n2);
    return a;
  }

  // The name in `node`, which must be one of `names`; otherwise an error with the nearest one.
  std::string known_name(const YAML::Node& node, const std::vector<std::string>& names, const std::string& kind,
                         const std::string& what) {
    const std::string name = node.as<std::string>();
    if (std::find(names.begin(), names.end(), name) != names.end()) return name;
    const std::string near = symbolic::nearest_of(name, names);
    throw Error(at(node), what + ": unknown " + kind + " '" + name + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }

  template <typename Item>
  static std::vector<std::string> names_of(const std::vector<Item>& items) {
    std::vector<std::string> names;
    for (const auto& item : items) names.push_back(item.name);
    return names;
  }

  std::string frame_name(const YAML::Node& node, const std::string& what) { return known_name(node, names_of(d_.frames), "frame", what); }
  std::string point_name(const YAML::Node& node, const std::string& what) { return known_name(node, names_of(d_.points), "point", what); }
  std::string speed_name(const YAML::Node& node, const std::string& what) { return known_name(node, d_.speed_names, "speed", what); }
  std::string body_name(const YAML::Node& node, const std::string& what) { return known_name(node, names_of(d_.bodies), "body", what); }

  void parameters(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) throw Error(at(node), "parameters must be a mapping name: number");
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      double value = read_number(kv.second, "parameter '" + name + "'", file_);
      if (const double* o = override_for(name)) value = *o;
      GiNaC::symbol s(name);
      add_symbol(kv.first, name, s, Kind::parameter, static_cast<int>(d_.parameters.size()));
      d_.parameter_names.push_back(name);
      d_.parameters.push_back(s);
      d_.parameter_values.push_back(value);
    }
  }

  void add_symbol(const YAML::Node& where, const std::string& name, const GiNaC::ex& value, Kind kind, int index = -1) {
    try {
      d_.symbols.add(name, value, kind, index);
    } catch (const Error& e) {
      throw Error(at(where), e.message());
    }
  }

  void coordinates(const YAML::Node& node) {
    if (!node || !node.IsSequence() || node.size() == 0)
      throw Error(node ? at(node) : Location{file_, 1, 1}, "coordinates must be a non-empty list of names, e.g. [q1, q2]");
    for (const auto& c : node) {
      const std::string name = c.as<std::string>();
      GiNaC::symbol q(name), qd(name + "'", "\\dot{" + name + "}");
      add_symbol(c, name, q, Kind::coordinate, static_cast<int>(d_.coordinates.size()));
      add_symbol(c, name + "'", qd, Kind::rate, static_cast<int>(d_.coordinates.size()));
      d_.coordinate_names.push_back(name);
      d_.coordinates.push_back(q);
      d_.rates.push_back(qd);
    }
  }

  void add_speed(const YAML::Node& where, const std::string& name) {
    GiNaC::symbol u(name);
    add_symbol(where, name, u, Kind::speed, static_cast<int>(d_.speeds.size()));
    d_.speed_names.push_back(name);
    d_.speeds.push_back(u);
  }

  void speed_names(const YAML::Node& root) {
    const YAML::Node speeds = root["speeds"];
    if (root["kinematics"]) {
      if (!speeds || !speeds.IsSequence())
        throw Error(at(root["kinematics"]), "with 'kinematics:', 'speeds:' must be the list of speed names");
      for (const auto& s : speeds) add_speed(s, s.as<std::string>());
    } else if (speeds) {
      if (!speeds.IsMap())
        throw Error(at(speeds), "speeds must map each speed name to its definition (or, with 'kinematics:', be a list of names)");
      for (const auto& kv : speeds) add_speed(kv.first, kv.first.as<std::string>());
    } else {
      for (std::size_t i = 0; i < d_.coordinates.size(); ++i) add_speed(YAML::Node(), "u" + std::to_string(i + 1));
    }
  }

  void definitions(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) throw Error(at(node), "definitions must be a mapping name: expression");
    for (const auto& kv : node) {
      const std::string name = kv.first.as<std::string>();
      Expr e = expression(kv.second, symbolic::kAnyKind, "definition '" + name + "'");
      add_symbol(kv.first, name, e.value, Kind::definition);
    }
  }

  model::Rotation rotation(const YAML::Node& node, const std::string& what) {
    if (!node || !node.IsMap())
      throw Error(at(node), what + " must be {axis: [x, y, z], angle: expr}, {sequence: body-123, angles: [a, b, c]} or {quaternion: [e0, e1, e2, e3]}");
    model::Rotation r;
    r.where = at(node);
    if (node["axis"] || node["angle"]) {
      check_keys(node, {"axis", "angle"}, what, file_);
      if (!node["angle"]) throw Error(at(node), what + ": a simple rotation needs 'angle:'");
      r.type = model::Rotation::Type::axis_angle;
      r.axis = unit_axis(node["axis"], what + " axis");
      r.angle = expression(node["angle"], kGeometry, what + " angle");
    } else if (node["sequence"]) {
      check_keys(node, {"sequence", "angles"}, what, file_);
      r.type = model::Rotation::Type::sequence;
      const std::string seq = node["sequence"].as<std::string>();
      const bool body = seq.rfind("body-", 0) == 0, space = seq.rfind("space-", 0) == 0;
      const std::string digits = body ? seq.substr(5) : space ? seq.substr(6) : "";
      bool ok = digits.size() == 3;
      for (char c : digits) ok = ok && c >= '1' && c <= '3';
      ok = ok && digits[0] != digits[1] && digits[1] != digits[2];
      if (!ok)
        throw Error(at(node["sequence"]), what + ": unknown rotation sequence '" + seq +
                                              "'; expected body-ijk or space-ijk with i, j, k in 1..3 and no axis repeated twice in a row (e.g. body-123, space-313)");
      r.space_fixed = space;
      for (int i = 0; i < 3; ++i) r.axes[i] = digits[i] - '1';
      const YAML::Node angles = node["angles"];
      if (!angles || !angles.IsSequence() || angles.size() != 3)
        throw Error(at(node), what + ": 'angles:' must be a list of 3 expressions");
      for (std::size_t i = 0; i < 3; ++i) r.angles[i] = expression(angles[i], kGeometry, what + " angle " + std::to_string(i + 1));
    } else if (node["quaternion"]) {
      check_keys(node, {"quaternion"}, what, file_);
      r.type = model::Rotation::Type::quaternion;
      const YAML::Node qn = node["quaternion"];
      if (!qn.IsSequence() || qn.size() != 4)
        throw Error(at(qn), what + ": 'quaternion:' must be a list of 4 expressions [e0, e1, e2, e3] (scalar first)");
      for (std::size_t i = 0; i < 4; ++i) r.quaternion[i] = expression(qn[i], kGeometry, what + " quaternion component e" + std::to_string(i));
    } else {
      throw Error(at(node), what + " must have 'axis'/'angle', 'sequence'/'angles' or 'quaternion'");
    }
    return r;
  }

  // Order in which items can be built so that each one's dependency comes first; reports unknown
  // names and cycles. (Indices only: yaml-cpp nodes must never be assigned, which rewrites them.)
  std::vector<std::size_t> topological(const std::vector<std::string>& names, const std::vector<std::string>& deps,
                                       const std::vector<Location>& where, const std::string& kind,
                                       const std::vector<std::string>& known_before) {
    std::vector<std::size_t> order;
    std::set<std::string> placed(known_before.begin(), known_before.end());
    std::vector<bool> done(names.size(), false);
    std::vector<std::string> all = known_before;
    all.insert(all.end(), names.begin(), names.end());
    while (order.size() < names.size()) {
      bool progress = false;
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (done[i] || !(deps[i].empty() || placed.count(deps[i]))) continue;
        done[i] = true;
        placed.insert(names[i]);
        order.push_back(i);
        progress = true;
      }
      if (progress) continue;
      std::size_t i = 0;
      while (done[i]) ++i;
      if (std::find(all.begin(), all.end(), deps[i]) == all.end()) {
        std::string near = symbolic::nearest_of(deps[i], all);
        throw Error(where[i], kind + " '" + names[i] + "' refers to unknown " + kind + " '" + deps[i] + "'" +
                                  (near.empty() ? "" : "; did you mean '" + near + "'?"));
      }
      throw Error(where[i], kind + " '" + names[i] + "' is part of a cycle of " + kind + "s (through '" + deps[i] + "')");
    }
    return order;
  }

  void frames(const YAML::Node& node) {
    if (!node || !node.IsMap()) throw Error(node ? at(node) : Location{file_, 1, 1}, "frames must be a mapping with exactly one inertial frame, e.g. {N: inertial}");
    std::vector<model::Frame> others;
    std::vector<YAML::Node> nodes;
    for (const auto& kv : node) {
      model::Frame f;
      f.name = kv.first.as<std::string>();
      f.where = at(kv.first);
      if (kv.second.IsScalar()) {
        if (kv.second.Scalar() != "inertial")
          throw Error(at(kv.second), "frame '" + f.name + "': expected 'inertial' or {parent: F, rotation: ...}");
        if (!d_.frames.empty()) throw Error(at(kv.first), "frame '" + f.name + "': only one frame may be inertial ('" + d_.frames[0].name + "' already is)");
        d_.frames.push_back(f);
        continue;
      }
      if (!kv.second.IsMap()) throw Error(at(kv.second), "frame '" + f.name + "': expected 'inertial' or {parent: F, rotation: ...}");
      check_keys(kv.second, {"parent", "rotation"}, "frame '" + f.name + "'", file_);
      if (!kv.second["parent"]) throw Error(at(kv.second), "frame '" + f.name + "' needs 'parent:'");
      f.parent = kv.second["parent"].as<std::string>();
      others.push_back(std::move(f));
      nodes.push_back(kv.second);
    }
    if (d_.frames.empty()) throw Error(at(node), "frames: exactly one frame must be 'inertial'");
    std::vector<std::string> names, deps;
    std::vector<Location> where;
    for (const auto& f : others) names.push_back(f.name), deps.push_back(f.parent), where.push_back(f.where);
    for (std::size_t i : topological(names, deps, where, "frame", {d_.frames[0].name})) {
      model::Frame& f = others[i];
      const YAML::Node& n = nodes[i];
      if (!n["rotation"]) throw Error(at(n), "frame '" + f.name + "' needs 'rotation:' relative to '" + f.parent + "'");
      f.rotation = rotation(n["rotation"], "frame '" + f.name + "' rotation");
      d_.frames.push_back(std::move(f));
    }
  }

  void points(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) throw Error(at(node), "points must be a mapping name: {fixed_in: N} or {from: P, position: [x, y, z], frame: F}");
    std::vector<model::Point> pending;
    std::vector<YAML::Node> nodes;
    for (const auto& kv : node) {
      model::Point p;
      p.name = kv.first.as<std::string>();
      p.where = at(kv.first);
      const YAML::Node& v = kv.second;
      if (!v.IsMap()) throw Error(at(v), "point '" + p.name + "': expected {fixed_in: N} or {from: P, position: [x, y, z], frame: F}");
      check_keys(v, {"fixed_in", "from", "position", "frame"}, "point '" + p.name + "'", file_);
      if (v["fixed_in"]) {
        if (v["from"] || v["position"]) throw Error(at(v), "point '" + p.name + "': use either 'fixed_in:' or 'from:'/'position:'");
        const std::string f = v["fixed_in"].as<std::string>();
        if (f != d_.frames[0].name)
          throw Error(at(v["fixed_in"]), "point '" + p.name + "': 'fixed_in:' places a point at the origin of the inertial frame '" +
                                              d_.frames[0].name + "'; for a point fixed in '" + f + "' use from/position/frame");
      } else {
        if (!v["from"] || !v["position"]) throw Error(at(v), "point '" + p.name + "' needs 'from:' and 'position:' (or 'fixed_in:')");
        p.from = v["from"].as<std::string>();
      }
      pending.push_back(std::move(p));
      nodes.push_back(v);
    }
    std::vector<std::string> names, deps;
    std::vector<Location> where;
    for (const auto& p : pending) names.push_back(p.name), deps.push_back(p.from), where.push_back(p.where);
    for (std::size_t i : topological(names, deps, where, "point", {})) {
      model::Point& p = pending[i];
      const YAML::Node& v = nodes[i];
      if (v["position"]) p.position = vector(v["position"], v["frame"], kGeometry, "point '" + p.name + "' position");
      else p.position.components = {Expr{0, "0", p.where}, Expr{0, "0", p.where}, Expr{0, "0", p.where}};
      d_.points.push_back(std::move(p));
    }
  }

  void speed_definitions(const YAML::Node& root) {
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
        if (i < 0) {
          std::string near = symbolic::nearest_of(coord, d_.coordinate_names);
          throw Error(at(kv.first), "kinematics: '" + key + "' is not the rate of a coordinate" + (near.empty() ? "" : "; did you mean '" + near + "''?"));
        }
        d_.kinematics[i] = expression(kv.second, kGeometry | mask(Kind::speed), "kinematics of " + coord + "'");
        seen[i] = true;
      }
      for (std::size_t i = 0; i < seen.size(); ++i)
        if (!seen[i]) throw Error(at(k), "kinematics: missing the rate of coordinate '" + d_.coordinate_names[i] + "'");
      return;
    }
    if (!speeds) {
      for (std::size_t i = 0; i < d_.speeds.size(); ++i)
        d_.speed_definitions.push_back({d_.speed_names[i], model::SpeedDefinition::Type::expression,
                                        Expr{d_.rates[i], d_.coordinate_names[i] + "'", Location{file_, 0, 0}}, "", "", {}, Location{file_, 0, 0}});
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

  static bool has_body_node(const YAML::Node& root, const std::string& name) {
    return root["bodies"] && root["bodies"].IsMap() && root["bodies"][name];
  }

  Expr positive_constant(const YAML::Node& node, const std::string& what) {
    Expr e = expression(node, kConstant, what);
    GiNaC::exmap values;
    for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
    GiNaC::ex v = e.value.subs(values).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw Error(e.where, what + " must evaluate to a number");
    double x = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
    if (!(x > 0)) throw Error(e.where, what + " must be positive, got " + std::to_string(x) + " (\"" + e.text + "\")");
    return e;
  }

  void particles(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) throw Error(at(node), "particles must be a mapping point: {mass: m}");
    for (const auto& kv : node) {
      model::Particle p;
      p.point = point_name(kv.first, "particle");
      p.where = at(kv.first);
      if (!kv.second.IsMap() || !kv.second["mass"]) throw Error(at(kv.second), "particle '" + p.point + "' needs {mass: m}");
      check_keys(kv.second, {"mass"}, "particle '" + p.point + "'", file_);
      p.mass = positive_constant(kv.second["mass"], "mass of particle '" + p.point + "'");
      d_.particles.push_back(std::move(p));
    }
  }

  void bodies(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) throw Error(at(node), "bodies must be a mapping name: {frame, mass_center, mass, inertia}");
    for (const auto& kv : node) {
      model::Body b;
      b.name = kv.first.as<std::string>();
      b.where = at(kv.first);
      const std::string what = "body '" + b.name + "'";
      const YAML::Node v = kv.second;
      if (!v.IsMap()) throw Error(at(v), what + ": expected {frame: F, mass_center: P, mass: m, inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Izx]}");
      check_keys(v, {"frame", "mass_center", "mass", "inertia"}, what, file_);
      for (const char* key : {"frame", "mass_center", "mass", "inertia"})
        if (!v[key]) throw Error(at(v), what + " needs '" + key + ":'");
      b.frame = frame_name(v["frame"], what);
      b.mass_center = point_name(v["mass_center"], what + " mass_center");
      b.mass = positive_constant(v["mass"], "mass of " + what);
      inertia(v["inertia"], b, what);
      d_.bodies.push_back(std::move(b));
    }
  }

  // [Ixx, Iyy, Izz, Ixy, Iyz, Izx] or a full 3x3 matrix (which must be symmetric).
  void inertia(const YAML::Node& node, model::Body& b, const std::string& what) {
    const std::string w = "inertia of " + what;
    if (node.IsSequence() && node.size() == 6) {
      for (std::size_t i = 0; i < 6; ++i) b.inertia[i] = expression(node[i], kConstant, w);
    } else if (node.IsSequence() && node.size() == 3 && node[0].IsSequence()) {
      std::array<std::array<Expr, 3>, 3> m;
      for (std::size_t i = 0; i < 3; ++i) {
        if (!node[i].IsSequence() || node[i].size() != 3) throw Error(at(node[i]), w + ": each row of the matrix must have 3 entries");
        for (std::size_t j = 0; j < 3; ++j) m[i][j] = expression(node[i][j], kConstant, w);
      }
      for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {2, 0}}) {
        double a = value_of(m[i][j]), c = value_of(m[j][i]);
        if (std::abs(a - c) > 1e-12 * (1 + std::abs(a)))
          throw Error(at(node), w + " is not symmetric: I" + "xyz"[i] + "xyz"[j] + " = " + std::to_string(a) + " but I" +
                                    "xyz"[j] + "xyz"[i] + " = " + std::to_string(c));
      }
      b.inertia = {m[0][0], m[1][1], m[2][2], m[0][1], m[1][2], m[2][0]};
    } else {
      throw Error(at(node), w + " must be [Ixx, Iyy, Izz, Ixy, Iyz, Izx] or a 3x3 matrix");
    }
    double I[3][3] = {{value_of(b.inertia[0]), value_of(b.inertia[3]), value_of(b.inertia[5])},
                      {value_of(b.inertia[3]), value_of(b.inertia[1]), value_of(b.inertia[4])},
                      {value_of(b.inertia[5]), value_of(b.inertia[4]), value_of(b.inertia[2])}};
    Eigen::Matrix3d M;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) = I[i][j];
    const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues();  // ascending
    if (!(l[0] > 0)) {
      std::ostringstream os;
      os << w << " is not positive definite (principal moments " << l[0] << ", " << l[1] << ", " << l[2]
         << "); a central inertia matrix has positive principal moments";
      throw Error(at(node), os.str());
    }
    // Principal moments of a real body obey I3 <= I1 + I2 (equality for a lamina); allow round-off.
    if (l[2] > (l[0] + l[1]) * (1 + 1e-9)) {
      std::ostringstream os;
      os << w << ": principal moments (" << l[0] << ", " << l[1] << ", " << l[2]
         << ") violate the triangle inequality (the largest may not exceed the sum of the other two); no mass distribution has them";
      throw Error(at(node), os.str());
    }
  }

  double value_of(const Expr& e) {
    GiNaC::exmap values;
    for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
    GiNaC::ex v = e.value.subs(values).evalf();
    if (!GiNaC::is_a<GiNaC::numeric>(v)) throw Error(e.where, "\"" + e.text + "\" must evaluate to a number");
    return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  }

  std::vector<model::Constraint> constraint_list(const YAML::Node& node, const std::string& kind, symbolic::KindMask allowed,
                                                 std::size_t first_number) {
    std::vector<model::Constraint> out;
    if (!node) return out;
    if (!node.IsSequence()) throw Error(at(node), kind + " constraints must be a list of expressions or {name, expr}");
    for (std::size_t i = 0; i < node.size(); ++i) {
      model::Constraint c;
      c.name = kind + "[" + std::to_string(first_number + i) + "]";
      const YAML::Node item = node[i];
      if (item.IsMap()) {
        check_keys(item, {"name", "expr"}, kind + " constraint", file_);
        if (!item["expr"]) throw Error(at(item), kind + " constraint needs 'expr:'");
        if (item["name"]) c.name = item["name"].as<std::string>();
      }
      c.expr = expression(item.IsMap() ? item["expr"] : item, allowed, kind + " constraint '" + c.name + "'");
      out.push_back(std::move(c));
    }
    return out;
  }

  model::ConstraintSet constraint_set(const YAML::Node& node, const std::string& what, bool is_base) {
    if (!node.IsMap()) throw Error(at(node), what + " must be a mapping with holonomic:, nonholonomic: and dependent:");
    check_keys(node, {"holonomic", "nonholonomic", "dependent"}, what, file_);
    model::ConstraintSet set;
    set.where = at(node);
    std::size_t offset_h = is_base ? 1 : d_.constraints.holonomic.size() + 1;
    std::size_t offset_n = is_base ? 1 : d_.constraints.nonholonomic.size() + 1;
    set.holonomic = constraint_list(node["holonomic"], "holonomic", kGeometry, offset_h);
    set.nonholonomic = constraint_list(node["nonholonomic"], "nonholonomic", kGeometry | mask(Kind::speed), offset_n);
    const std::size_t count = set.holonomic.size() + set.nonholonomic.size();
    const YAML::Node dep = node["dependent"];
    if (count > 0 && (!dep || !dep.IsSequence()))
      throw Error(at(node), what + ": list the " + std::to_string(count) + " dependent speed(s) the constraints eliminate under 'dependent:'");
    if (dep) {
      if (!dep.IsSequence()) throw Error(at(dep), what + ": 'dependent:' must be a list of speed names");
      for (const auto& s : dep) {
        std::string name = speed_name(s, what + " dependent");
        if (std::find(set.dependent.begin(), set.dependent.end(), name) != set.dependent.end())
          throw Error(at(s), what + ": speed '" + name + "' is listed twice under 'dependent:'");
        if (!is_base && std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) != d_.constraints.dependent.end())
          throw Error(at(s), what + ": speed '" + name + "' is already dependent before the activation; choose an independent speed");
        set.dependent.push_back(name);
      }
      if (set.dependent.size() != count)
        throw Error(at(dep), what + ": " + std::to_string(count) + " constraint(s) need exactly " + std::to_string(count) +
                                 " dependent speed(s), got " + std::to_string(set.dependent.size()));
    }
    return set;
  }

  void state(const YAML::Node& node) {
    if (!node.IsMap()) throw Error(at(node), "state must be a mapping with coordinates:, speeds:, solve:, time:");
    check_keys(node, {"time", "coordinates", "solve", "speeds"}, "state", file_);
    model::State s;
    s.where = at(node);
    if (node["time"]) s.time = read_number(node["time"], "state time", file_);
    if (const double* o = override_for("time")) s.time = *o;
    if (const YAML::Node c = node["coordinates"]) {
      if (!c.IsMap()) throw Error(at(c), "state coordinates must be a mapping name: value");
      for (const auto& kv : c) {
        const std::string name = known_name(kv.first, d_.coordinate_names, "coordinate", "state");
        s.coordinates[name] = read_number(kv.second, "state coordinate '" + name + "'", file_);
      }
    }
    for (const auto& name : d_.coordinate_names)
      if (const double* o = override_for(name)) s.coordinates[name] = *o;
    if (const YAML::Node v = node["solve"]) {
      if (!v.IsSequence()) throw Error(at(v), "state solve must be a list of coordinates");
      for (const auto& c : v) {
        s.solve.push_back(known_name(c, d_.coordinate_names, "coordinate", "state solve"));
      }
      if (s.solve.size() != d_.constraints.holonomic.size())
        throw Error(at(v), "state solve lists " + std::to_string(s.solve.size()) + " coordinate(s) but there are " +
                               std::to_string(d_.constraints.holonomic.size()) + " holonomic constraint(s); list one coordinate per constraint");
    }
    if (const YAML::Node v = node["speeds"]) {
      if (!v.IsMap()) throw Error(at(v), "state speeds must be a mapping name: value");
      for (const auto& kv : v) {
        std::string name = speed_name(kv.first, "state speeds");
        if (std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) != d_.constraints.dependent.end())
          throw Error(at(kv.first), "state speeds: '" + name + "' is a dependent speed; it follows from the constraints, give only independent speeds");
        s.speeds[name] = read_number(kv.second, "state speed '" + name + "'", file_);
      }
    }
    for (const auto& name : d_.speed_names)
      if (const double* o = override_for(name)) s.speeds[name] = *o;
    d_.state = std::move(s);
  }

  void impulse(const YAML::Node& node) {
    if (!node.IsMap()) throw Error(at(node), "impulse must be a mapping with impacts:, applied:, activate:, method:");
    check_keys(node, {"impacts", "applied", "activate", "method"}, "impulse", file_);
    model::ImpulseSpec spec;
    spec.where = at(node);
    if (const YAML::Node m = node["method"]) {
      const std::string method = m.as<std::string>();
      if (method == "nonminimal") spec.method = impulse::Method::nonminimal;
      else if (method == "minimal") spec.method = impulse::Method::minimal;
      else throw Error(at(m), "impulse method '" + method + "': expected 'nonminimal' or 'minimal'");
    }
    if (const YAML::Node list = node["impacts"]) {
      if (!list.IsSequence()) throw Error(at(list), "impacts must be a list of {name, points: [A, B], normal, restitution}");
      for (std::size_t i = 0; i < list.size(); ++i) {
        const YAML::Node v = list[i];
        model::Impact im;
        im.where = at(v);
        im.name = "impact" + std::to_string(i + 1);
        if (!v.IsMap()) throw Error(at(v), "impact must be {name, points: [A, B], normal: [..], restitution: e}");
        check_keys(v, {"name", "points", "normal", "frame", "restitution"}, "impact", file_);
        if (v["name"]) im.name = v["name"].as<std::string>();
        const std::string what = "impact '" + im.name + "'";
        const YAML::Node pts = v["points"];
        if (!pts || !pts.IsSequence() || pts.size() != 2) throw Error(pts ? at(pts) : at(v), what + ": 'points:' must be [A, B] (A strikes B)");
        im.point_a = point_name(pts[0], what);
        im.point_b = point_name(pts[1], what);
        if (im.point_a == im.point_b) throw Error(at(pts), what + ": a point cannot strike itself");
        if (!v["normal"]) throw Error(at(v), what + " needs 'normal: [x, y, z]'");
        im.normal = vector(v["normal"], v["frame"], kGeometry, what + " normal");
        if (!v["restitution"]) throw Error(at(v), what + " needs 'restitution: e' (0 plastic ... 1 elastic)");
        im.restitution = read_number(v["restitution"], what + " restitution", file_);
        if (im.restitution < 0 || im.restitution > 1)
          throw Error(at(v["restitution"]), what + ": restitution must lie in [0, 1], got " + v["restitution"].Scalar());
        spec.impacts.push_back(std::move(im));
      }
    }
    if (const YAML::Node list = node["applied"]) {
      if (!list.IsSequence()) throw Error(at(list), "applied must be a list of {point, impulse} or {body, angular_impulse}");
      for (const auto& v : list) {
        model::AppliedImpulse a;
        a.where = at(v);
        if (!v.IsMap()) throw Error(at(v), "applied impulse must be {point: P, impulse: [..]} or {body: B, angular_impulse: [..]}");
        check_keys(v, {"point", "impulse", "body", "angular_impulse", "frame"}, "applied impulse", file_);
        if (v["point"] && v["impulse"]) {
          a.point = point_name(v["point"], "applied impulse");
          a.value = vector(v["impulse"], v["frame"], kGeometry, "applied impulse on '" + a.point + "'");
        } else if (v["body"] && v["angular_impulse"]) {
          a.body = body_name(v["body"], "applied angular impulse");
          a.value = vector(v["angular_impulse"], v["frame"], kGeometry, "angular impulse on '" + a.body + "'");
        } else {
          throw Error(at(v), "applied impulse must be {point: P, impulse: [..]} or {body: B, angular_impulse: [..]}");
        }
        spec.applied.push_back(std::move(a));
      }
    }
    if (const YAML::Node act = node["activate"]) spec.activate = constraint_set(act, "impulse activate", false);
    if (spec.impacts.empty() && spec.applied.empty() && spec.activate.empty())
      throw Error(at(node), "impulse: nothing happens; give impacts:, applied: or activate:");
    d_.impulse = std::move(spec);
  }

  // ---- loads: and simulate: (continuous motion, issue 3) ----


  void required(const YAML::Node& map, const char* key, const std::string& what, const std::string& form) {
    if (!map[key]) throw Error(at(map), what + " needs '" + key + ":' (expected " + form + ")");
  }

  void loads(const YAML::Node& node) {
    if (!node.IsMap()) throw Error(at(node), "loads must be a mapping with gravity:, forces:, torques:, springs:");
    check_keys(node, {"gravity", "forces", "torques", "springs"}, "loads", file_);
    constexpr symbolic::KindMask kLoad = kGeometry | mask(Kind::speed);
    model::Loads& l = d_.loads;
    l.where = at(node);
    // Gravity is in the inertial frame: loads has no 'frame' key, so node["frame"] is undefined.
    if (node["gravity"]) l.gravity = vector(node["gravity"], node["frame"], kConstant, "gravity");
    auto list = [&](const char* key, const std::string& form) {
      const YAML::Node n = node[key];
      if (n && !n.IsSequence()) throw Error(at(n), std::string("loads ") + key + " must be a list of " + form);
      return n;
    };
    const std::string force_form = "{point: P, force: [x, y, z], frame: F}";
    for (const auto& v : list("forces", force_form)) {
      if (!v.IsMap()) throw Error(at(v), "a force must be " + force_form);
      check_keys(v, {"point", "force", "frame"}, "force", file_);
      required(v, "point", "force", force_form);
      required(v, "force", "force", force_form);
      model::PointForce f;
      f.where = at(v);
      f.point = point_name(v["point"], "force");
      f.force = vector(v["force"], v["frame"], kLoad, "force on '" + f.point + "'");
      l.forces.push_back(std::move(f));
    }
    const std::string torque_form = "{body: B, torque: [x, y, z], frame: F}";
    for (const auto& v : list("torques", torque_form)) {
      if (!v.IsMap()) throw Error(at(v), "a torque must be " + torque_form);
      check_keys(v, {"body", "torque", "frame"}, "torque", file_);
      required(v, "body", "torque", torque_form);
      required(v, "torque", "torque", torque_form);
      model::BodyTorque t;
      t.where = at(v);
      t.body = body_name(v["body"], "torque");
      t.torque = vector(v["torque"], v["frame"], kLoad, "torque on '" + t.body + "'");
      l.torques.push_back(std::move(t));
    }
    const std::string spring_form = "{between: [P, Q], stiffness: k, length: l0, damping: c}";
    for (const auto& v : list("springs", spring_form)) {
      if (!v.IsMap()) throw Error(at(v), "a spring must be " + spring_form);
      check_keys(v, {"between", "stiffness", "length", "damping"}, "spring", file_);
      required(v, "between", "spring", spring_form);
      const YAML::Node& between = v["between"];
      if (!between.IsSequence() || between.size() != 2) throw Error(at(between), "spring 'between:' must be [P, Q], two points");
      model::Spring sp;
      sp.where = at(v);
      sp.point_a = point_name(between[0], "spring");
      sp.point_b = point_name(between[1], "spring");
      if (sp.point_a == sp.point_b) throw Error(at(between), "spring: the two points must differ, got '" + sp.point_a + "' twice");
      const std::string what = "spring between '" + sp.point_a + "' and '" + sp.point_b + "'";
      auto coefficient = [&](const char* key, const std::string& label) {
        if (!v[key]) return Expr{0, "0", sp.where};
        return expression(v[key], kLoad, what + " " + label);
      };
      sp.stiffness = coefficient("stiffness", "stiffness");
      sp.length = coefficient("length", "free length");
      sp.damping = coefficient("damping", "damping");
      l.springs.push_back(std::move(sp));
    }
  }

  void simulate(const YAML::Node& node) {
    if (!node.IsMap()) throw Error(at(node), "simulate must be a mapping with duration:, output:, integrator:, contacts:, events:");
    check_keys(node, {"duration", "output", "integrator", "active", "contacts", "events"}, "simulate", file_);
    model::SimulateSpec s;
    s.where = at(node);
    if (!node["duration"]) throw Error(at(node), "simulate needs 'duration:' (the simulated time, s)");
    s.duration = read_number(node["duration"], "simulate duration", file_);
    if (!(s.duration > 0)) throw Error(at(node["duration"]), "simulate duration must be positive, got " + node["duration"].Scalar());
    s.output = s.duration / 1000;
    if (node["output"]) {
      s.output = read_number(node["output"], "simulate output interval", file_);
      if (!(s.output > 0)) throw Error(at(node["output"]), "simulate output interval must be positive, got " + node["output"].Scalar());
    }
    if (const YAML::Node& in = node["integrator"]) integrator(in, s);
    if (const YAML::Node& list = node["contacts"]) {
      if (!list.IsSequence()) throw Error(at(list), "contacts must be a list of {name, point, gap, normal, restitution}");
      for (std::size_t i = 0; i < list.size(); ++i) s.contacts.push_back(contact(list[i], i));
    }
    if (const YAML::Node& list = node["events"]) {
      if (!list.IsSequence()) throw Error(at(list), "events must be a list of {name, when, direction, activate, deactivate}");
      for (std::size_t i = 0; i < list.size(); ++i) s.events.push_back(event(list[i], i, list));
    }
    if (const YAML::Node& a = node["active"]) {
      if (!a.IsSequence()) throw Error(at(a), "simulate active must be a list of names of constraints that events activate");
      std::vector<std::string> known;
      for (const auto& e : s.events)
        for (const auto* set : {&e.activate.holonomic, &e.activate.nonholonomic})
          for (const auto& c : *set) known.push_back(c.name);
      for (const auto& n : a) {
        const std::string name = n.as<std::string>();
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          std::string near = symbolic::nearest_of(name, known);
          throw Error(at(n), "simulate active: '" + name + "' is not a named constraint of any event's activate:" +
                                 (near.empty() ? "" : "; did you mean '" + near + "'?"));
        }
        s.active.push_back(name);
      }
    }
    d_.simulate = std::move(s);
  }

  void integrator(const YAML::Node& in, model::SimulateSpec& s) {
    if (!in.IsMap()) throw Error(at(in), "integrator must be {method: bdf | adams | rk4, rtol, atol, step}");
    check_keys(in, {"method", "rtol", "atol", "step"}, "integrator", file_);
    if (const YAML::Node& m = in["method"]) {
      const std::string method = m.as<std::string>();
      if (method == "bdf") s.method = integrate::Method::bdf;
      else if (method == "adams") s.method = integrate::Method::adams;
      else if (method == "rk4") s.method = integrate::Method::rk4;
      else throw Error(at(m), "integrator method '" + method + "': expected 'bdf', 'adams' or 'rk4'");
    }
    auto positive = [&](const char* key, double& out) {
      if (!in[key]) return;
      out = read_number(in[key], std::string("integrator ") + key, file_);
      if (!(out > 0)) throw Error(at(in[key]), std::string("integrator ") + key + " must be positive, got " + in[key].Scalar());
    };
    positive("rtol", s.rtol);
    positive("atol", s.atol);
    positive("step", s.step);
    if (s.method != integrate::Method::rk4 && in["step"])
      throw Error(at(in["step"]), "integrator step: only the fixed-step method rk4 takes 'step:' (bdf and adams choose their own steps from rtol, atol)");
  }

  // The inertial origin (a `fixed_in:` point), struck by one-point contacts. Every chain of
  // `from:` points starts at one, so a model with a point has it.
  std::string fixed_point() {
    for (const auto& p : d_.points)
      if (p.from.empty()) return p.name;
    KANEDYN_THROW_UNLESS(false, "no fixed_in point although points exist");
  }

  model::Contact contact(const YAML::Node& v, std::size_t i) {
    const std::string form = "{name, point: P (or points: [A, B]), gap: expr, normal: [x, y, z], restitution: e, rest_speed: v}";
    if (!v.IsMap()) throw Error(at(v), "a contact must be " + form);
    check_keys(v, {"name", "point", "points", "gap", "normal", "frame", "restitution", "rest_speed"}, "contact", file_);
    model::Contact c;
    c.where = at(v);
    c.name = v["name"] ? v["name"].as<std::string>() : "contact" + std::to_string(i + 1);
    const std::string what = "contact '" + c.name + "'";
    if (v["points"]) {
      const YAML::Node& pts = v["points"];
      if (!pts.IsSequence() || pts.size() != 2) throw Error(at(pts), what + ": 'points:' must be [A, B] (A strikes B)");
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
    c.restitution = read_number(v["restitution"], what + " restitution", file_);
    if (c.restitution < 0 || c.restitution > 1)
      throw Error(at(v["restitution"]), what + ": restitution must lie in [0, 1], got " + v["restitution"].Scalar());
    if (v["rest_speed"]) {
      c.rest_speed = read_number(v["rest_speed"], what + " rest_speed", file_);
      if (c.rest_speed < 0) throw Error(at(v["rest_speed"]), what + ": rest_speed must not be negative, got " + v["rest_speed"].Scalar());
    }
    return c;
  }

  model::Event event(const YAML::Node& v, std::size_t i, const YAML::Node& all) {
    const std::string form = "{name, when: expr, direction: rising | falling | any, activate: {...}, deactivate: [names], terminal: true}";
    if (!v.IsMap()) throw Error(at(v), "an event must be " + form);
    check_keys(v, {"name", "when", "direction", "activate", "deactivate", "terminal"}, "event", file_);
    model::Event e;
    e.where = at(v);
    e.name = v["name"] ? v["name"].as<std::string>() : "event" + std::to_string(i + 1);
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
        if (std::find(known.begin(), known.end(), name) == known.end()) {
          std::string near = symbolic::nearest_of(name, known);
          throw Error(at(n), what + ": cannot deactivate '" + name +
                                 "': it is not a named constraint of an event's activate: (the model's own constraints always hold)" +
                                 (near.empty() ? "" : "; did you mean '" + near + "'?"));
        }
        e.deactivate.push_back(name);
      }
    }
    if (const YAML::Node& t = v["terminal"]) e.terminal = t.as<bool>();
    return e;
  }
};

}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(Location{file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
}

model::Description load_model_from_string(const std::string& yaml, const std::string& name_for_errors,
                                          const Overrides& overrides) {
  const YAML::Node root = parse_yaml(yaml, name_for_errors);
  try {
    return Loader(name_for_errors, overrides).load(root);
  } catch (const YAML::Exception& e) {
    // Type mismatches (a list where a name was expected, ...) surface from yaml-cpp's conversions.
    throw Error(Location{name_for_errors, e.mark.line + 1, e.mark.column + 1}, "unexpected YAML structure: " + e.msg);
  }
}

model::Description load_model(const std::string& path, const Overrides& overrides) {
  std::ifstream in(path);
  if (!in) throw Error("cannot open model file '" + path + "' (no such file, or not readable)");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return load_model_from_string(buffer.str(), path, overrides);
}

}  // namespace kanedyn::io
