// A small Pratt parser producing GiNaC expressions. Written here rather than using GiNaC::parser
// because the model language needs `q1'` for rates, must not read `I` as the imaginary unit, and
// must report errors by column with the nearest known name.
#include "kanedyn/symbolic/parse.hpp"

#include "kanedyn/suggest.hpp"
#include "kanedyn/symbolic/dag.hpp"
#include "kanedyn/symbolic/number_text.hpp"
#include "kanedyn/symbolic/real.hpp"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace kanedyn::symbolic {
namespace {

// Powers nested deeper than this are refused (check_power_nesting; docs/reliability.md).
constexpr int kMaxPowerNesting = 10;

class Parser {
 public:
  Parser(const std::string& text, const ParseContext& ctx) : s_(text), ctx_(ctx) {}

  GiNaC::ex run() {
    if (s_.size() > kMaxExpressionLength)
      fail(0, "expression of " + std::to_string(s_.size()) + " characters exceeds the limit of " +
                  std::to_string(kMaxExpressionLength) + " (use definitions: to name its parts)");
    skip();
    if (pos_ >= s_.size()) fail(0, "empty expression; expected a number, a name or '('");
    GiNaC::ex e = expression(0);
    skip();
    if (pos_ < s_.size()) fail(pos_, std::string("unexpected '") + s_[pos_] + "' after a complete expression");
    // GiNaC writes abs(x)^2, and abs(x)*abs(x), as x conjugate(x): real here, and conjugate has no
    // compiled form.
    return evaluate(0, "the expression", [&] { return without_conjugates(e); });
  }

 private:
  const std::string& s_;
  const ParseContext& ctx_;
  std::size_t pos_ = 0;
  std::size_t depth_ = 0;  // current recursion depth of expression(): bounded by kMaxNestingDepth

  // Recursion guard: parentheses, unary signs, calls and '^' chains each nest one level.
  struct Nest {
    Parser& p;
    explicit Nest(Parser& parser, std::size_t at) : p(parser) {
      if (++p.depth_ > kMaxNestingDepth)
        p.fail(at, "expression nested deeper than " + std::to_string(kMaxNestingDepth) +
                       " levels (parentheses, signs, calls or '^'); use definitions: to name its parts");
    }
    ~Nest() { --p.depth_; }
    Nest(const Nest&) = delete;
    Nest& operator=(const Nest&) = delete;
  };

  // GiNaC evaluates constant subexpressions eagerly: a division by zero or a floating-point
  // overflow inside it becomes an error at the operator, not an "internal error" later.
  // f(), with GiNaC's and CLN's exceptions located at `at`. A complex number is refused where it
  // appears: every quantity of a model is real, and a complex exponent escapes the range test of
  // constant powers, so that CLN would be asked for an unbounded number (docs/reliability.md).
  template <class F>
  GiNaC::ex evaluate(std::size_t at, const char* what, F&& f) const {
    GiNaC::ex result;
    try {
      result = f();
    } catch (const std::exception& e) {
      fail(at, std::string("cannot evaluate ") + what + ": " + e.what());
    }
    if (GiNaC::is_a<GiNaC::numeric>(result) && !GiNaC::ex_to<GiNaC::numeric>(result).is_real()) {
      std::ostringstream value;
      value << result;
      fail(at, std::string("the value of ") + what + " is not real (" + value.str() +
                   "): model quantities are real; check the sign under a square root or logarithm");
    }
    return result;
  }

  // An integer while it fits one (llround beyond the long range is unspecified), else 3 digits.
  static std::string exponent_text(double log2_magnitude) {
    if (std::fabs(log2_magnitude) < 1e15) return std::to_string(std::llround(log2_magnitude));
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", log2_magnitude);
    return buf;
  }

  // An exact constant power is evaluated exactly by GiNaC: 2^2^2^2^2^2^2 would take minutes and
  // gigabytes. Refuse any constant power beyond the double range, where it could not be used anyway.
  // GiNaC throws for 0^0 and 0^-1 from inside the power it is building, and leaks it: refuse them first.
  // 0^x with x not a number is 0 where x > 0 and undefined elsewhere, and its derivative builds
  // 0^(x-1) and log(0), which GiNaC cannot: refuse it too.
  // (-c)^x likewise: its derivative has log(-c), complex ("internal check failed" in the compiler).
  // GiNaC also raises a product's numeric factor to a numeric power exactly, (c*x)^n = c^n * x^n
  // (atan(1) is pi/4, so atan(1)^3e71 is such a c^n, beyond what CLN can hold): the same range
  // test on c^n.
  void check_constant_power(std::size_t at, const GiNaC::ex& base, const GiNaC::ex& exponent) const {
    if (base.is_zero() && !GiNaC::is_a<GiNaC::numeric>(exponent))
      fail(at, "0 to a power that is not a number: 0^x is 0 where x > 0 and undefined elsewhere; write 0");
    if (base.info(GiNaC::info_flags::negative) && !exponent.info(GiNaC::info_flags::integer))
      fail(at, GiNaC::is_a<GiNaC::numeric>(exponent)
                   ? "a negative number to a power that is not an integer is not real; write the exponent as an "
                     "integer (2, not 2.0), or the sign apart (-(8^(1/3)) for a cube root)"
                   : "a negative number to a power that is not a number: (-c)^x is not real unless x is an "
                     "integer, and its derivative has log(-c); write c^x and the sign apart");
    if (GiNaC::is_a<GiNaC::mul>(base) && GiNaC::is_a<GiNaC::numeric>(exponent))
      for (std::size_t i = 0; i < base.nops(); ++i)
        if (GiNaC::is_a<GiNaC::numeric>(base.op(i)))  // the range of |c|^n; the sign is the product's
          check_constant_power(at, GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(base.op(i))), exponent);
    if (!GiNaC::is_a<GiNaC::numeric>(base) || !GiNaC::is_a<GiNaC::numeric>(exponent)) return;
    const auto& b = GiNaC::ex_to<GiNaC::numeric>(base);
    const auto& x = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (b.is_zero() && !(x.is_real() && x.is_positive()))
      fail(at, x.is_zero() ? "0^0 is undefined" : "division by zero (0 to a power that is not positive)");
    if (!b.is_real() || !x.is_real() || b.is_zero()) return;
    const double log2_magnitude = x.to_double() * std::log2(std::fabs(b.to_double()));
    if (std::fabs(log2_magnitude) > DBL_MAX_EXP)
      fail(at, "constant power is outside the double range (about 2^" + exponent_text(log2_magnitude) + ")");
  }

  // GiNaC's sign tests recurse into both the base and the exponent of a power, so they take time
  // exponential in the depth of nested powers (abs(3^3^...^3^q1) with 22 threes does not end). No
  // mechanism needs more than a few levels; refuse more than
  // kMaxPowerNesting where a power is made ('^', sqrt). The depth is counted over the expression's
  // tree without recursion, each shared subtree (a definition used twice) once.
  static int power_nesting(const GiNaC::ex& root) {
    return fold_dag<int>(root, [](const GiNaC::ex& e, const GiNaC::exhashmap<int>& done) {
      int depth = 0;
      for (std::size_t i = 0; i < e.nops(); ++i) depth = std::max(depth, done.at(e.op(i)));
      return depth + (GiNaC::is_a<GiNaC::power>(e) ? 1 : 0);
    });
  }
  void check_power_nesting(std::size_t at, const GiNaC::ex& e) const {
    if (power_nesting(e) > kMaxPowerNesting)
      fail(at, "powers nested more than " + std::to_string(kMaxPowerNesting) +
                   " deep (as in a^b^c^..., counting sqrt): GiNaC's sign tests on them take time exponential in "
                   "the depth; write the expression with fewer nested powers");
  }

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    Location where = ctx_.where;
    if (where.line > 0) where.column = (where.column > 0 ? where.column : 1) + static_cast<int>(at);
    // Quote at most 80 characters around the error: a hostile expression can be 10^5 long.
    constexpr std::size_t kQuote = 80;
    const std::size_t from = at > kQuote / 2 ? at - kQuote / 2 : 0;
    const std::string quoted =
        (from > 0 ? "..." : "") + s_.substr(from, kQuote) + (from + kQuote < s_.size() ? "..." : "");
    throw Error(where, message + " in \"" + quoted + "\"");
  }

  void skip() {
    while (pos_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[pos_]))) ++pos_;
  }

  static int precedence(char op) {
    switch (op) {
      case '+':
      case '-':
        return 1;
      case '*':
      case '/':
        return 2;
      case '^':
        return 4;
      default:
        return -1;
    }
  }

  GiNaC::ex expression(int min_prec) {
    Nest nest(*this, pos_);
    GiNaC::ex lhs = unary();
    for (;;) {
      skip();
      if (pos_ >= s_.size()) return lhs;
      char op = s_[pos_];
      int prec = precedence(op);
      if (prec < 0 || prec < min_prec) return lhs;
      const std::size_t at = pos_++;
      // '^' is right-associative; the others left-associative.
      GiNaC::ex rhs = expression(op == '^' ? prec : prec + 1);
      if (op == '/' && rhs.is_zero()) fail(at, "division by zero");
      if (op == '^') check_constant_power(at, lhs, rhs);
      lhs = evaluate(at, "this operation", [&]() -> GiNaC::ex {
        switch (op) {
          case '+':
            return lhs + rhs;
          case '-':
            return lhs - rhs;
          case '*':
            return lhs * rhs;
          case '/':
            return lhs / rhs;
          default:
            return GiNaC::pow(lhs, rhs);
        }
      });
      if (op == '^') check_power_nesting(at, lhs);
    }
  }

  GiNaC::ex unary() {
    skip();
    if (pos_ < s_.size() && (s_[pos_] == '-' || s_[pos_] == '+')) {
      char sign = s_[pos_++];
      GiNaC::ex operand = expression(3);  // binds looser than '^': -x^2 = -(x^2)
      return sign == '-' ? -operand : operand;
    }
    return primary();
  }

  GiNaC::ex primary() {
    skip();
    if (pos_ >= s_.size()) fail(pos_, "expression ends early; expected a number, a name or '('");
    char c = s_[pos_];
    if (c == '(') {
      std::size_t open = pos_++;
      GiNaC::ex e = expression(0);
      skip();
      if (pos_ >= s_.size() || s_[pos_] != ')') fail(open, "unbalanced '(': expected ')'");
      ++pos_;
      return e;
    }
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail(pos_, std::string("unexpected '") + c + "'; expected a number, a name or '('");
  }

  GiNaC::ex number() {
    std::size_t start = pos_;
    const char* begin = s_.c_str() + pos_;
    char* end = nullptr;
    double value = symbolic::strtod_c(begin, &end);
    if (end == begin) fail(start, "malformed number");
    if (!std::isfinite(value)) fail(start, "number is beyond the double range (about 1.8e308)");
    // Subnormal or underflowing literals (1e-320, 1e-400): GiNaC's floats cannot hold them.
    const std::string literal(begin, static_cast<std::size_t>(end - begin));
    const bool nonzero_mantissa =
        literal.substr(0, literal.find_first_of("eE")).find_first_of("123456789") != std::string::npos;
    if (nonzero_mantissa && std::fabs(value) < DBL_MIN)
      fail(start, "number is below the smallest normal double (2.2e-308); write 0 if zero is meant");
    const std::string& digits = literal;
    pos_ += literal.size();
    // Integers stay exact (so x^2 differentiates to 2*x, not 2.0*x); decimals are doubles.
    bool exact_integer = digits.find_first_not_of("0123456789") == std::string::npos && digits.size() < 16;
    if (exact_integer) return GiNaC::numeric(digits.c_str());
    return GiNaC::numeric(value);
  }

  GiNaC::ex name() {
    std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '_')) ++pos_;
    std::string id = s_.substr(start, pos_ - start);
    bool is_rate = pos_ < s_.size() && s_[pos_] == '\'';
    if (is_rate) ++pos_;
    skip();
    if (!is_rate && pos_ < s_.size() && s_[pos_] == '(') return call(id, start);
    if (!is_rate && is_function_name(id)) fail(start, "function '" + id + "' needs arguments in parentheses");
    std::string key = is_rate ? id + "'" : id;
    const Entry* entry = ctx_.symbols->find(key);
    if (!entry) {
      if (is_rate && ctx_.symbols->find(id))
        fail(start, "'" + key + "': only coordinates have rates, and '" + id + "' is a " +
                        kind_name(ctx_.symbols->find(id)->kind));
      std::string near = ctx_.symbols->nearest(key);
      fail(start, "unknown name '" + key + "'" + (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
    }
    if (!(ctx_.allowed & mask(entry->kind)))
      fail(start, (ctx_.what.empty() ? std::string("this expression") : ctx_.what) + " may not use " +
                      kind_name(entry->kind) + " '" + key + "'");
    return entry->value;
  }

  GiNaC::ex call(const std::string& fn, std::size_t start) {
    if (!is_function_name(fn)) {
      fail(start, "unknown function '" + fn + "'" +
                      did_you_mean(fn, {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                        "exp", "log", "sqrt", "abs"}));
    }
    ++pos_;  // '('
    std::vector<GiNaC::ex> args;
    skip();
    if (pos_ < s_.size() && s_[pos_] == ')') fail(pos_, "function '" + fn + "' called without arguments");
    for (;;) {
      args.push_back(expression(0));
      skip();
      if (pos_ < s_.size() && s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < s_.size() && s_[pos_] == ')') {
        ++pos_;
        break;
      }
      fail(start, "unbalanced '(' in call of '" + fn + "': expected ',' or ')'");
    }
    std::size_t want = fn == "atan2" ? 2 : 1;
    if (args.size() != want)
      fail(start, "function '" + fn + "' takes " + std::to_string(want) + " argument" + (want > 1 ? "s" : "") +
                      ", got " + std::to_string(args.size()));
    // abs asks for the sign of its argument at once: the nesting is checked before it is made.
    if (fn == "abs" || fn == "sqrt") check_power_nesting(start, fn == "abs" ? args[0] : GiNaC::sqrt(args[0]));
    check_domain(start, fn, args[0]);
    return evaluate(start, ("'" + fn + "'").c_str(), [&] { return apply(fn, args); });
  }

  // The real functions' domains for a number: GiNaC would give log(-1) = I*pi and asin(2) a
  // complex value, which no later stage can use.
  void check_domain(std::size_t at, const std::string& fn, const GiNaC::ex& x) const {
    if (!GiNaC::is_a<GiNaC::numeric>(x) || !GiNaC::ex_to<GiNaC::numeric>(x).is_real()) return;
    const double v = GiNaC::ex_to<GiNaC::numeric>(x).to_double();
    if ((fn == "sqrt" && v < 0) || (fn == "log" && v <= 0) || ((fn == "asin" || fn == "acos") && std::fabs(v) > 1))
      fail(at, "'" + fn + "' of " + std::to_string(v) + " is not real (" +
                   (fn == "sqrt"  ? "sqrt needs x >= 0"
                    : fn == "log" ? "log needs x > 0"
                                  : fn + " needs |x| <= 1") +
                   ")");
  }

  static GiNaC::ex apply(const std::string& fn, const std::vector<GiNaC::ex>& args) {
    const GiNaC::ex& x = args[0];
    if (fn == "sin") return GiNaC::sin(x);
    if (fn == "cos") return GiNaC::cos(x);
    if (fn == "tan") return GiNaC::tan(x);
    if (fn == "asin") return GiNaC::asin(x);
    if (fn == "acos") return GiNaC::acos(x);
    if (fn == "atan") return GiNaC::atan(x);
    if (fn == "atan2") return GiNaC::atan2(args[0], args[1]);
    if (fn == "sinh") return GiNaC::sinh(x);
    if (fn == "cosh") return GiNaC::cosh(x);
    if (fn == "tanh") return GiNaC::tanh(x);
    if (fn == "exp") return GiNaC::exp(x);
    if (fn == "log") return GiNaC::log(x);
    if (fn == "sqrt") return GiNaC::sqrt(x);
    return real_abs(x);
  }

  // |x| for a real x. GiNaC's abs, made for complex symbols, writes |b^e| = |b|^real_part(e) when
  // b > 0 or e is real, and |exp(a)| = exp(real_part(a)); a real part expands (a + i b)^n for
  // every integer power inside, in time growing as n^2.5 (docs/reliability.md). With real symbols
  // those real parts are the expressions themselves. (A power of a base not known positive to an exponent
  // not known real stays abs(b^e), as in GiNaC: b^e may be undefined, and |b|^e would hide that.)
  static GiNaC::ex real_abs(const GiNaC::ex& x) {
    if (GiNaC::is_exactly_a<GiNaC::power>(x) &&
        (x.op(0).info(GiNaC::info_flags::positive) || x.op(1).info(GiNaC::info_flags::real)))
      return GiNaC::pow(real_abs(x.op(0)), x.op(1));
    if (GiNaC::is_the_function<GiNaC::exp_SERIAL>(x)) return x;
    return GiNaC::abs(x);
  }
};

}  // namespace

GiNaC::ex parse(const std::string& text, const ParseContext& context) {
  KANEDYN_THROW_UNLESS(context.symbols != nullptr, "parse needs a symbol table");
  return Parser(text, context).run();
}

}  // namespace kanedyn::symbolic
