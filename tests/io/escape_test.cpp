// The escapes of io/escape.hpp, one per sink, against strings worked out by hand, and the name
// rules the readers apply (issue 30: a hostile model file must never run code).
#include "kanedyn/io/escape.hpp"

#include <gtest/gtest.h>

#include <string>

namespace kanedyn::io {
namespace {

using namespace std::string_literals;

TEST(Names, IdentifiersAreAsciiLettersDigitsAndUnderscore) {
  for (const char* ok : {"q1", "_", "_u2", "L", "theta_dot", "Z9"}) EXPECT_TRUE(is_identifier(ok)) << ok;
  for (const char* bad :
       {"", "1q", "q.1", "q-1", "q 1", "q'", "\xce\xb8", "q\xf0\x9f\x98\x80", "a\nb", "q\xe2\x80\xae"})
    EXPECT_FALSE(is_identifier(bad)) << bad;
}

TEST(Names, LabelsAddDotColonPlusAndMinus) {
  for (const char* ok : {"R", "vfpi-aw", "lock.1", "a:b", "1st", "x+y", "_"}) EXPECT_TRUE(is_label(ok)) << ok;
  for (const char* bad : {"", "-x", ".x", "a b", "a,b", "a\"b", "R*/", "a\nb", "\xce\xb8", "a/b", "<b>"})
    EXPECT_FALSE(is_label(bad)) << bad;
}

TEST(Names, Utf8IsCheckedStrictly) {
  EXPECT_TRUE(is_utf8("plain"));
  EXPECT_TRUE(is_utf8("\xce\xb8\xe2\x82\x81 \xf0\x9f\x98\x80"));  // θ₁ 😀
  EXPECT_FALSE(is_utf8("\xff"));
  EXPECT_FALSE(is_utf8("\xce"));              // cut short
  EXPECT_FALSE(is_utf8("\xc0\xaf"));          // overlong '/'
  EXPECT_FALSE(is_utf8("\xe0\x80\xaf"));      // overlong, three bytes
  EXPECT_FALSE(is_utf8("\xed\xa0\x80"));      // a UTF-16 surrogate
  EXPECT_FALSE(is_utf8("\xf4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(is_utf8("\xce\x41"));          // no continuation byte
}

TEST(Escape, PrintableHasNoLineBreakNoCommentEndAndNoTrailingBackslash) {
  EXPECT_EQ(printable("Four-bar (Bajodah & Chen)"), "Four-bar (Bajodah & Chen)");
  EXPECT_EQ(printable("a\nb\r\tc"), "a\\x0ab\\x0d\\x09c");
  EXPECT_EQ(printable("R*/ x"), "R*\\x2f x");
  EXPECT_EQ(printable("dir\\"), "dir\\x5c");
  EXPECT_EQ(printable("\xce\xb8"), "\\xce\\xb8");
  EXPECT_EQ(printable("\x7f"s + '\0'), "\\x7f\\x00");
}

TEST(Escape, TerminalTextKeepsLinesAndUtf8ButNoEscapeSequence) {
  EXPECT_EQ(terminal_text("unknown point 'P\x1b[2J'\nnext"), "unknown point 'P\\x1b[2J'\nnext");
  EXPECT_EQ(terminal_text("\xce\xb8\r\t\x7f"), "\xce\xb8\\x0d\\x09\\x7f");
}

TEST(Escape, CppStringLiteral) {
  EXPECT_EQ(cpp_string_literal("R"), "\"R\"");
  EXPECT_EQ(cpp_string_literal("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(cpp_string_literal("R*/\n#error x\n/*"), "\"R*/\\n#error x\\n/*\"");
  EXPECT_EQ(cpp_string_literal("\r\t"), "\"\\r\\t\"");
  // Octal, always three digits: a following digit stays a digit ("\0011" would be \001 then 1).
  EXPECT_EQ(cpp_string_literal("\x01"
                               "1"),
            "\"\\0011\"");
  EXPECT_EQ(cpp_string_literal("\xce\xb8"), "\"\\316\\270\"");
  EXPECT_EQ(cpp_string_literal(""), "\"\"");
}

TEST(Escape, GnuplotQuotedHasNoRawControlCharacter) {
  EXPECT_EQ(gnuplot_quoted("it's"), "'it''s'");
  EXPECT_EQ(gnuplot_quoted("pendulum\nsystem \"echo x\"\n#"), "'pendulum\\x0asystem \"echo x\"\\x0a#'");
  EXPECT_EQ(gnuplot_quoted("a\rb\x1b"), "'a\\x0db\\x1b'");
  EXPECT_EQ(gnuplot_quoted("\xce\xb8 [rad]"), "'\xce\xb8 [rad]'");  // UTF-8 kept for gnuplot to draw
}

TEST(Escape, ShellQuoted) {
  EXPECT_EQ(shell_quoted("plain"), "'plain'");
  EXPECT_EQ(shell_quoted("a'b"), "'a'\\''b'");
  EXPECT_EQ(shell_quoted("$(rm -rf x)\n`y`"), "'$(rm -rf x)\n`y`'");
}

TEST(Escape, JsonForScriptHasNoAngleBracket) {
  EXPECT_EQ(json_for_script(R"({"name":"</script><!--&"})"), R"({"name":"\u003c/script\u003e\u003c!--\u0026"})");
  EXPECT_EQ(json_for_script("\"a\xe2\x80\xa8"
                            "b\xe2\x80\xa9\""),
            "\"a\\u2028b\\u2029\"");
  EXPECT_EQ(json_for_script("[1,2.5,null]"), "[1,2.5,null]");
}

TEST(Escape, CsvFieldQuotesPerRfc4180) {
  EXPECT_EQ(csv_field("q1"), "q1");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_field("d(R)/d(q1)"), "d(R)/d(q1)");
}

TEST(Escape, LatexText) {
  EXPECT_EQ(latex_text("loop_1"), "loop\\_1");
  EXPECT_EQ(latex_text("\\write18{rm}"), "\\textbackslash{}write18\\{rm\\}");
  EXPECT_EQ(latex_text("$&#%^~"), "\\$\\&\\#\\%\\textasciicircum{}\\textasciitilde{}");
  EXPECT_EQ(latex_text("a\n\nb"), "a  b");
  EXPECT_EQ(latex_text("holonomic[1]"), "holonomic[1]");
}

TEST(Escape, HasControl) {
  EXPECT_FALSE(has_control("/tmp/out.svg"));
  EXPECT_FALSE(has_control("\xce\xb8.svg"));
  EXPECT_TRUE(has_control("a\nb.svg"));
  EXPECT_TRUE(has_control("\x7f"));
}

}  // namespace
}  // namespace kanedyn::io
