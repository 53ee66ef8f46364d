// The parameters: section of a model file: names and default values (--set overrides them).
#include "model_reader.hpp"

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

}  // namespace kanedyn::io::detail
