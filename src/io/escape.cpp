#include "kanedyn/io/escape.hpp"

#include <algorithm>
#include <cstdio>

namespace kanedyn::io {

namespace {
// Explicit ranges: std::isalpha depends on the locale (a Latin-1 locale calls 0xE9 a letter).
bool ascii_letter(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }
bool ascii_digit(char c) { return c >= '0' && c <= '9'; }
bool identifier_char(char c) { return ascii_letter(c) || ascii_digit(c) || c == '_'; }
bool printable_ascii(char c) { return c >= 0x20 && c <= 0x7e; }
// C0 controls and DEL; bytes >= 0x80 are not controls (char may be signed or not).
bool control(char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }
std::string hex_escape(char c) {
  char buf[5];
  std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
  return buf;
}
}  // namespace

bool is_identifier(std::string_view s) {
  return !s.empty() && (ascii_letter(s[0]) || s[0] == '_') && std::all_of(s.begin(), s.end(), identifier_char);
}

bool is_label(std::string_view s) {
  const auto label_char = [](char c) { return identifier_char(c) || c == '.' || c == ':' || c == '+' || c == '-'; };
  return !s.empty() && identifier_char(s[0]) && std::all_of(s.begin(), s.end(), label_char);
}

bool is_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = 0;
    char32_t cp = 0;
    if (b < 0x80) {
      ++i;
      continue;
    }
    if (b >= 0xc2 && b <= 0xdf) n = 1, cp = b & 0x1f;
    else if (b >= 0xe0 && b <= 0xef) n = 2, cp = b & 0x0f;
    else if (b >= 0xf0 && b <= 0xf4) n = 3, cp = b & 0x07;
    else return false;                    // a continuation byte first, or an overlong two-byte lead (0xc0, 0xc1)
    if (i + n >= s.size()) return false;  // cut short at the end
    for (std::size_t k = 1; k <= n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xc0) != 0x80) return false;
      cp = (cp << 6) | (c & 0x3f);
    }
    // Overlong forms, the UTF-16 surrogates and code points past U+10FFFF.
    if ((n == 2 && cp < 0x800) || (n == 3 && (cp < 0x10000 || cp > 0x10ffff)) || (cp >= 0xd800 && cp <= 0xdfff))
      return false;
    i += n + 1;
  }
  return true;
}

bool has_control(std::string_view s) { return std::any_of(s.begin(), s.end(), control); }

std::string printable(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '/' && i > 0 && s[i - 1] == '*') out += "\\x2f";
    else if (printable_ascii(c) && c != '\\') out += c;
    else out += hex_escape(c);
  }
  return out;
}

std::string terminal_text(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) out += control(c) && c != '\n' ? hex_escape(c) : std::string(1, c);
  return out;
}

std::string cpp_string_literal(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (printable_ascii(c)) {
          out += c;
        } else {
          char buf[5];
          std::snprintf(buf, sizeof buf, "\\%03o", static_cast<unsigned char>(c));
          out += buf;
        }
    }
  }
  return out + "\"";
}

std::string gnuplot_quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') out += "''";
    else if (control(c)) out += hex_escape(c);
    else out += c;
  }
  return out + "'";
}

std::string shell_quoted(std::string_view s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string json_for_script(std::string_view json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (std::size_t i = 0; i < json_text.size(); ++i) {
    const char c = json_text[i];
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else if (json_text.compare(i, 3, "\xe2\x80\xa8") == 0 || json_text.compare(i, 3, "\xe2\x80\xa9") == 0) {
      out += json_text[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string csv_field(std::string_view s) {
  if (s.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(s);
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string latex_text(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '\\':
        out += "\\textbackslash{}";
        break;
      case '{':
      case '}':
      case '$':
      case '&':
      case '#':
      case '_':
      case '%':
        out += '\\';
        out += c;
        break;
      case '^':
        out += "\\textasciicircum{}";
        break;
      case '~':
        out += "\\textasciitilde{}";
        break;
      default:
        out += control(c) ? ' ' : c;
    }
  }
  return out;
}

}  // namespace kanedyn::io
