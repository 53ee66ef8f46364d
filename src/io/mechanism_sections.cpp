// The mechanism sections of a model file: parameters, coordinates, speeds and kinematics,
// definitions, frames, points, particles, bodies, constraints and the state.
#include "model_reader.hpp"

#include "kanedyn/model/validate.hpp"
#include "kanedyn/suggest.hpp"
#include "kanedyn/symbolic/guard.hpp"

#include <Eigen/Core>

#include <cmath>
#include <set>

namespace kanedyn::io::detail {

void ModelReader::parameters(const YAML::Node& node) {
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

void ModelReader::coordinates(const YAML::Node& node) {
  if (!node || !node.IsSequence() || node.size() == 0)
    throw Error(node ? at(node) : Location{file_, 1, 1},
                "coordinates must be a non-empty list of names, e.g. [q1, q2]");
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

// A definition is substituted wherever it is used, and GiNaC differentiates the substituted tree
// (its shared subexpressions are not remembered): a chain d_i = sin(d_{i-1}) + cos(d_{i-1}) doubles
// at every link, and its derivatives take exponential time. Bound the tree (counting stops at the
// limit, so the check itself stays cheap).
void ModelReader::check_expanded_size(const YAML::Node& node, const std::string& name, const GiNaC::ex& value) const {
  constexpr std::size_t kMaxDefinitionTerms = 20000;
  std::size_t terms = 0;
  for (auto it = value.preorder_begin(); it != value.preorder_end(); ++it)
    if (++terms > kMaxDefinitionTerms)
      throw Error(at(node), "definition '" + name + "' expands to more than " + std::to_string(kMaxDefinitionTerms) +
                                " terms once the definitions it uses are substituted (limit of the derivation); "
                                "introduce a coordinate or simplify the chain of definitions");
}

void ModelReader::definitions(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap()) throw Error(at(node), "definitions must be a mapping name: expression");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const auto& kv = *it;
    const std::string name = kv.first.as<std::string>();
    Expr e;
    try {
      e = expression(kv.second, symbolic::kAnyKind, "definition '" + name + "'");
    } catch (const Error& error) {
      // A name defined further down reads as unknown here: say so, not "did you mean ...".
      for (auto later = std::next(it); later != node.end(); ++later) {
        const std::string other = later->first.as<std::string>();
        if (error.message().rfind("unknown name '" + other + "'", 0) == 0)
          throw Error(error.where(), "definition '" + name + "' uses '" + other + "', which is defined after it (" +
                                         at(later->first).str() + "); definitions are read in order: move '" + other +
                                         "' above '" + name + "'");
      }
      throw;
    }
    check_expanded_size(kv.second, name, e.value);
    add_symbol(kv.first, name, e.value, Kind::definition);
  }
}

model::Rotation ModelReader::rotation(const YAML::Node& node, const std::string& what) {
  if (!node || !node.IsMap())
    throw Error(
        at(node),
        what +
            " must be {axis: [x, y, z], angle: expr}, {sequence: body-123, angles: [a, b, c]} or {quaternion: [e0, e1, e2, e3]}");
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
      throw Error(
          at(node["sequence"]),
          what + ": unknown rotation sequence '" + seq +
              "'; expected body-ijk or space-ijk with i, j, k in 1..3 and no axis repeated twice in a row (e.g. body-123, space-313)");
    r.space_fixed = space;
    for (int i = 0; i < 3; ++i) r.axes[i] = digits[i] - '1';
    const YAML::Node angles = node["angles"];
    if (!angles || !angles.IsSequence() || angles.size() != 3)
      throw Error(at(node), what + ": 'angles:' must be a list of 3 expressions");
    for (std::size_t i = 0; i < 3; ++i)
      r.angles[i] = expression(angles[i], kGeometry, what + " angle " + std::to_string(i + 1));
  } else if (node["quaternion"]) {
    check_keys(node, {"quaternion"}, what, file_);
    r.type = model::Rotation::Type::quaternion;
    const YAML::Node qn = node["quaternion"];
    if (!qn.IsSequence() || qn.size() != 4)
      throw Error(at(qn), what + ": 'quaternion:' must be a list of 4 expressions [e0, e1, e2, e3] (scalar first)");
    for (std::size_t i = 0; i < 4; ++i)
      r.quaternion[i] = expression(qn[i], kGeometry, what + " quaternion component e" + std::to_string(i));
  } else {
    throw Error(at(node), what + " must have 'axis'/'angle', 'sequence'/'angles' or 'quaternion'");
  }
  return r;
}

// The name of another frame or point: a non-empty scalar (an empty one would read as "no parent").
std::string ModelReader::reference(const YAML::Node& node, const std::string& what, const std::string& kind) const {
  if (!node.IsScalar() || node.Scalar().empty())
    throw Error(at(node), what + " must name a " + kind + ", got an empty value");
  return node.Scalar();
}

// A normal that is identically zero has no direction to normalise (the impulse solver divides by
// its length): refuse it here, where its line is known.
void ModelReader::check_nonzero_normal(const YAML::Node& node, const model::Vector& normal,
                                       const std::string& what) const {
  for (const auto& c : normal.components)
    if (!c.value.is_zero()) return;
  throw Error(at(node), what + ": the normal is zero; give its direction, e.g. [0, 1, 0]");
}

// Order in which items can be built so that each one's dependency comes first; reports unknown
// names and cycles. (Indices only: yaml-cpp nodes must never be assigned, which rewrites them.)
std::vector<std::size_t> ModelReader::topological(const std::vector<std::string>& names,
                                                  const std::vector<std::string>& deps,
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
    if (std::find(all.begin(), all.end(), deps[i]) == all.end())
      throw Error(where[i], kind + " '" + names[i] + "' refers to unknown " + kind + " '" + deps[i] + "'" +
                                did_you_mean(deps[i], all));
    throw Error(where[i], kind + " '" + names[i] + "' is part of a cycle of " + kind + "s (through '" + deps[i] + "')");
  }
  return order;
}

void ModelReader::frames(const YAML::Node& node) {
  if (!node || !node.IsMap())
    throw Error(node ? at(node) : Location{file_, 1, 1},
                "frames must be a mapping with exactly one inertial frame, e.g. {N: inertial}");
  std::vector<model::Frame> others;
  std::vector<YAML::Node> nodes;
  for (const auto& kv : node) {
    model::Frame f;
    f.name = kv.first.as<std::string>();
    f.where = at(kv.first);
    if (kv.second.IsScalar()) {
      if (kv.second.Scalar() != "inertial")
        throw Error(at(kv.second), "frame '" + f.name + "': expected 'inertial' or {parent: F, rotation: ...}");
      if (!d_.frames.empty())
        throw Error(at(kv.first),
                    "frame '" + f.name + "': only one frame may be inertial ('" + d_.frames[0].name + "' already is)");
      d_.frames.push_back(f);
      continue;
    }
    if (!kv.second.IsMap())
      throw Error(at(kv.second), "frame '" + f.name + "': expected 'inertial' or {parent: F, rotation: ...}");
    check_keys(kv.second, {"parent", "rotation"}, "frame '" + f.name + "'", file_);
    if (!kv.second["parent"]) throw Error(at(kv.second), "frame '" + f.name + "' needs 'parent:'");
    f.parent = reference(kv.second["parent"], "frame '" + f.name + "' parent", "frame");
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

void ModelReader::points(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap())
    throw Error(at(node), "points must be a mapping name: {fixed_in: N} or {from: P, position: [x, y, z], frame: F}");
  std::vector<model::Point> pending;
  std::vector<YAML::Node> nodes;
  for (const auto& kv : node) {
    model::Point p;
    p.name = kv.first.as<std::string>();
    p.where = at(kv.first);
    const YAML::Node& v = kv.second;
    if (!v.IsMap())
      throw Error(at(v), "point '" + p.name + "': expected {fixed_in: N} or {from: P, position: [x, y, z], frame: F}");
    check_keys(v, {"fixed_in", "from", "position", "frame", "disc_contact"}, "point '" + p.name + "'", file_);
    if (v["disc_contact"]) {
      if (v["fixed_in"] || v["from"] || v["position"] || v["frame"])
        throw Error(at(v), "point '" + p.name + "': a disc_contact point takes no fixed_in/from/position/frame");
      const YAML::Node dc = v["disc_contact"];
      if (!dc.IsMap() || !dc["center"])
        throw Error(at(dc), "point '" + p.name + "': disc_contact needs " + kDiscContactForm);
      p.from = reference(dc["center"], "point '" + p.name + "' disc_contact center", "point");
    } else if (v["fixed_in"]) {
      if (v["from"] || v["position"])
        throw Error(at(v), "point '" + p.name + "': use either 'fixed_in:' or 'from:'/'position:'");
      const std::string f = v["fixed_in"].as<std::string>();
      if (f != d_.frames[0].name)
        throw Error(at(v["fixed_in"]),
                    "point '" + p.name + "': 'fixed_in:' places a point at the origin of the inertial frame '" +
                        d_.frames[0].name + "'; for a point fixed in '" + f + "' use from/position/frame");
    } else {
      if (!v["from"] || !v["position"])
        throw Error(at(v), "point '" + p.name + "' needs 'from:' and 'position:' (or 'fixed_in:')");
      p.from = reference(v["from"], "point '" + p.name + "' from", "point");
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
    if (v["disc_contact"]) p.disc_contact = disc_contact(v["disc_contact"], "point '" + p.name + "' disc_contact");
    d_.points.push_back(std::move(p));
  }
}

model::DiscContact ModelReader::disc_contact(const YAML::Node& node, const std::string& what) {
  check_keys(node, {"center", "axis", "frame", "radius", "normal"}, what, file_);
  for (const char* key : {"axis", "frame", "radius", "normal"}) required(node, key, what, kDiscContactForm);
  model::DiscContact c;
  c.axis = unit_axis(node["axis"], what + " axis");
  c.frame = frame_name(node["frame"], what + " frame");
  c.radius = expression(node["radius"], kConstant, what + " radius");
  if (!(value_of(c.radius) > 0))
    throw Error(c.radius.where, what + ": the radius must be positive, got \"" + c.radius.text + "\"");
  c.normal = unit_axis(node["normal"], what + " normal");
  return c;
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

Expr ModelReader::mass(const YAML::Node& node, const std::string& what) {
  Expr e = expression(node, kConstant, what);
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d_.parameters.size(); ++i) values[d_.parameters[i]] = d_.parameter_values[i];
  const double x = symbolic::number_at(e.value, values, e.where, what);
  if (std::isnan(x)) throw Error(e.where, what + " must evaluate to a number");
  if (const std::string problem = model::mass_problem(x); !problem.empty())
    throw Error(e.where, what + problem + ", got " + std::to_string(x) + " (\"" + e.text + "\")");
  return e;
}

void ModelReader::particles(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap()) throw Error(at(node), "particles must be a mapping point: {mass: m}");
  for (const auto& kv : node) {
    model::Particle p;
    p.point = point_name(kv.first, "particle");
    p.where = at(kv.first);
    if (d_.points[static_cast<std::size_t>(d_.point_index(p.point))].disc_contact)
      throw Error(p.where, "particle '" + p.point + "': a disc_contact point moves over the rim, it carries no mass");
    if (!kv.second.IsMap() || !kv.second["mass"])
      throw Error(at(kv.second), "particle '" + p.point + "' needs {mass: m}");
    check_keys(kv.second, {"mass"}, "particle '" + p.point + "'", file_);
    p.mass = mass(kv.second["mass"], "mass of particle '" + p.point + "'");
    d_.particles.push_back(std::move(p));
  }
}

void ModelReader::bodies(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap()) throw Error(at(node), "bodies must be a mapping name: {frame, mass_center, mass, inertia}");
  for (const auto& kv : node) {
    model::Body b;
    b.name = kv.first.as<std::string>();
    b.where = at(kv.first);
    const std::string what = "body '" + b.name + "'";
    const YAML::Node v = kv.second;
    if (!v.IsMap())
      throw Error(at(v),
                  what + ": expected {frame: F, mass_center: P, mass: m, inertia: [Ixx, Iyy, Izz, Ixy, Iyz, Izx]}");
    check_keys(v, {"frame", "mass_center", "mass", "inertia"}, what, file_);
    for (const char* key : {"frame", "mass_center", "mass", "inertia"})
      if (!v[key]) throw Error(at(v), what + " needs '" + key + ":'");
    b.frame = frame_name(v["frame"], what);
    b.mass_center = point_name(v["mass_center"], what + " mass_center");
    if (d_.points[static_cast<std::size_t>(d_.point_index(b.mass_center))].disc_contact)
      throw Error(at(v["mass_center"]),
                  what + ": the mass center may not be a disc_contact point (it is no material point)");
    b.mass = mass(v["mass"], "mass of " + what);
    inertia(v["inertia"], b, what);
    d_.bodies.push_back(std::move(b));
  }
}

// [Ixx, Iyy, Izz, Ixy, Iyz, Izx] or a full 3x3 matrix (which must be symmetric).
void ModelReader::inertia(const YAML::Node& node, model::Body& b, const std::string& what) {
  const std::string w = "inertia of " + what;
  Eigen::Matrix3d M;  // its value, as given (a matrix may be asymmetric)
  if (node.IsSequence() && node.size() == 6) {
    for (std::size_t i = 0; i < 6; ++i) b.inertia[i] = expression(node[i], kConstant, w);
    const double I[6] = {value_of(b.inertia[0]), value_of(b.inertia[1]), value_of(b.inertia[2]),
                         value_of(b.inertia[3]), value_of(b.inertia[4]), value_of(b.inertia[5])};
    M << I[0], I[3], I[5], I[3], I[1], I[4], I[5], I[4], I[2];
  } else if (node.IsSequence() && node.size() == 3 && node[0].IsSequence()) {
    std::array<std::array<Expr, 3>, 3> m;
    for (std::size_t i = 0; i < 3; ++i) {
      if (!node[i].IsSequence() || node[i].size() != 3)
        throw Error(at(node[i]), w + ": each row of the matrix must have 3 entries");
      for (std::size_t j = 0; j < 3; ++j) m[i][j] = expression(node[i][j], kConstant, w);
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) = value_of(m[i][j]);
    b.inertia = {m[0][0], m[1][1], m[2][2], m[0][1], m[1][2], m[2][0]};
  } else if (node.IsSequence() && node.size() == 3 && node[0].IsScalar()) {
    // [Ixx, Iyy, Izz] (or the textbook planar [0, 0, I]): say how to write it.
    throw Error(at(node), w + " has 3 entries; give the products of inertia too: [" + node[0].Scalar() + ", " +
                              node[1].Scalar() + ", " + node[2].Scalar() +
                              ", 0, 0, 0] (Ixx, Iyy, Izz, Ixy, Iyz, Izx; all three moments positive: a planar body "
                              "turning about z may take a lamina's Ixx = Iyy = Izz/2)");
  } else {
    throw Error(at(node), w + " must be [Ixx, Iyy, Izz, Ixy, Iyz, Izx] or a 3x3 matrix");
  }
  if (const std::string problem = model::inertia_problem(M); !problem.empty()) throw Error(at(node), w + problem);
}

std::vector<model::Constraint> ModelReader::constraint_list(const YAML::Node& node, const std::string& kind,
                                                            symbolic::KindMask allowed, std::size_t first_number) {
  std::vector<model::Constraint> out;
  if (!node) return out;
  if (!node.IsSequence()) throw Error(at(node), kind + " constraints must be a list of expressions or {name, expr}");
  const bool holonomic = kind == "holonomic";
  const char* statement_key = holonomic ? "position_zero" : "velocity_zero";
  for (std::size_t i = 0; i < node.size(); ++i) {
    model::Constraint c;
    c.name = kind + "[" + std::to_string(first_number + out.size()) + "]";
    const YAML::Node item = node[i];
    if (item.IsMap()) {
      check_keys(item, {"name", "expr", statement_key}, kind + " constraint", file_);
      if (!item["expr"] && !item[statement_key])
        throw Error(at(item), kind + " constraint needs 'expr:' or '" + statement_key + ":'");
      if (item["expr"] && item[statement_key])
        throw Error(at(item), kind + " constraint: give either 'expr:' or '" + statement_key + ":', not both");
      if (item["name"]) c.name = item["name"].as<std::string>();
      if (item[statement_key]) {
        statement_constraints(item[statement_key], c.name, item["name"].IsDefined(), kind, first_number, out);
        continue;
      }
    }
    c.expr = expression(item.IsMap() ? item["expr"] : item, allowed, kind + " constraint '" + c.name + "'");
    out.push_back(std::move(c));
  }
  return out;
}

// {point: P, body: B, along: direction or list of directions, frame: F}: one constraint per
// direction (the three axes of the inertial frame when `along:` is omitted), named `name` for one
// direction and name.1, name.2, ... for several (unnamed ones continue kind[k]).
void ModelReader::statement_constraints(const YAML::Node& node, const std::string& name, bool named,
                                        const std::string& kind, std::size_t first_number,
                                        std::vector<model::Constraint>& out) {
  const bool holonomic = kind == "holonomic";
  const std::string form = holonomic ? "{point: P, along: [x, y, z], frame: F}"
                                     : "{point: P, body: B, along: [x, y, z] or a list of directions, frame: F}";
  const std::string what = kind + " constraint '" + name + "'";
  if (!node.IsMap()) throw Error(at(node), what + " must be " + form);
  if (holonomic) check_keys(node, {"point", "along", "frame"}, what, file_);
  else check_keys(node, {"point", "body", "along", "frame"}, what, file_);
  required(node, "point", what, form);
  model::KinematicStatement st;
  st.where = at(node);
  st.point = point_name(node["point"], what + " point");
  if (node["body"]) st.body = body_name(node["body"], what + " body");
  const int p = d_.point_index(st.point);
  if (d_.points[static_cast<std::size_t>(p)].disc_contact && st.body.empty() && !holonomic)
    throw Error(at(node["point"]), what + ": '" + st.point +
                                       "' is a disc's contact point, which moves over the rim; name the disc's body "
                                       "(body: B) to constrain its material point there");
  std::vector<model::Vector> directions;
  const YAML::Node along = node["along"];
  if (!along) {
    for (int k = 0; k < 3; ++k) {
      model::Vector e;
      for (int i = 0; i < 3; ++i) e.components[i] = Expr{i == k ? 1 : 0, i == k ? "1" : "0", st.where};
      e.where = st.where;
      directions.push_back(std::move(e));
    }
  } else if (along.IsSequence() && along.size() > 0 && along[0].IsSequence()) {
    for (std::size_t k = 0; k < along.size(); ++k)
      directions.push_back(vector(along[k], node["frame"], kGeometry, what + " along"));
  } else {
    directions.push_back(vector(along, node["frame"], kGeometry, what + " along"));
  }
  for (std::size_t k = 0; k < directions.size(); ++k) {
    bool zero = true;
    for (const auto& e : directions[k].components) zero = zero && e.value.is_zero();
    if (zero) throw Error(directions[k].where, what + ": the direction 'along:' is zero; give one, e.g. [0, 1, 0]");
    model::Constraint c;
    if (directions.size() == 1) c.name = named ? name : kind + "[" + std::to_string(first_number + out.size()) + "]";
    else
      c.name =
          named ? name + "." + std::to_string(k + 1) : kind + "[" + std::to_string(first_number + out.size()) + "]";
    st.along = directions[k];
    c.expr.where = st.where;
    c.expr.text = (holonomic ? "position_zero of " : "velocity_zero of ") + st.point;
    c.statement = st;
    out.push_back(std::move(c));
  }
}

model::ConstraintSet ModelReader::constraint_set(const YAML::Node& node, const std::string& what, bool is_base) {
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
    throw Error(at(node), what + ": list the " + std::to_string(count) +
                              " dependent speed(s) the constraints eliminate under 'dependent:'");
  if (dep) {
    if (!dep.IsSequence()) throw Error(at(dep), what + ": 'dependent:' must be a list of speed names");
    for (const auto& s : dep) {
      std::string name = speed_name(s, what + " dependent");
      if (std::find(set.dependent.begin(), set.dependent.end(), name) != set.dependent.end())
        throw Error(at(s), what + ": speed '" + name + "' is listed twice under 'dependent:'");
      if (!is_base && std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) !=
                          d_.constraints.dependent.end())
        throw Error(at(s), what + ": speed '" + name +
                               "' is already dependent before the activation; choose an independent speed");
      set.dependent.push_back(name);
    }
    if (set.dependent.size() != count)
      throw Error(at(dep), what + ": " + std::to_string(count) + " constraint(s) need exactly " +
                               std::to_string(count) + " dependent speed(s), got " +
                               std::to_string(set.dependent.size()));
  }
  return set;
}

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
  for (const auto& [name, value] : coordinate_expressions)
    s.coordinates[name] = state_value(value, "state coordinate '" + name + "'", s.coordinates, s.solve);
  if (const YAML::Node v = node["speeds"]) {
    if (!v.IsMap()) throw Error(at(v), "state speeds must be a mapping name: value");
    for (const auto& kv : v) {
      std::string name = speed_name(kv.first, "state speeds");
      if (std::find(d_.constraints.dependent.begin(), d_.constraints.dependent.end(), name) !=
          d_.constraints.dependent.end())
        throw Error(at(kv.first),
                    "state speeds: '" + name +
                        "' is a dependent speed; it follows from the constraints, give only independent speeds");
      s.speeds[name] = is_number(kv.second)
                           ? read_number(kv.second, "state speed '" + name + "'", file_)
                           : state_value(kv.second, "state speed '" + name + "'", s.coordinates, s.solve);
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
    }
  d_.state = std::move(s);
}

double ModelReader::state_value(const YAML::Node& node, const std::string& what,
                                const std::map<std::string, double>& known, const std::vector<std::string>& solved) {
  const Expr e = expression(node, kConstant | mask(Kind::coordinate), what);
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
