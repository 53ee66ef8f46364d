// The points: section of a model file: points fixed at the inertial origin, placed from another
// point, or a disc's contact point on a plane.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

void ModelReader::points(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap())
    throw Error(at(node), "points must be a mapping name: {fixed_in: N} or {from: P, position: [x, y, z], frame: F}");
  std::vector<model::Point> pending;
  std::vector<YAML::Node> nodes;
  for (const auto& kv : node) {
    model::Point p;
    p.name = read_name(kv.first, NameRule::identifier, "point", file_);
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

}  // namespace kanedyn::io::detail
