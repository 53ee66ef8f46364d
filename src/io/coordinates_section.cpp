// The coordinates: section of a model file: each coordinate and its rate symbol.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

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

}  // namespace kanedyn::io::detail
