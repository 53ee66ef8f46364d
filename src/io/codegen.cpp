#include "kanedyn/io/codegen.hpp"

#include "kanedyn/compile/tape_builder.hpp"
#include "kanedyn/error.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace kanedyn::io {

namespace {

using compile::Op;

// Exact: a hexadecimal literal keeps every bit of the tape's constant.
// Negative values (-0 too) in parentheses, so that an operator before them stays an operator.
std::string literal(double v) {
  if (std::isnan(v)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(v))
    return v > 0 ? "std::numeric_limits<double>::infinity()" : "(-std::numeric_limits<double>::infinity())";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return std::signbit(v) ? std::string("(") + buf + ")" : buf;
}

// One tape as `static void NAME(const double* in, double* out)`: one const local per instruction.
void emit_tape(std::ostream& os, const compile::Tape& tape, const std::string& name) {
  const auto prog = compile::TapeBuilder::program(tape);
  const auto inputs = static_cast<std::int32_t>(prog.num_inputs);
  auto slot = [&](std::int32_t s) -> std::string {
    if (s < inputs) return "in[" + std::to_string(s) + "]";
    if (s < prog.first_code_slot) return literal(prog.initial_slots[static_cast<std::size_t>(s)]);
    return "v" + std::to_string(s);
  };
  os << "  static void " << name << "(const double* in, double* out) {\n";
  os << "    (void)in, (void)out;  // a tape may read no input, or have no output\n";
  for (std::size_t k = 0; k < prog.code.size(); ++k) {
    const compile::Instruction& in = prog.code[k];
    const std::string dst = "v" + std::to_string(prog.first_code_slot + static_cast<std::int32_t>(k));
    const std::string a = slot(in.a), b = in.op == Op::powi ? std::to_string(in.b) : slot(in.b);
    auto unary = [&](const char* f) { os << "    const double " << dst << " = " << f << "(" << a << ");\n"; };
    auto binary = [&](const char* op) { os << "    const double " << dst << " = " << a << op << b << ";\n"; };
    switch (in.op) {
      case Op::add:
        binary(" + ");
        break;
      case Op::sub:
        binary(" - ");
        break;
      case Op::mul:
        binary(" * ");
        break;
      case Op::div:
        binary(" / ");
        break;
      case Op::neg:
        os << "    const double " << dst << " = -" << a << ";\n";
        break;
      case Op::square:
        os << "    const double " << dst << " = " << a << " * " << a << ";\n";
        break;
      case Op::cube:
        os << "    const double " << dst << " = " << a << " * " << a << " * " << a << ";\n";
        break;
      case Op::recip:
        os << "    const double " << dst << " = 1.0 / " << a << ";\n";
        break;
      case Op::powi:
        os << "    const double " << dst << " = kanedyn::codegen::powi(" << a << ", " << b << ");\n";
        break;
      case Op::pow:
        os << "    const double " << dst << " = std::pow(" << a << ", " << b << ");\n";
        break;
      case Op::sqrt:
        unary("std::sqrt");
        break;
      case Op::rsqrt:
        os << "    const double " << dst << " = 1.0 / std::sqrt(" << a << ");\n";
        break;
      case Op::sin:
        unary("std::sin");
        break;
      case Op::cos:
        unary("std::cos");
        break;
      case Op::tan:
        unary("std::tan");
        break;
      case Op::asin:
        unary("std::asin");
        break;
      case Op::acos:
        unary("std::acos");
        break;
      case Op::atan:
        unary("std::atan");
        break;
      case Op::atan2:
        os << "    const double " << dst << " = std::atan2(" << a << ", " << b << ");\n";
        break;
      case Op::sinh:
        unary("std::sinh");
        break;
      case Op::cosh:
        unary("std::cosh");
        break;
      case Op::tanh:
        unary("std::tanh");
        break;
      case Op::exp:
        unary("std::exp");
        break;
      case Op::log:
        unary("std::log");
        break;
      case Op::abs:
        unary("std::fabs");
        break;
      // The fused pair: the other value's slot is written here (the compiler pairs sin and cos of
      // one operand into one sincos call), and its own instruction, `computed`, emits nothing.
      case Op::sin_and_cos:
        unary("std::sin");
        os << "    const double " << b << " = std::cos(" << a << ");\n";
        break;
      case Op::cos_and_sin:
        unary("std::cos");
        os << "    const double " << b << " = std::sin(" << a << ");\n";
        break;
      case Op::computed:
        break;
    }
  }
  for (std::size_t i = 0; i < prog.outputs.size(); ++i)
    os << "    out[" << i << "] = " << slot(prog.outputs[i]) << ";\n";
  os << "  }\n";
}

template <class T, class F>
void emit_array(std::ostream& os, const char* type, const char* name, const std::vector<T>& items, F&& item) {
  os << "  static constexpr std::array<" << type << ", " << items.size() << "> " << name << "{{";
  for (std::size_t i = 0; i < items.size(); ++i) os << (i ? ", " : "") << item(items[i]);
  os << "}};\n";
}

// C++20's keywords and alternative tokens, and the namespaces the header itself uses.
bool is_reserved(const std::string& s) {
  static const char* const words[] = {
      "alignas",     "alignof",   "and",        "and_eq",    "asm",      "auto",         "bitand",
      "bitor",       "bool",      "break",      "case",      "catch",    "char",         "char8_t",
      "char16_t",    "char32_t",  "class",      "compl",     "concept",  "const",        "consteval",
      "constexpr",   "constinit", "const_cast", "continue",  "co_await", "co_return",    "co_yield",
      "decltype",    "default",   "delete",     "do",        "double",   "dynamic_cast", "else",
      "enum",        "explicit",  "export",     "extern",    "false",    "float",        "for",
      "friend",      "goto",      "if",         "inline",    "int",      "long",         "mutable",
      "namespace",   "new",       "noexcept",   "not",       "not_eq",   "nullptr",      "operator",
      "or",          "or_eq",     "private",    "protected", "public",   "register",     "reinterpret_cast",
      "requires",    "return",    "short",      "signed",    "sizeof",   "static",       "static_assert",
      "static_cast", "struct",    "switch",     "template",  "this",     "thread_local", "throw",
      "true",        "try",       "typedef",    "typeid",    "typename", "union",        "unsigned",
      "using",       "virtual",   "void",       "volatile",  "wchar_t",  "while",        "xor",
      "xor_eq",      "std",       "kanedyn",    "Eigen"};
  return std::find(std::begin(words), std::end(words), s) != std::end(words);
}

}  // namespace

std::string generate_impulse_header(const CompiledModel& model, const CodegenOptions& options) {
  if (!is_identifier(options.name))
    throw Error("--name '" + printable(options.name) +
                "': the namespace of the generated code must be a C++ identifier "
                "(letters, digits and _, not starting with a digit)");
  if (is_reserved(options.name))
    throw Error("--name '" + printable(options.name) +
                "': the namespace of the generated code cannot be a C++ keyword or std, kanedyn or Eigen; give "
                "another with --name");
  if (!model.has_impulse())
    throw Error(options.source +
                ": the model has no impulse: section; codegen writes the impulse solve, so add one "
                "(docs/model-format.md)");
  const impulse::Problem& p = model.impulse();
  if (p.method() != impulse::Method::nonminimal)
    throw Error(options.source +
                ": codegen writes the nonminimal impulse solve; remove `method: minimal` from the "
                "impulse: section (both methods give the same exit speeds)");
  const kane::System& s = model.system();
  const model::Description& d = s.description();
  auto str = [](auto v) { return std::to_string(v); };

  // Newton's coordinates, when the state names one per holonomic constraint.
  const std::vector<std::size_t> solved = model::solved_coordinate_indices(d);
  const bool can_assemble = solved.size() == s.num_holonomic();

  std::ostringstream os;
  // The file name and the model's free-text name go into a comment: printable() leaves no line
  // break (the rest of a hostile name would be C++) and no line-splicing backslash.
  os << "// Generated by `kanedyn codegen` from " << printable(options.source) << " (" << printable(d.name) << ").\n"
     << "// Do not edit: regenerate from the model. The algorithms are kanedyn/codegen/impulse.hpp; the\n"
     << "// tapes below are the model's compiled kinematics, impulse outputs and holonomic constraints.\n"
     << "#pragma once\n\n#include <kanedyn/codegen/impulse.hpp>\n\n#include <array>\n#include <cmath>\n#include <limits>\n\n"
     << "namespace " << options.name << " {\n\n"
     << "struct Model {\n"
     << "  static constexpr int nq = " << s.nq() << ", nu = " << s.nu()
     << ", num_parameters = " << s.default_parameters().size() << ";\n"
     << "  static constexpr int num_inputs = " << s.num_tape_inputs() << ";  // [q | t | parameters]\n"
     << "  static constexpr int num_kinematic = " << s.kinematic_size()
     << ", num_problem_outputs = " << p.tape().num_outputs() << ";\n"
     << "  static constexpr int num_constraints = " << s.num_constraints() << ", C_offset = " << s.C_offset()
     << ", c_offset = " << s.c_offset() << ";\n"
     << "  static constexpr int num_dependent = " << p.after().dependent.size()
     << ", num_impacts = " << p.impacts().size() << ", num_holonomic = " << s.num_holonomic() << ";\n";
  emit_array(os, "int", "dependent", p.after().dependent, str);
  emit_array(os, "int", "independent", p.after().independent, str);
  emit_array(os, "kanedyn::codegen::Point", "points", s.points(), [&](const kane::PointLayout& pl) {
    return "{" + str(pl.J) + ", " + str(pl.v_t) + ", " + str(pl.first_speed) + ", " + str(pl.last_speed) + "}";
  });
  emit_array(os, "kanedyn::codegen::Particle", "particles", s.particles(),
             [&](const kane::ParticleLayout& pa) { return "{" + str(pa.point) + ", " + str(pa.mass) + "}"; });
  emit_array(os, "kanedyn::codegen::Body", "bodies", s.bodies(), [&](const kane::BodyLayout& b) {
    return "{" + str(b.point) + ", " + str(b.Wb) + ", " + str(b.R_NB) + ", " + str(b.mass) + ", " + str(b.inertia) +
           ", " + str(b.first_speed) + ", " + str(b.last_speed) + "}";
  });
  emit_array(os, "kanedyn::codegen::Impact", "impacts", p.impacts(), [&](const impulse::ImpactPair& im) {
    return "{" + str(im.point_a) + ", " + str(im.point_b) + ", " + str(im.normal) + ", " + str(im.law.restitution) +
           "}";
  });
  emit_array(os, "kanedyn::codegen::Applied", "applied", p.applied(), [&](const impulse::Applied& a) {
    return std::string("{") + (a.angular ? "true" : "false") + ", " + str(a.index) + ", " + str(a.value) + "}";
  });
  emit_array(os, "kanedyn::codegen::Activated", "activated", p.activated(), [&](const impulse::ActivatedRow& a) {
    return "{" + str(a.C) + ", " + str(a.stride) + ", " + str(a.c) + ", " + (a.f ? str(*a.f) : std::string("-1")) + "}";
  });
  emit_array(os, "int", "solved", can_assemble ? solved : std::vector<std::size_t>{}, str);
  os << "\n";
  emit_tape(os, s.kinematic_tape(), "kinematics");
  emit_tape(os, p.tape(), "problem");
  emit_tape(os, s.holonomic_tape(), "holonomic");
  os << "};\n\n";

  auto names = [&](const char* name, const std::vector<std::string>& v) {
    os << "inline constexpr std::array<const char*, " << v.size() << "> " << name << "{{";
    for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << cpp_string_literal(v[i]);
    os << "}};\n";
  };
  names("coordinate_names", d.coordinate_names);
  names("speed_names", d.speed_names);
  names("parameter_names", d.parameter_names);
  std::vector<std::string> impact_names;
  for (const auto& im : p.impacts()) impact_names.push_back(im.name);
  names("impact_names", impact_names);
  os << "inline constexpr std::array<double, " << s.default_parameters().size() << "> default_parameters{{";
  for (std::size_t i = 0; i < s.default_parameters().size(); ++i)
    os << (i ? ", " : "") << literal(s.default_parameters()[i]);
  os << "}};  // the model file's values\n\n";

  os << "// u(t2) and the impact impulses (impact_names order) from the entry state q, u (speed_names\n"
     << "// order, consistent with the constraints) at time t.\n"
     << "inline kanedyn::codegen::Status solve_impulse(const double* q, const double* u, double t, const double* parameters,\n"
     << "                                              double* u_after, double* impulses) {\n"
     << "  return kanedyn::codegen::solve_impulse<Model>(q, u, t, parameters, u_after, impulses);\n}\n";
  if (can_assemble)
    os << "\n// Newton for the coordinates of the state's `solve:` list, from the guesses in q.\n"
       << "inline kanedyn::codegen::Status assemble(double* q, double t, const double* parameters) {\n"
       << "  return kanedyn::codegen::assemble<Model>(q, t, parameters);\n}\n";
  os << "\n}  // namespace " << options.name << "\n";
  return os.str();
}

}  // namespace kanedyn::io
