#include "kanedyn/compile/tape_builder.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <unordered_map>
#include <utility>

namespace kanedyn::compile {

namespace {
using Key = TapeBuilder::Key;

// splitmix64's finalizer (every input bit reaches every output bit), with one increment per half
// of a key so that the halves are independent hashes.
std::uint64_t mix(std::uint64_t x, std::uint64_t increment) {
  x += increment;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
constexpr std::uint64_t kHi = 0x9e3779b97f4a7c15ULL, kLo = 0xd1b54a32d192ed03ULL;
Key leaf(std::uint64_t v) { return {mix(v, kHi), mix(v, kLo)}; }
Key combine(Key h, Key v) { return {mix(h.hi ^ mix(v.hi, kHi), kHi), mix(h.lo ^ mix(v.lo, kLo), kLo)}; }
Key combine(Key h, std::uint64_t v) { return combine(h, leaf(v)); }

// One tag per kind of node, so that (say) sin(x) and cos(x), or x + y and x * y, differ.
enum class Kind : std::uint64_t { input = 1, number, add, mul, power, function, negated };
Key tag(Kind k) { return leaf(static_cast<std::uint64_t>(k)); }

double number_value(const GiNaC::ex& e) {
  const GiNaC::ex v = GiNaC::is_a<GiNaC::numeric>(e) ? e : e.evalf();
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(v);
  KANEDYN_THROW_UNLESS(n.is_real(), "complex constant in a derived expression: ", e);
  return n.to_double();
}

bool is_number(const GiNaC::ex& e) { return GiNaC::is_a<GiNaC::numeric>(e) || GiNaC::is_a<GiNaC::constant>(e); }
bool is_unit(const GiNaC::ex& e) { return GiNaC::is_a<GiNaC::numeric>(e) && std::abs(number_value(e)) == 1.0; }

// An integer exponent that the tape raises to by multiplications (power() below); larger ones
// (R^555555555551) go to the generic pow: to_int would throw CLN's own exception, which is no
// kanedyn::Error (docs/reliability.md).
bool small_integer(const GiNaC::ex& exponent) {
  if (!GiNaC::is_a<GiNaC::numeric>(exponent)) return false;
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(exponent);
  return n.is_integer() && GiNaC::abs(n) <= GiNaC::numeric(1 << 30);
}
bool odd(const GiNaC::ex& small_integer) { return GiNaC::ex_to<GiNaC::numeric>(small_integer).is_odd(); }
}  // namespace

TapeBuilder::TapeBuilder(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph)
    : graph_(graph), num_inputs_(inputs.size()) {
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const Key k = combine(tag(Kind::input), i);
    auto [it, inserted] = keys_.emplace(inputs[i], SignedKey{k, false});
    KANEDYN_THROW_UNLESS(inserted, "input symbol listed twice: ", inputs[i]);
    slots_.emplace(k, static_cast<std::int32_t>(i));
  }
}

Tape TapeBuilder::from(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph, const Outputs& outputs) {
  TapeBuilder b(std::move(inputs), graph);
  for (const auto& e : outputs.values) b.add_output(e);
  return std::move(b).build();
}

std::size_t TapeBuilder::add_output(const GiNaC::ex& e) {
  output_slots_.push_back(value(e));
  return output_slots_.size() - 1;
}

std::int32_t TapeBuilder::constant(double value) {
  auto [it, fresh] = constant_slots_.emplace(std::bit_cast<std::uint64_t>(value), 0);
  if (fresh) {
    constants_.push_back(value);
    it->second = kConstantTag | static_cast<std::int32_t>(constants_.size() - 1);
  }
  return it->second;
}

std::int32_t TapeBuilder::emit(Op op, std::int32_t a, std::int32_t b) {
  code_.push_back(Instruction{op, a, b});
  return static_cast<std::int32_t>(num_inputs_ + code_.size() - 1);
}

std::int32_t TapeBuilder::negated(std::int32_t slot) {
  auto [it, fresh] = negated_.emplace(slot, 0);
  if (fresh) it->second = emit(Op::neg, slot);
  return it->second;
}

std::int32_t TapeBuilder::power(std::int32_t base, const GiNaC::ex& exponent) {
  if (small_integer(exponent)) {
    const int k = GiNaC::ex_to<GiNaC::numeric>(exponent).to_int();
    if (k == 1) return base;
    if (k == 2) return emit(Op::square, base);
    if (k == 3) return emit(Op::cube, base);
    if (k == -1) return emit(Op::recip, base);
    if (k == -2) return emit(Op::recip, emit(Op::square, base));
    return emit(Op::powi, base, k);
  }
  if (GiNaC::is_a<GiNaC::numeric>(exponent)) {
    const auto& n = GiNaC::ex_to<GiNaC::numeric>(exponent);
    if (n == GiNaC::numeric(1, 2)) return emit(Op::sqrt, base);
    if (n == GiNaC::numeric(-1, 2)) return emit(Op::rsqrt, base);
    if (n == GiNaC::numeric(3, 2)) return emit(Op::mul, base, emit(Op::sqrt, base));
  }
  return emit(Op::pow, base, value(exponent));
}

TapeBuilder::SignedKey TapeBuilder::key(const GiNaC::ex& e) {
  if (auto it = keys_.find(e); it != keys_.end()) return it->second;
  const auto value_key = [](SignedKey k) { return k.negative ? combine(tag(Kind::negated), k.key) : k.key; };
  SignedKey k{{}, false};
  if (is_number(e)) {
    const double x = number_value(e);
    k = {combine(tag(Kind::number), std::bit_cast<std::uint64_t>(std::abs(x))), std::signbit(x)};
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    k = key(definition(e));  // the tape inlines it; its name (numbered in creation order) plays no part
  } else if (GiNaC::is_a<GiNaC::add>(e)) {
    // Oriented by the first key (in order) whose terms do not cancel: terms alike in key are alike
    // in value, so that the magnitude of -e is e's, whatever GiNaC's order. Where every key cancels
    // (x - x' with x' = x), either orientation gives the same key and the value 0.
    k = {tag(Kind::add), false};
    const std::vector<GiNaC::ex> by_key = ordered_operands(e, false);
    for (std::size_t i = 0, j = 0; i < by_key.size(); i = j) {
      int net = 0;
      for (j = i; j < by_key.size() && key(by_key[j]).key == key(by_key[i]).key; ++j)
        net += key(by_key[j]).negative ? -1 : 1;
      if (net != 0) {
        k.negative = net < 0;
        break;
      }
    }
    for (const GiNaC::ex& t : ordered_operands(e, k.negative))
      k.key = combine(combine(k.key, key(t).key), key(t).negative != k.negative);
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    // A factor of -1 only turns the sign: -x is x, negative.
    std::vector<Key> factors;
    for (const GiNaC::ex& f : ordered_operands(e, false)) {
      const SignedKey kf = key(f);
      k.negative = k.negative != kf.negative;
      if (!is_unit(f)) factors.push_back(kf.key);
    }
    k.key = factors.size() == 1 ? factors.front() : tag(Kind::mul);
    if (factors.size() != 1)
      for (const Key& f : factors) k.key = combine(k.key, f);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    // (-x)^n is x^n, negative for odd n; another exponent needs the base's value.
    const SignedKey base = key(e.op(0));
    const Key exponent = value_key(key(e.op(1)));
    if (small_integer(e.op(1)))
      k = {combine(combine(tag(Kind::power), base.key), exponent), base.negative && odd(e.op(1))};
    else k = {combine(combine(tag(Kind::power), value_key(base)), exponent), false};
  } else {
    KANEDYN_THROW_UNLESS(GiNaC::is_a<GiNaC::function>(e), "no compiled form for expression ", e);
    // Function serials are given out in the order of registration at start-up, the same every run.
    k.key = combine(tag(Kind::function), GiNaC::ex_to<GiNaC::function>(e).get_serial());
    for (std::size_t i = 0; i < e.nops(); ++i) k.key = combine(k.key, value_key(key(e.op(i))));
  }
  keys_.emplace(e, k);
  return k;
}

const GiNaC::ex& TapeBuilder::definition(const GiNaC::ex& symbol) const {
  const symbolic::Graph::Definition* d = graph_ ? graph_->find(symbol) : nullptr;
  KANEDYN_THROW_UNLESS(d != nullptr, "symbol '", symbol, "' is neither an input nor an intermediate");
  return d->value;
}

std::vector<GiNaC::ex> TapeBuilder::ordered_operands(const GiNaC::ex& e, bool flip) {
  struct Keyed {
    bool number;
    SignedKey key;
    GiNaC::ex operand;
  };
  std::vector<Keyed> keyed;
  keyed.reserve(e.nops());
  for (std::size_t i = 0; i < e.nops(); ++i) keyed.push_back({is_number(e.op(i)), key(e.op(i)), e.op(i)});
  // Distinct operands share a key where they are equal in value: two intermediates of one
  // definition, x y and x' y with x' = x. The sign (relative to `flip`) orders them then, and
  // operands alike in key and sign are interchangeable: the same slot.
  std::sort(keyed.begin(), keyed.end(), [flip](const Keyed& a, const Keyed& b) {
    if (a.number != b.number) return b.number;
    if (a.key.key != b.key.key) return a.key.key < b.key.key;
    return (a.key.negative != flip) < (b.key.negative != flip);
  });
  std::vector<GiNaC::ex> out;
  out.reserve(keyed.size());
  for (Keyed& k : keyed) out.push_back(std::move(k.operand));
  return out;
}

std::int32_t TapeBuilder::value(const GiNaC::ex& e) {
  if (is_number(e)) return constant(number_value(e));  // a negative number as it is, not negated
  return key(e).negative ? negated(magnitude(e)) : magnitude(e);
}

std::int32_t TapeBuilder::magnitude(const GiNaC::ex& e) {
  const Key k = key(e).key;
  if (auto it = slots_.find(k); it != slots_.end()) return it->second;
  std::int32_t slot = -1;
  if (is_number(e)) {
    slot = constant(std::abs(number_value(e)));
  } else if (GiNaC::is_a<GiNaC::symbol>(e)) {
    slot = magnitude(definition(e));
  } else if (GiNaC::is_a<GiNaC::add>(e)) {
    // The terms in key order, each added or subtracted (the first is added: key()).
    const bool negative = key(e).negative;
    for (const GiNaC::ex& term : ordered_operands(e, negative)) {
      const std::int32_t t = magnitude(term);
      slot = slot < 0 ? t : emit(key(term).negative != negative ? Op::sub : Op::add, slot, t);
    }
  } else if (GiNaC::is_a<GiNaC::mul>(e)) {
    // Factors with negative exponents divide; the signs are the product's (key()).
    std::int32_t num = -1;
    std::int32_t den = -1;
    for (const GiNaC::ex& f : ordered_operands(e, false)) {
      if (is_unit(f)) continue;
      const bool inverse = GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
                           GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative();
      const std::int32_t t = magnitude(inverse ? GiNaC::pow(f.op(0), -f.op(1)) : f);
      std::int32_t& acc = inverse ? den : num;
      acc = acc < 0 ? t : emit(Op::mul, acc, t);
    }
    if (num < 0) num = den < 0 ? constant(1.0) : -1;
    if (num < 0) slot = emit(Op::recip, den);
    else slot = den < 0 ? num : emit(Op::div, num, den);
  } else if (GiNaC::is_a<GiNaC::power>(e)) {
    if (small_integer(e.op(1))) slot = power(magnitude(e.op(0)), e.op(1));
    else slot = power(value(e.op(0)), e.op(1));
  } else if (GiNaC::is_a<GiNaC::function>(e)) {
    const unsigned serial = GiNaC::ex_to<GiNaC::function>(e).get_serial();
    const std::int32_t x = value(e.op(0));
    if (serial == GiNaC::sin_SERIAL::serial) slot = emit(Op::sin, x);
    else if (serial == GiNaC::cos_SERIAL::serial) slot = emit(Op::cos, x);
    else if (serial == GiNaC::tan_SERIAL::serial) slot = emit(Op::tan, x);
    else if (serial == GiNaC::asin_SERIAL::serial) slot = emit(Op::asin, x);
    else if (serial == GiNaC::acos_SERIAL::serial) slot = emit(Op::acos, x);
    else if (serial == GiNaC::atan_SERIAL::serial) slot = emit(Op::atan, x);
    else if (serial == GiNaC::atan2_SERIAL::serial) slot = emit(Op::atan2, x, value(e.op(1)));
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
  slots_.emplace(k, slot);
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
