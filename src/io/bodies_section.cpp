// The bodies: section of a model file: rigid bodies with their frame, mass center, mass and inertia.
#include "model_reader.hpp"

#include "kanedyn/model/validate.hpp"

#include <Eigen/Core>

namespace kanedyn::io::detail {

void ModelReader::bodies(const YAML::Node& node) {
  if (!node) return;
  if (!node.IsMap()) throw Error(at(node), "bodies must be a mapping name: {frame, mass_center, mass, inertia}");
  for (const auto& kv : node) {
    model::Body b;
    b.name = read_name(kv.first, NameRule::identifier, "body", file_);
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

}  // namespace kanedyn::io::detail
