// The impulse: section of a model file: impacts, applied impulses, activated constraints and the
// method.
#include "kanedyn/impulse/law.hpp"
#include "model_reader.hpp"

#include "kanedyn/model/validate.hpp"

namespace kanedyn::io::detail {

void ModelReader::impulse(const YAML::Node& node) {
  if (!node.IsMap()) throw Error(at(node), "impulse must be a mapping with impacts:, applied:, activate:, method:");
  check_keys(node, {"impacts", "applied", "activate", "method"}, "impulse", file_);
  model::ImpulseSpec spec;
  spec.where = at(node);
  if (const YAML::Node m = node["method"]) spec.method = impulse::parse_method(m.as<std::string>(), at(m));
  if (const YAML::Node list = node["impacts"]) {
    if (!list.IsSequence())
      throw Error(at(list), "impacts must be a list of {name, points: [A, B], normal, restitution}");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node v = list[i];
      model::ImpactSpec im;
      im.where = at(v);
      im.name = "impact" + std::to_string(i + 1);
      if (!v.IsMap()) throw Error(at(v), "impact must be {name, points: [A, B], normal: [..], restitution: e}");
      check_keys(v, {"name", "points", "normal", "frame", "restitution"}, "impact", file_);
      if (v["name"]) im.name = read_name(v["name"], NameRule::label, "impact", file_);
      const std::string what = "impact '" + im.name + "'";
      const YAML::Node pts = v["points"];
      if (!pts || !pts.IsSequence() || pts.size() != 2)
        throw Error(pts ? at(pts) : at(v),
                    what + ": 'points:' must be [A, B], two points; the normal points from B towards A");
      im.point_a = point_name(pts[0], what);
      im.point_b = point_name(pts[1], what);
      if (im.point_a == im.point_b) throw Error(at(pts), what + ": a point cannot strike itself");
      if (!v["normal"]) throw Error(at(v), what + " needs 'normal: [x, y, z]'");
      im.normal = vector(v["normal"], v["frame"], kGeometry, what + " normal");
      check_nonzero_normal(v["normal"], im.normal, what);
      if (!v["restitution"]) throw Error(at(v), what + " needs 'restitution: e' (0 plastic ... 1 elastic)");
      // An expression in the parameters (restitution: e), kept symbolic so that a parameter changed
      // after loading acts; checked here at the file's values (and --set), and by the solve at its own.
      im.restitution = expression(v["restitution"], kConstant, what + " restitution");
      const double e = value_of(im.restitution);
      if (const std::string problem = impulse::restitution_problem(impulse::ImpactLaw{}, e); !problem.empty())
        throw Error(at(v["restitution"]), what + problem + ", got " + value_text(v["restitution"], e));
      spec.impacts.push_back(std::move(im));
    }
  }
  if (const YAML::Node list = node["applied"]) {
    if (!list.IsSequence())
      throw Error(at(list), "applied must be a list of {point, impulse} or {body, angular_impulse}");
    for (const auto& v : list) {
      model::AppliedImpulse a;
      a.where = at(v);
      if (!v.IsMap())
        throw Error(at(v), "applied impulse must be {point: P, impulse: [..]} or {body: B, angular_impulse: [..]}");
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

}  // namespace kanedyn::io::detail
