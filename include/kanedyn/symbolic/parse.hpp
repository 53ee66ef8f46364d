// Infix expressions of the model format, parsed into GiNaC expressions with errors that point at
// the offending character of the model file.
#pragma once

#include "kanedyn/error.hpp"
#include "kanedyn/symbolic/symbols.hpp"

#include <cstddef>
#include <string>

namespace kanedyn::symbolic {

// Input limits (docs/reliability.md): deeper nesting or longer text is an error at parse time, so
// that no expression can overflow the stack of the recursive passes (parser, GiNaC, tape builder).
inline constexpr std::size_t kMaxNestingDepth = 200;
inline constexpr std::size_t kMaxExpressionLength = 100000;

struct ParseContext {
  const SymbolTable* symbols = nullptr;
  Location where;  // location of the expression's first character in its file
  KindMask allowed = kAnyKind;
  std::string what;  // e.g. "holonomic constraint 2": used in messages about forbidden kinds
};

// Grammar: sums and products of numbers, names, `name'` (the rate of a coordinate), function
// calls, parentheses, `^` (right-associative, binds tighter than unary minus).
GiNaC::ex parse(const std::string& text, const ParseContext& context);

}  // namespace kanedyn::symbolic
