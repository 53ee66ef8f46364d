#include "kanedyn/symbolic/symbols.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/suggest.hpp"

#include <algorithm>
#include <array>

namespace kanedyn::symbolic {

const char* kind_name(Kind kind) {
  switch (kind) {
    case Kind::parameter:
      return "parameter";
    case Kind::coordinate:
      return "coordinate";
    case Kind::rate:
      return "coordinate rate";
    case Kind::speed:
      return "speed";
    case Kind::time:
      return "time";
    case Kind::definition:
      return "definition";
    case Kind::constant:
      return "constant";
  }
  return "name";
}

static const std::array<const char*, 14> kFunctions = {"sin",  "cos",  "tan",  "asin", "acos", "atan", "atan2",
                                                       "sinh", "cosh", "tanh", "exp",  "log",  "sqrt", "abs"};

bool is_function_name(const std::string& name) {
  return std::find(kFunctions.begin(), kFunctions.end(), name) != kFunctions.end();
}

const Entry& SymbolTable::add(const std::string& name, GiNaC::ex value, Kind kind, int index) {
  if (is_function_name(name)) throw Error("'" + name + "' is a function name and cannot name a " + kind_name(kind));
  auto [it, inserted] = entries_.emplace(name, Entry{value, kind, index});
  if (!inserted)
    throw Error("'" + name + "' is already defined as a " + std::string(kind_name(it->second.kind)) +
                "; each name may be defined once");
  return it->second;
}

const Entry* SymbolTable::find(const std::string& name) const {
  auto it = entries_.find(name);
  return it == entries_.end() ? nullptr : &it->second;
}

std::string SymbolTable::nearest(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& [n, e] : entries_) names.push_back(n);
  for (const char* f : kFunctions) names.emplace_back(f);
  return kanedyn::nearest_of(name, names);
}

}  // namespace kanedyn::symbolic
