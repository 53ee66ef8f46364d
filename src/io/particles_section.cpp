// The particles: section of a model file: point masses.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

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

}  // namespace kanedyn::io::detail
