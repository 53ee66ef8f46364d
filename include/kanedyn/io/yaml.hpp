// YAML building blocks shared by every input reader (model files, attitude scenarios): located
// parsing, key checking and numbers, each error at the file, line and column of its node.
#pragma once

#include "kanedyn/error.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace kanedyn::io {

// Input files larger than this are refused before parsing (docs/reliability.md): model and
// scenario files are a few kilobytes; the limit keeps /dev/zero or a FIFO from filling the memory.
inline constexpr std::size_t kMaxInputFileBytes = std::size_t{16} << 20;
// And at most this many YAML items (commas, brackets and line breaks bound the nodes yaml-cpp
// makes, about 500 bytes each).
inline constexpr std::size_t kMaxInputItems = 200000;

// The whole text of an input file, at most kMaxInputFileBytes; `what` names it in errors.
std::string read_text_file(const std::string& path, const std::string& what);

// Throws kanedyn::Error at `file`:1:1 when `text` is over kMaxInputFileBytes or kMaxInputItems or
// has a NUL byte:
// for files (read_text_file) and for text from a program (kanedyn.loads, load_*_from_string).
void require_input_text(const std::string& text, const std::string& file, const std::string& what);

// Parses YAML text; a syntax error becomes a kanedyn::Error at its line and column (a tab in the
// indentation, yaml-cpp's "illegal map value", is named as such).
YAML::Node parse_yaml(const std::string& text, const std::string& file);
// The one shape of every reader: parses `text` and runs `read` on the root; yaml-cpp's conversion
// errors inside `read` (a list where a name was expected, ...) become kanedyn::Errors at their line
// and column.
void read_document(const std::string& text, const std::string& file,
                   const std::function<void(const YAML::Node& root)>& read);
// The advice for a piece of an expression that YAML split at an unquoted comma ("atan2(q2", "1)").
std::string comma_hint(const std::string& piece);
Location location_of(const YAML::Node& node, const std::string& file);
// Keys of `node` not in `allowed` are errors naming the nearest allowed key; so is a key given
// twice (yaml-cpp keeps both and lookups would silently see only the first).
void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& what,
                const std::string& file);
double read_number(const YAML::Node& node, const std::string& what, const std::string& file);

// The two character sets of names (io/escape.hpp, docs/model-format.md "Names").
enum class NameRule { identifier, label };
// The name declared at `node` (`what`: "coordinate", "impact", ...): a scalar in the set of `rule`,
// otherwise an error at its line and column that shows the name with its bytes escaped and says
// what is allowed. Names are checked once, where they are declared.
std::string read_name(const YAML::Node& node, NameRule rule, const std::string& what, const std::string& file);
// The same check of a name already read, with its location.
void check_name(const std::string& name, NameRule rule, const std::string& what, const Location& where);
// Free text (a file's `name:`, `description:`): any well-formed UTF-8 scalar; each writer escapes
// it for its sink. Otherwise an error at its line and column.
std::string read_free_text(const YAML::Node& node, const std::string& what, const std::string& file);

}  // namespace kanedyn::io
