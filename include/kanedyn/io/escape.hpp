// Text from a model file on its way out: the one place where names and free text (a model's
// `name:` and `description:`, impact, contact, event and controller names) are checked when read
// and escaped for each sink they are written to. A hostile model file must never run code: a
// newline in a gnuplot string runs the next line (gnuplot's `system`), in a generated `//` comment
// it makes C++ of the rest; `</script>` in the viewer's JSON ends the script. Every writer goes
// through these functions (docs/model-format.md, "Names"; docs/reliability.md).
#pragma once

#include <string>
#include <string_view>

namespace kanedyn::io {

// ---- what a name may be (checked by the readers at the name's declaration) ----

// [A-Za-z_][A-Za-z0-9_]*: parameters, coordinates, speeds, definitions, frames, points, bodies
// (the names expressions and references are written in). ASCII only, whatever the locale.
bool is_identifier(std::string_view s);
// [A-Za-z0-9_][A-Za-z0-9_.:+-]*: impacts, contacts, events, constraints, controllers (labels of
// outputs: `vfpi-aw`, `lock.1`).
bool is_label(std::string_view s);
// The rule of each, in words, for error messages.
inline constexpr const char* kIdentifierRule =
    "an ASCII letter or _ followed by letters, digits and _ (docs/model-format.md, Names)";
inline constexpr const char* kLabelRule =
    "an ASCII letter, digit or _ followed by letters, digits and _ . : + - (docs/model-format.md, Names)";
// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF):
// free text must be, since the JSON writer refuses anything else.
bool is_utf8(std::string_view s);

// True when `s` has a C0 control byte or DEL (a line break, a tab, an escape, ...).
bool has_control(std::string_view s);

// ---- escapes, one per sink ----

// Printable ASCII: every byte outside 0x20..0x7e and every backslash as \xHH, and `*/` as `*\x2f`.
// The result has no line break, never ends in a backslash (no line splice), and cannot close a
// comment: safe in a C++ `//` or `/* */` comment and in an error message shown on a terminal.
std::string printable(std::string_view s);
// Text for a terminal (the CLI's error messages, which quote what the user wrote): every control
// byte but the line feed, and DEL, as \xHH, so that no escape sequence reaches the terminal; UTF-8
// is kept.
std::string terminal_text(std::string_view s);
// A C++ string literal with its quotes: \" \\ \n \r \t, and every other byte outside 0x20..0x7e as
// a three-digit octal escape (octal escapes stop after three digits; \x would swallow a following
// hex digit). The literal's value is `s`, byte for byte.
std::string cpp_string_literal(std::string_view s);
// A gnuplot single-quoted string with its quotes: a quote is doubled (gnuplot's only escape in
// single quotes); any other byte below 0x20, and 0x7f, as the text \xHH, since a raw newline
// would end the command. UTF-8 (bytes >= 0x80) is kept for gnuplot to draw.
std::string gnuplot_quoted(std::string_view s);
// A POSIX shell single-quoted word: ' as '\''. Everything else, newlines included, is literal.
std::string shell_quoted(std::string_view s);
// JSON text made safe inside an HTML <script> element: <, > and & as \u003c, \u003e, \u0026, and
// U+2028, U+2029 as \u2028, \u2029. JSON has those characters only inside strings, where the
// escapes mean the same characters, so the value is unchanged and the text has no `<` at all
// (no `</script>`, no `<!--`).
std::string json_for_script(std::string_view json_text);
// One CSV field (RFC 4180): quoted, with quotes doubled, when it has a comma, a quote, CR or LF;
// otherwise as it is.
std::string csv_field(std::string_view s);
// Text for LaTeX's text mode (inside \text{...}): \ { } $ & # ^ _ % ~ as their escapes, and every
// control byte as a space (a blank line would end the paragraph).
std::string latex_text(std::string_view s);

}  // namespace kanedyn::io
