// The names an expression may use and what each one is. A model's SymbolTable is filled by the
// loader in the order sections are read, so a definition may use only what precedes it.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

namespace kanedyn::symbolic {

enum class Kind { parameter, coordinate, rate, speed, time, definition, constant };
const char* kind_name(Kind kind);

// Bit mask of kinds an expression is allowed to use.
using KindMask = unsigned;
constexpr KindMask mask(Kind k) { return 1u << static_cast<unsigned>(k); }
constexpr KindMask kAnyKind = ~0u;

struct Entry {
  GiNaC::ex value;  // a symbol, or the expression of a definition / constant
  Kind kind;
  int index = -1;  // position within its kind (coordinate number, speed number, ...)
};

class SymbolTable {
 public:
  // Adds a name; throws kanedyn::Error if it is already taken or is a function name.
  const Entry& add(const std::string& name, GiNaC::ex value, Kind kind, int index = -1);
  const Entry* find(const std::string& name) const;
  // The known name closest to `name` (edit distance), or "" if none is reasonably close.
  std::string nearest(const std::string& name) const;
  const std::map<std::string, Entry>& entries() const { return entries_; }

 private:
  std::map<std::string, Entry> entries_;
};

// Functions the expression language knows, with their arity.
bool is_function_name(const std::string& name);

}  // namespace kanedyn::symbolic
