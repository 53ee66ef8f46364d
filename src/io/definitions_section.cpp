// The definitions: section of a model file: named expressions, substituted where they are used.
#include "model_reader.hpp"

namespace kanedyn::io::detail {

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

}  // namespace kanedyn::io::detail
