// The frames: section of a model file: the inertial frame and each frame's rotation relative to
// its parent (axis-angle, an angle sequence or a quaternion).
#include "model_reader.hpp"

namespace kanedyn::io::detail {

void ModelReader::frames(const YAML::Node& node) {
  if (!node || !node.IsMap())
    throw Error(node ? at(node) : Location{file_, 1, 1},
                "frames must be a mapping with exactly one inertial frame, e.g. {N: inertial}");
  std::vector<model::Frame> others;
  std::vector<YAML::Node> nodes;
  for (const auto& kv : node) {
    model::Frame f;
    f.name = read_name(kv.first, NameRule::identifier, "frame", file_);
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

}  // namespace kanedyn::io::detail
