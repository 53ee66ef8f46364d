#include "kanedyn/suggest.hpp"

#include <algorithm>

namespace kanedyn {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string nearest_of(const std::string& name, const std::vector<std::string>& candidates) {
  std::string best;
  std::size_t best_d = std::max<std::size_t>(2, name.size() / 2) + 1;
  for (const auto& c : candidates) {
    std::size_t d = edit_distance(name, c);
    if (d < best_d) best_d = d, best = c;
  }
  return best;
}

std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates,
                         const std::string& suffix) {
  const std::string near = nearest_of(name, candidates);
  return near.empty() ? "" : "; did you mean '" + near + suffix + "'?";
}

const std::string& known_name(const std::string& name, const std::vector<std::string>& names, const std::string& kind,
                              const std::string& what, const Location& where) {
  if (std::find(names.begin(), names.end(), name) != names.end()) return name;
  throw Error(where, what + ": unknown " + kind + " '" + name + "'" + did_you_mean(name, names));
}

}  // namespace kanedyn
