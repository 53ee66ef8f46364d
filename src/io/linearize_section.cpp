// The `linearize:` section of a model file: the parameters that are the inputs w of
// x' = A x + B w, and the coordinates and speeds the linearization keeps.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

void ModelReader::linearize(const YAML::Node& node) {
  if (!node.IsMap()) throw Error(at(node), "linearize must be a mapping with inputs: [parameters] and keep: [names]");
  check_keys(node, {"inputs", "keep"}, "linearize", file_);
  model::LinearizeSpec spec;
  spec.where = at(node);
  if (const YAML::Node in = node["inputs"]) {
    if (!in.IsSequence()) throw Error(at(in), "linearize inputs must be a list of parameter names");
    for (const auto& n : in) spec.inputs.push_back(known_name(n, d_.parameter_names, "parameter", "linearize inputs"));
  }
  if (const YAML::Node keep = node["keep"]) {
    if (!keep.IsSequence()) throw Error(at(keep), "linearize keep must be a list of coordinate and speed names");
    std::vector<std::string> names = d_.coordinate_names;
    names.insert(names.end(), d_.speed_names.begin(), d_.speed_names.end());
    for (const auto& n : keep) spec.keep.push_back(known_name(n, names, "coordinate or speed", "linearize keep"));
  }
  d_.linearize = std::move(spec);
}

}  // namespace kanedyn::io::detail
