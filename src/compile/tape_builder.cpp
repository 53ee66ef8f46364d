#include "kanedyn/compile/tape_builder.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace kanedyn::compile {

namespace {
// splitmix64's finalizer: every input bit reaches every output bit.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
std::uint64_t combine(std::uint64_t h, std::uint64_t v) { return mix(h ^ mix(v)); }

// One tag per kind of node, so that (say) sin(x) and cos(x), or x + y and x * y, differ.
enum class Kind : std::uint64_t { input = 1, number, add, mul, power, function };
}  // namespace

TapeBuilder::TapeBuilder(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph)
    : graph_(graph), num_inputs_(inputs.size()) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    auto [it, inserted] = memo_.emplace(inputs[i], static_cast<std::int32_t>(i));
    KANEDYN_THROW_UNLESS(inserted, "input symbol listed twice: ", inputs[i]);
    keys_.emplace(inputs[i], combine(std::uint64_t(Kind::input), i));
  }
}

Tape TapeBuilder::from(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph, const Outputs& outputs) {
  TapeBuilder b(std::move(inputs), graph);
  for (const auto& e : outputs.values) b.add_output(e);
  return std::move(b).build();
}

std::size_t TapeBuilder::add_output(const GiNaC::ex& e) {
  output_slots_.push_back(compile(e));
  return output_slots_.size() - 1;
}

std::int32_t TapeBuilder::constant(double value) {
  constants_.push_back(value);
  return kConstantTag | static_cast<std::int32_t>(constants_.size() - 1);
}

std::int32_t TapeBuilder::emit(Op op, std::int32_t a, std::int32_t b) {
  code_.push_back(Instruction{op, a, b});
  return static_cast<std::int32_t>(num_inputs_ + code_.size() - 1);
}

std::int32_t TapeBuilder::power(std::int32_t base, const GiNaC::ex& exponent) {
  if (GiNaC::is_a<GiNaC::numeric>(exponent)) {
    const auto& n = GiNaC::ex_to<GiNaC::numeric>(exponent);
    // Integers beyond the int range (R^555555555551) go to the generic pow below: to_int would
    // throw CLN's own exception, which is no kanedyn::Error (docs/reliability.md).
    if (n.is_integer() && GiNaC::abs(n) <= GiNaC::numeric(1 << 30)) {
      const int k = n.to_int();
      if (k == 1) return base;
      if (k == 2) return emit(Op::square, base);
      if (k == 3) return emit(Op::cube, base);
      if (k == -1) return emit(Op::recip, base);
      if (k == -2) return emit(Op::recip, emit(Op::square, base));
      return emit(Op::powi, base, k);
    }
    if (n == GiNaC::numeric(1, 2)) return emit(Op::sqrt, base);
    if (n == GiNaC::numeric(-1, 2)) return emit(Op::rsqrt, base);
    if (n == GiNaC::numeric(3, 2)) return emit(Op::mul, base, emit(Op::sqrt, base));
  }
  return emit(Op::pow, base, compile(exponent));
}

std::uint64_t TapeBuilder::key(const GiNaC::ex& e) {
  if (auto it = keys_.find(e); it != keys_.end()) return it->second;
  std::uint64_t k;
  if (GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e)) {
    // What the tape holds of a number is its double (compile() checks that it is real).
    const GiNaC::ex v = GiNaC::is_a<GiNaC::numeric>(e) ? e : e.evalf();
    const double x = GiNaC::ex_to<GiNaC::numeric>(v).real().to_double();
    k = combine(std::uint64_t(Kind::number), std::bit_cast<std::uint64_t>(x));
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const symbolic::Graph::Definition* d = graph_ ? graph_->find(e) : nullptr;
    KANEDYN_THROW_UNLESS(d != nullptr, "symbol '", e, "' is neither an input nor an intermediate");
    k = key(d->value);  // the tape inlines it; its name (numbered in creation order) plays no part
  } else {
    Kind kind = Kind::function;
    if (GiNaC::is_a<GiNaC::add>(e)) kind = Kind::add;
    else if (GiNaC::is_a<GiNaC::mul>(e)) kind = Kind::mul;
    else if (GiNaC::is_a<GiNaC::power>(e)) kind = Kind::power;
    KANEDYN_THROW_UNLESS(kind != Kind::function || GiNaC::is_a<GiNaC::function>(e), "no compiled form for expression ",
                         e);
    k = std::uint64_t(kind);
    // Function serials are given out in the order of registration at start-up, the same every run.
    if (kind == Kind::function) k = combine(k, GiNaC::ex_to<GiNaC::function>(e).get_serial());
    std::vector<std::uint64_t> operands;
    for (std::size_t i = 0; i < e.nops(); ++i) operands.push_back(key(e.op(i)));
    if (kind == Kind::add || kind == Kind::mul) std::sort(operands.begin(), operands.end());
    for (std::uint64_t o : operands) k = combine(k, o);
  }
  keys_.emplace(e, k);
  return k;
}

std::vector<GiNaC::ex> TapeBuilder::ordered_operands(const GiNaC::ex& e) {
  std::vector<std::pair<std::uint64_t, GiNaC::ex>> keyed;
  keyed.reserve(e.nops());
  for (std::size_t i = 0; i < e.nops(); ++i) keyed.emplace_back(key(e.op(i)), e.op(i));
  // Two distinct operands of one sum (or product) share a key only by a 64-bit collision.
  std::stable_sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    const bool a_number = GiNaC::is_a<GiNaC::numeric>(a.second), b_number = GiNaC::is_a<GiNaC::numeric>(b.second);
    return a_number != b_number ? b_number : a.first < b.first;
  });
  std::vector<GiNaC::ex> out;
  out.reserve(keyed.size());
  for (auto& [k, o] : keyed) out.push_back(std::move(o));
  return out;
}

std::int32_t TapeBuilder::compile(const GiNaC::ex& e) {
  if (auto it = memo_.find(e); it != memo_.end()) return it->second;
  std::int32_t slot;
  if (GiNaC::is_a<GiNaC::numeric>(e)) {
    const auto& n = GiNaC::ex_to<GiNaC::numeric>(e);
    KANEDYN_THROW_UNLESS(n.is_real(), "complex constant in a derived expression: ", e);
    slot = constant(n.to_double());
  } else if (GiNaC::is_a<GiNaC::constant>(e)) {
    slot = constant(GiNaC::ex_to<GiNaC::numeric>(e.evalf()).to_double());
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    const symbolic::Graph::Definition* d = graph_ ? graph_->find(e) : nullptr;
    KANEDYN_THROW_UNLESS(d != nullptr, "symbol '", e, "' is neither an input nor an intermediate");
    slot = compile(d->value);
  } else if (GiNaC::is_a<GiNaC::add>(e)) {
    // Terms with a negative numeric coefficient are subtracted rather than multiplied by -1.
    slot = -1;
    for (GiNaC::ex term : ordered_operands(e)) {
      bool negative = false;
      if (GiNaC::is_a<GiNaC::mul>(term)) {
        GiNaC::ex c = term.op(term.nops() - 1);
        if (GiNaC::is_a<GiNaC::numeric>(c) && GiNaC::ex_to<GiNaC::numeric>(c).is_negative()) {
          negative = true;
          term = -term;
        }
      } else if (GiNaC::is_a<GiNaC::numeric>(term) && GiNaC::ex_to<GiNaC::numeric>(term).is_negative()) {
        negative = true;
        term = -term;
      }
      std::int32_t t = compile(term);
      if (slot < 0) slot = negative ? emit(Op::neg, t) : t;
      else slot = emit(negative ? Op::sub : Op::add, slot, t);
    }
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    // Factors with negative exponents divide; a coefficient of -1 negates.
    std::int32_t num = -1;
    std::int32_t den = -1;
    bool negate = false;
    for (GiNaC::ex f : ordered_operands(e)) {
      if (GiNaC::is_a<GiNaC::numeric>(f) && f.is_equal(-1)) {
        negate = !negate;
        continue;
      }
      bool inverse = false;
      if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
          GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative()) {
        inverse = true;
        f = GiNaC::pow(f.op(0), -f.op(1));
      }
      std::int32_t t = compile(f);
      std::int32_t& acc = inverse ? den : num;
      acc = acc < 0 ? t : emit(Op::mul, acc, t);
    }
    if (num < 0) num = den < 0 ? constant(1.0) : -1;
    if (num < 0) slot = emit(Op::recip, den);
    else slot = den < 0 ? num : emit(Op::div, num, den);
    if (negate) slot = emit(Op::neg, slot);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    slot = power(compile(e.op(0)), e.op(1));
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    const unsigned serial = GiNaC::ex_to<GiNaC::function>(e).get_serial();
    const std::int32_t x = compile(e.op(0));
    if (serial == GiNaC::sin_SERIAL::serial) slot = emit(Op::sin, x);
    else if (serial == GiNaC::cos_SERIAL::serial) slot = emit(Op::cos, x);
    else if (serial == GiNaC::tan_SERIAL::serial) slot = emit(Op::tan, x);
    else if (serial == GiNaC::asin_SERIAL::serial) slot = emit(Op::asin, x);
    else if (serial == GiNaC::acos_SERIAL::serial) slot = emit(Op::acos, x);
    else if (serial == GiNaC::atan_SERIAL::serial) slot = emit(Op::atan, x);
    else if (serial == GiNaC::atan2_SERIAL::serial) slot = emit(Op::atan2, x, compile(e.op(1)));
    else if (serial == GiNaC::sinh_SERIAL::serial) slot = emit(Op::sinh, x);
    else if (serial == GiNaC::cosh_SERIAL::serial) slot = emit(Op::cosh, x);
    else if (serial == GiNaC::tanh_SERIAL::serial) slot = emit(Op::tanh, x);
    else if (serial == GiNaC::exp_SERIAL::serial) slot = emit(Op::exp, x);
    else if (serial == GiNaC::log_SERIAL::serial) slot = emit(Op::log, x);
    else if (serial == GiNaC::abs_SERIAL::serial) slot = emit(Op::abs, x);
    else KANEDYN_THROW_UNLESS(false, "no compiled form for function ", e);
  } else {
    KANEDYN_THROW_UNLESS(false, "no compiled form for expression ", e);
  }
  memo_.emplace(e, slot);
  return slot;
}

Tape TapeBuilder::build() && {
  // Final layout: [inputs | constants | code]. Provisional code slots are num_inputs_ + k.
  const std::int32_t nin = static_cast<std::int32_t>(num_inputs_);
  const std::int32_t nconst = static_cast<std::int32_t>(constants_.size());
  auto relocate = [&](std::int32_t s) {
    if (s & kConstantTag) return nin + (s & ~kConstantTag);
    if (s < nin) return s;
    return s + nconst;
  };
  Tape tape;
  tape.num_inputs_ = num_inputs_;
  tape.first_code_slot_ = nin + nconst;
  tape.initial_slots_.assign(num_inputs_ + constants_.size() + code_.size(), 0.0);
  for (std::size_t i = 0; i < constants_.size(); ++i) tape.initial_slots_[nin + i] = constants_[i];
  tape.code_ = std::move(code_);
  for (Instruction& in : tape.code_) {
    in.a = relocate(in.a);
    const bool binary = in.op == Op::add || in.op == Op::sub || in.op == Op::mul || in.op == Op::div ||
                        in.op == Op::pow || in.op == Op::atan2;
    if (binary) in.b = relocate(in.b);
  }
  // sin and cos of one operand (every rotation has both) in one sincos call (Op::sin_and_cos).
  std::unordered_map<std::int32_t, std::size_t> first_of_operand;
  for (std::size_t k = 0; k < tape.code_.size(); ++k) {
    Instruction& in = tape.code_[k];
    if (in.op != Op::sin && in.op != Op::cos) continue;
    const auto [it, fresh] = first_of_operand.emplace(in.a, k);
    if (fresh) continue;
    Instruction& first = tape.code_[it->second];
    if (first.op != (in.op == Op::sin ? Op::cos : Op::sin)) continue;  // already fused, or a repeat
    first.op = first.op == Op::sin ? Op::sin_and_cos : Op::cos_and_sin;
    first.b = tape.first_code_slot_ + static_cast<std::int32_t>(k);
    in.op = Op::computed;
  }
  for (std::int32_t s : output_slots_) {
    const std::int32_t slot = relocate(s);
    if (slot < nin || slot >= nin + nconst)
      tape.varying_.push_back({static_cast<std::int32_t>(tape.outputs_.size()), slot});
    tape.outputs_.push_back(slot);
  }
  return tape;
}

}  // namespace kanedyn::compile
