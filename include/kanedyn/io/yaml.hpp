// YAML building blocks shared by every input reader (model files, attitude scenarios): located
// parsing, key checking and numbers, each error at the file, line and column of its node.
#pragma once

#include "kanedyn/error.hpp"

#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace kanedyn::io {

// Parses YAML text; a syntax error becomes a kanedyn::Error at its line and column.
YAML::Node parse_yaml(const std::string& text, const std::string& file);
Location location_of(const YAML::Node& node, const std::string& file);
// Keys of `node` not in `allowed` are errors naming the nearest allowed key; so is a key given
// twice (yaml-cpp keeps both and lookups would silently see only the first).
void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& what,
                const std::string& file);
double read_number(const YAML::Node& node, const std::string& what, const std::string& file);

}  // namespace kanedyn::io
