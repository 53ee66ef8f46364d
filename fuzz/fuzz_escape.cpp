// libFuzzer target: the escapes of io/escape.hpp over hostile text (any bytes: newlines, quotes,
// `*/`, `</script>`, backslashes, invalid UTF-8). Each escape's output must have its sink's safety
// property and, where the sink can decode it, decode back to the input; a violation aborts (a
// find). The viewer page is built too, with the text as its title.
#include "kanedyn/io/escape.hpp"
#include "kanedyn/io/html_report.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

using namespace kanedyn::io;

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_escape: %s\n", what);
  std::abort();
}
bool printable_ascii(char c) { return c >= 0x20 && c <= 0x7e; }
bool control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }

// A C++ string literal's value, as the compiler reads it (only the escapes cpp_string_literal
// writes are accepted).
std::string decode_cpp(std::string_view lit) {
  require(lit.size() >= 2 && lit.front() == '"' && lit.back() == '"', "C++ literal not in quotes");
  std::string out;
  for (std::size_t i = 1; i + 1 < lit.size(); ++i) {
    const char c = lit[i];
    require(printable_ascii(c), "C++ literal has a raw non-printable byte");
    require(c != '"', "C++ literal has an unescaped quote");
    if (c != '\\') {
      out += c;
      continue;
    }
    require(i + 2 < lit.size(), "C++ literal ends in a backslash");
    const char e = lit[++i];
    if (e == 'n') out += '\n';
    else if (e == 'r') out += '\r';
    else if (e == 't') out += '\t';
    else if (e == '"' || e == '\\') out += e;
    else {
      require(e >= '0' && e <= '3' && i + 2 < lit.size() - 1, "C++ literal: unknown escape");
      int v = 0;
      for (int k = 0; k < 3; ++k, ++i) {
        require(lit[i] >= '0' && lit[i] <= '7', "C++ literal: octal escape of fewer than three digits");
        v = 8 * v + (lit[i] - '0');
      }
      --i;
      out += static_cast<char>(v);
    }
  }
  return out;
}

// A quoted word with the quote written twice (gnuplot) or as '\'' (shell): its value.
std::string decode_single_quoted(std::string_view q, std::string_view quote_escape) {
  require(q.size() >= 2 && q.front() == '\'' && q.back() == '\'', "not in single quotes");
  std::string out;
  for (std::size_t i = 1; i + 1 < q.size(); ++i) {
    if (q[i] == '\'') {
      require(q.compare(i, quote_escape.size(), quote_escape) == 0, "a lone quote ends the string early");
      out += '\'';
      i += quote_escape.size() - 1;
    } else {
      out += q[i];
    }
  }
  return out;
}

std::string decode_csv(std::string_view f) {
  if (f.empty() || f.front() != '"') {
    require(f.find_first_of(",\"\r\n") == std::string_view::npos, "unquoted CSV field needs quotes");
    return std::string(f);
  }
  require(f.size() >= 2 && f.back() == '"', "CSV field not closed");
  std::string out;
  for (std::size_t i = 1; i + 1 < f.size(); ++i) {
    if (f[i] == '"') {
      require(f[i + 1] == '"' && i + 2 < f.size(), "lone quote inside a CSV field");
      ++i;
    }
    out += f[i];
  }
  return out;
}

void check_latex(std::string_view t) {
  static const std::string_view words[] = {"textbackslash{}", "textasciicircum{}", "textasciitilde{}"};
  for (std::size_t i = 0; i < t.size(); ++i) {
    require(!control(t[i]), "LaTeX text has a control byte");
    if (t[i] == '\\') {
      require(i + 1 < t.size(), "LaTeX text ends in a backslash");
      if (std::string_view("{}$&#_%").find(t[i + 1]) != std::string_view::npos) {
        ++i;
        continue;
      }
      bool known = false;
      for (const auto& w : words)
        if (t.compare(i + 1, w.size(), w) == 0) {
          i += w.size();
          known = true;
          break;
        }
      require(known, "LaTeX text: a backslash that starts a command");
    } else {
      require(std::string_view("{}$&#_%^~").find(t[i]) == std::string_view::npos, "LaTeX special not escaped");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string s(reinterpret_cast<const char*>(data), size);

  const std::string p = printable(s);
  for (char c : p) require(printable_ascii(c), "printable() left a non-printable byte");
  require(p.find("*/") == std::string::npos, "printable() left */");
  require(p.empty() || p.back() != '\\', "printable() ends in a backslash (a line splice)");

  for (char c : terminal_text(s)) require(!control(c) || c == '\n', "terminal text has a control byte");

  require(decode_cpp(cpp_string_literal(s)) == s, "C++ literal does not round-trip");

  const std::string g = gnuplot_quoted(s);
  for (char c : g) require(!control(c), "gnuplot string has a raw control byte");
  (void)decode_single_quoted(g, "''");

  require(decode_single_quoted(shell_quoted(s), "'\\''") == s, "shell word does not round-trip");
  require(decode_csv(csv_field(s)) == s, "CSV field does not round-trip");
  check_latex(latex_text(s));

  // The JSON of the page: valid UTF-8 or replaced, never a `<`, and the same value once parsed.
  const nlohmann::json value = s;
  const std::string dumped = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::string safe = json_for_script(dumped);
  require(safe.find_first_of("<>&") == std::string::npos, "JSON for a script has < > or &");
  require(nlohmann::json::parse(safe) == nlohmann::json::parse(dumped), "JSON for a script changed its value");
  const std::string page = view_page(nlohmann::json{{"format", "kanedyn-view"}, {"title", s}});
  const std::string_view marker = "window.KANEDYN = ";
  const std::size_t at = page.find(marker);
  require(at != std::string::npos, "the page lost its data");
  const std::size_t end = page.find(";</script>", at);
  require(end != std::string::npos && page.find('<', at) == end + 1, "the page's data has a <");

  if (is_identifier(s)) require(is_label(s) && printable(s) == s && csv_field(s) == s, "an identifier needs escaping");
  if (is_label(s)) require(printable(s) == s && csv_field(s) == s && is_utf8(s), "a label needs escaping");
  return 0;
}
