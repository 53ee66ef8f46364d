// A small Pratt parser producing GiNaC expressions. Written here rather than using GiNaC::parser
// because the model language needs `q1'` for rates, must not read `I` as the imaginary unit, and
// must report errors by column with the nearest known name.
#include "kanedyn/symbolic/parse.hpp"

#include <cctype>
#include <cstdlib>

namespace kanedyn::symbolic {
namespace {

class Parser {
 public:
  Parser(const std::string& text, const ParseContext& ctx) : s_(text), ctx_(ctx) {}

  GiNaC::ex run() {
    skip();
    if (pos_ >= s_.size()) fail(0, "empty expression; expected a number, a name or '('");
    GiNaC::ex e = expression(0);
    skip();
    if (pos_ < s_.size()) fail(pos_, std::string("unexpected '") + s_[pos_] + "' after a complete expression");
    return e;
  }

 private:
  const std::string& s_;
  const ParseContext& ctx_;
  std::size_t pos_ = 0;

  [[noreturn]] void fail(std::size_t at, const std::string& message) const {
    Location where = ctx_.where;
    if (where.line > 0) where.column = (where.column > 0 ? where.column : 1) + static_cast<int>(at);
    throw Error(where, message + " in \"" + s_ + "\"");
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
    GiNaC::ex lhs = unary();
    for (;;) {
      skip();
      if (pos_ >= s_.size()) return lhs;
      char op = s_[pos_];
      int prec = precedence(op);
      if (prec < 0 || prec < min_prec) return lhs;
      ++pos_;
      // '^' is right-associative; the others left-associative.
      GiNaC::ex rhs = expression(op == '^' ? prec : prec + 1);
      switch (op) {
        case '+':
          lhs = lhs + rhs;
          break;
        case '-':
          lhs = lhs - rhs;
          break;
        case '*':
          lhs = lhs * rhs;
          break;
        case '/':
          lhs = lhs / rhs;
          break;
        case '^':
          lhs = GiNaC::pow(lhs, rhs);
          break;
      }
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
    double value = std::strtod(begin, &end);
    if (end == begin) fail(start, "malformed number");
    std::string digits(begin, static_cast<std::size_t>(end - begin));
    pos_ += static_cast<std::size_t>(end - begin);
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
      std::string near = nearest_of(fn, {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                         "exp", "log", "sqrt", "abs"});
      fail(start, "unknown function '" + fn + "'" + (near.empty() ? std::string() : "; did you mean '" + near + "'?"));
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
    return GiNaC::abs(x);
  }
};

}  // namespace

GiNaC::ex parse(const std::string& text, const ParseContext& context) {
  KANEDYN_THROW_UNLESS(context.symbols != nullptr, "parse needs a symbol table");
  return Parser(text, context).run();
}

}  // namespace kanedyn::symbolic
