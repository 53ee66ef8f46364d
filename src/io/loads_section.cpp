// The loads: section of a model file: gravity, point forces, body torques and springs.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

void ModelReader::loads(const YAML::Node& node) {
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
    if (!between.IsSequence() || between.size() != 2)
      throw Error(at(between), "spring 'between:' must be [P, Q], two points");
    model::Spring sp;
    sp.where = at(v);
    sp.point_a = point_name(between[0], "spring");
    sp.point_b = point_name(between[1], "spring");
    if (sp.point_a == sp.point_b)
      throw Error(at(between), "spring: the two points must differ, got '" + sp.point_a + "' twice");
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

}  // namespace kanedyn::io::detail
