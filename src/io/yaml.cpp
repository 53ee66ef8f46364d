#include "kanedyn/io/yaml.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include "kanedyn/suggest.hpp"
#include "kanedyn/symbolic/number_text.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <tuple>
#include <unordered_set>
#include <vector>

namespace kanedyn::io {

Location location_of(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  if (m.line < 0) return Location{file, 0, 0};
  return Location{file, m.line + 1, m.column + 1};
}

void check_keys(const YAML::Node& node, const std::vector<std::string>& allowed, const std::string& what,
                const std::string& file) {
  std::vector<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      // "{angle: atan2(q2, 1)}" unquoted: YAML split the expression at its comma into a key "1)".
      const bool split = std::count(key.begin(), key.end(), ')') > std::count(key.begin(), key.end(), '(');
      throw Error(location_of(kv.first, file),
                  "unknown key '" + key + "' in " + what +
                      (split ? comma_hint(key) : did_you_mean(key, allowed) + " (expected one of: " + list + ")"));
    }
    if (std::find(seen.begin(), seen.end(), key) != seen.end())
      throw Error(location_of(kv.first, file), "key '" + key + "' is given twice in " + what);
    seen.push_back(key);
  }
}

std::string read_name(const YAML::Node& node, NameRule rule, const std::string& what, const std::string& file) {
  if (!node.IsScalar()) throw Error(location_of(node, file), what + " name must be a plain name, e.g. q1");
  check_name(node.Scalar(), rule, what, location_of(node, file));
  return node.Scalar();
}

void check_name(const std::string& name, NameRule rule, const std::string& what, const Location& where) {
  const bool identifier = rule == NameRule::identifier;
  if (identifier ? is_identifier(name) : is_label(name)) return;
  throw Error(where, what + " name '" + printable(name) + "' is not allowed: expected " +
                         (identifier ? kIdentifierRule : kLabelRule));
}

std::string read_free_text(const YAML::Node& node, const std::string& what, const std::string& file) {
  if (!node.IsScalar())
    throw Error(location_of(node, file), what + " must be text (quote it if it holds ': ' or starts with '[')");
  if (!is_utf8(node.Scalar()))
    throw Error(location_of(node, file), what + " is not valid UTF-8 text: '" + printable(node.Scalar()) + "'");
  return node.Scalar();
}

double read_number(const YAML::Node& node, const std::string& what, const std::string& file) {
  if (!node.IsScalar()) throw Error(location_of(node, file), what + " must be a number");
  const std::string text = node.Scalar();
  char* end = nullptr;
  double v = symbolic::strtod_c(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(v))
    throw Error(location_of(node, file), what + " must be a finite number, got '" + text + "'");
  return v;
}

std::string read_text_file(const std::string& path, const std::string& what) {
  // An ifstream opens a directory and reads nothing from it: it was reported as an empty model.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw Error(Location{path}, "is a directory, expected a " + what);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("cannot open " + what + " '" + path + "' (no such file, or not readable)");
  // Read in chunks, at most one byte past the limit: /dev/zero, /dev/urandom or a FIFO must not fill
  // the memory, and a small file must not pay for zeroing a buffer of the limit's size.
  std::string text;
  char chunk[1 << 16];
  while (text.size() <= kMaxInputFileBytes && in.read(chunk, sizeof chunk).gcount() > 0)
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
  require_input_text(text, path, what);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw Error(Location{path, 1, 1}, what + " is empty" + (text.empty() ? "" : " (blank lines only)") +
                                          ", expected a YAML mapping of sections");
  return text;
}

void require_input_text(const std::string& text, const std::string& file, const std::string& what) {
  if (text.size() > kMaxInputFileBytes)
    throw Error(Location{file, 1, 1}, what + " is larger than the limit of " +
                                          std::to_string(kMaxInputFileBytes >> 20) +
                                          " MiB (is it a model file? split large data out of it)");
  if (text.find('\0') != std::string::npos)
    throw Error(Location{file, 1, 1}, what + " contains NUL bytes: it is not a text file");
  // yaml-cpp keeps about 500 bytes per node: a 15 MB flow list of 7.5 million items took 2 GB
  // before the reader saw it. Every node but a document's first needs a comma, a line break or a
  // bracket, so their count bounds the nodes; a 300-link chain's file has a few thousand.
  const auto items = static_cast<std::size_t>(
      std::count_if(text.begin(), text.end(), [](char c) { return c == ',' || c == '\n' || c == '[' || c == '{'; }));
  if (items > kMaxInputItems)
    throw Error(Location{file, 1, 1}, what + " has " + std::to_string(items) +
                                          " YAML items (commas, brackets and lines), beyond the limit of " +
                                          std::to_string(kMaxInputItems) +
                                          " (about 100 MB once parsed): is it a model file?");
}

std::string comma_hint(const std::string& piece) {
  return "; '" + piece +
         "' looks like part of an expression that YAML split at a comma (inside [...] or {...} an unquoted comma "
         "separates items): quote the whole expression, e.g. \"atan2(q2, 1)\"";
}

namespace {
// YAML reads the key of `key: value` (an implicit key) only up to 1024 characters; yaml-cpp then
// reports the ':' after a longer key as "illegal map value", or a flow mapping { ... } holding one
// as "end of map flow not found". The first such key from the error's line on is the cause: name
// its length and the limit.
void explain_long_key(const std::string& text, const YAML::Mark& mark, const std::string& file) {
  if (mark.line < 0) return;
  std::size_t first = 0;  // the first character of the error's line
  for (int line = 0; line < mark.line; ++line) {
    first = text.find('\n', first);
    if (first == std::string::npos) return;
    ++first;
  }
  constexpr std::size_t kImplicitKeyLimit = 1024;
  const char* delimiters = " \t\r\n{},[]";
  // Only a ':' that ends a key (followed by a blank, a line end, ',' or '}'); the scan back from
  // each stops at the blank before it, so the whole walk is linear in the text.
  for (std::size_t colon = text.find(':', first); colon != std::string::npos; colon = text.find(':', colon + 1)) {
    const char next = colon + 1 < text.size() ? text[colon + 1] : '\n';
    if (next != ' ' && next != '\t' && next != '\r' && next != '\n' && next != ',' && next != '}') continue;
    const std::size_t before = colon == 0 ? std::string::npos : text.find_last_of(delimiters, colon - 1);
    const std::size_t start = before == std::string::npos ? 0 : before + 1;
    if (colon - start <= kImplicitKeyLimit) continue;
    std::size_t line_start = text.rfind('\n', start);
    line_start = line_start == std::string::npos ? 0 : line_start + 1;
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(start), '\n'));
    throw Error(Location{file, line, static_cast<int>(start - line_start) + 1},
                "YAML syntax: a key of " + std::to_string(colon - start) +
                    " characters; YAML reads a key (NAME: value) of at most " + std::to_string(kImplicitKeyLimit) +
                    " characters: shorten the name");
  }
}
}  // namespace

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    // yaml-cpp reports a tab in the indentation as "illegal map value" or similar: name the cause.
    for (std::size_t first = 0, line = 1; first < text.size() && line <= static_cast<std::size_t>(e.mark.line + 1);
         ++line) {
      const std::size_t end = std::min(text.find('\n', first), text.size());
      const std::size_t indent_end = text.find_first_not_of(" \t", first);
      if (text.find('\t', first) < std::min(indent_end, end))
        throw Error(Location{file, static_cast<int>(line), static_cast<int>(text.find('\t', first) - first) + 1},
                    "YAML syntax: a tab in the indentation (YAML indents with spaces only): replace it with spaces");
      first = end + 1;
    }
    explain_long_key(text, e.mark, file);
    throw Error(Location{file, e.mark.line + 1, e.mark.column + 1}, "YAML syntax: " + e.msg);
  }
}

namespace {
// A mapping that gives a key twice: yaml-cpp keeps both pairs and a reader that looks the key up
// sees one of them, so the other would be dropped without a word. check_keys refuses this in the
// sections with fixed keys (naming the section); this walk catches the mappings keyed by the
// user's names (parameters, speeds, points, state values, ...). Each node once, by its position:
// an alias repeats the node it names, and a document of nested aliases stays linear.
void reject_duplicate_keys(const YAML::Node& root, const std::string& file) {
  std::set<std::tuple<int, int, int>> visited;  // (line, column, node type)
  std::vector<YAML::Node> todo{root};
  while (!todo.empty()) {
    const YAML::Node node = todo.back();
    todo.pop_back();
    const YAML::Mark m = node.Mark();
    if (!visited.insert({m.line, m.column, static_cast<int>(node.Type())}).second) continue;
    if (node.IsMap()) {
      std::unordered_set<std::string> keys;
      for (const auto& kv : node) {
        if (kv.first.IsScalar() && !keys.insert(kv.first.Scalar()).second)
          throw Error(location_of(kv.first, file), "key '" + kv.first.Scalar() +
                                                       "' is given twice in one mapping (YAML would keep one of the "
                                                       "two values and drop the other); remove or rename one");
        todo.push_back(kv.second);
      }
    } else if (node.IsSequence()) {
      for (const auto& item : node) todo.push_back(item);
    }
  }
}
}  // namespace

void read_document(const std::string& text, const std::string& file,
                   const std::function<void(const YAML::Node& root)>& read) {
  require_input_text(text, file, "the input");  // a file's text was checked as it was read; a string's here
  const YAML::Node root = parse_yaml(text, file);
  try {
    read(root);
    reject_duplicate_keys(root, file);
  } catch (const YAML::Exception& e) {
    throw Error(Location{file, e.mark.line + 1, e.mark.column + 1}, "unexpected YAML structure: " + e.msg);
  }
}

}  // namespace kanedyn::io
