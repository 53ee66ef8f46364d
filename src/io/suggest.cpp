#include "kanedyn/io/suggest.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/symbolic/symbols.hpp"

#include <algorithm>

namespace kanedyn::io {

std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates,
                         const std::string& suffix) {
  const std::string near = symbolic::nearest_of(name, candidates);
  return near.empty() ? "" : "; did you mean '" + near + suffix + "'?";
}

const std::string& known_name(const std::string& name, const std::vector<std::string>& names, const std::string& kind,
                              const std::string& what, const Location& where) {
  if (std::find(names.begin(), names.end(), name) != names.end()) return name;
  throw Error(where, what + ": unknown " + kind + " '" + name + "'" + did_you_mean(name, names));
}

}  // namespace kanedyn::io
