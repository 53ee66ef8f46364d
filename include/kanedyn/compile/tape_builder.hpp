// compile::TapeBuilder — the symbolic half of the tape: GiNaC expressions (and the named
// intermediates of a symbolic::Graph) into a compile::Tape, structurally equal subexpressions and
// every Graph intermediate becoming one slot. Used only while a model is compiled.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/symbolic/graph.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

namespace kanedyn::compile {

// An ordered list of expressions that become one tape's outputs. Every layout of a tape (where a
// quantity sits in its output buffer) is written once, by the code that fills such a list; tangent
// tapes differentiate the same list, so their rows follow the same offsets.
struct Outputs {
  std::vector<GiNaC::ex> values;
  // Appends e; returns its offset.
  std::size_t place(const GiNaC::ex& e) {
    values.push_back(e);
    return values.size() - 1;
  }
  std::size_t size() const { return values.size(); }
};

class TapeBuilder {
 public:
  // inputs: the base symbols whose values evaluate() receives, in order. graph: the intermediates
  // the outputs may refer to (may be null).
  TapeBuilder(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph);

  // Adds an output; returns its index.
  std::size_t add_output(const GiNaC::ex& e);
  Tape build() &&;

  // A tape of `outputs`, in order.
  static Tape from(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph, const Outputs& outputs);

  // A built tape's program, for code generators (kanedyn codegen): slots [0, num_inputs) hold the
  // inputs, [num_inputs, first_code_slot) constants (their values in initial_slots), and
  // instruction k writes slot first_code_slot + k; output i is slot outputs[i].
  struct Program {
    std::size_t num_inputs;
    std::span<const Instruction> code;
    std::int32_t first_code_slot;
    std::span<const double> initial_slots;
    std::span<const std::int32_t> outputs;
  };
  static Program program(const Tape& tape) {
    return {tape.num_inputs_, tape.code_, tape.first_code_slot_, tape.initial_slots_, tape.outputs_};
  }

  // A 128-bit hash of an expression's structure (TapeBuilder::key).
  struct Key {
    std::uint64_t hi = 0, lo = 0;
    friend bool operator==(const Key&, const Key&) = default;
    friend auto operator<=>(const Key&, const Key&) = default;
  };

 private:
  // The tape's operations must not follow GiNaC's order: GiNaC sorts the operands of a sum or a
  // product by hash values seeded with the address of a type_info name (ginac/hash_seed.h), which
  // moves from run to run with address randomization, and a floating-point sum depends on its
  // order. GiNaC also turns the sign of a sum raised to an integer power by the sign of the sum's
  // first term in that order: (a - b)^3 in one run is -(b - a)^3 in the next. So every node has a
  // canonical magnitude and a sign (its value is the magnitude or minus it): a sum is oriented by
  // the first key (in order) whose terms do not cancel, a product's sign is its factors'. The tape computes each
  // magnitude once (one slot per key, whatever the form GiNaC gave it), subtracts a negative term,
  // and negates only where a value is used whole.
  struct SignedKey {
    Key key;  // the magnitude's
    bool negative;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return static_cast<std::size_t>(k.hi); }
  };
  // The key of e's magnitude, made from what does not move: an input's position, a number's value,
  // a function's serial, and the keys of the operands (of the definition, for a Graph
  // intermediate), a sum's and a product's in sorted order; and e's sign. Distinct magnitudes
  // share a key with a probability of about n^2 / 2^129 for n nodes.
  SignedKey key(const GiNaC::ex& e);
  // A sum's or a product's operands sorted by key (the number, if any, last as in GiNaC), then
  // positive before negative (with the signs turned if `flip`: a sum's orientation).
  std::vector<GiNaC::ex> ordered_operands(const GiNaC::ex& e, bool flip);
  const GiNaC::ex& definition(const GiNaC::ex& symbol) const;
  // The slot of e's magnitude, emitted on first use; of its value.
  std::int32_t magnitude(const GiNaC::ex& e);
  std::int32_t value(const GiNaC::ex& e);
  std::int32_t negated(std::int32_t slot);
  std::int32_t constant(double value);
  std::int32_t emit(Op op, std::int32_t a, std::int32_t b = 0);
  std::int32_t power(std::int32_t base, const GiNaC::ex& exponent);

  const symbolic::Graph* graph_;
  std::size_t num_inputs_;
  GiNaC::exhashmap<SignedKey> keys_;                      // key(e), by subexpression
  std::unordered_map<Key, std::int32_t, KeyHash> slots_;  // magnitude(e), by key
  std::unordered_map<std::int32_t, std::int32_t> negated_;
  std::unordered_map<std::uint64_t, std::int32_t> constant_slots_;  // by the value's bits
  std::vector<double> constants_;
  std::vector<Instruction> code_;
  std::vector<std::int32_t> output_slots_;
  // Slots are numbered provisionally (inputs, then constants and code interleaved by a tag) and
  // renumbered in build(): constants first, so code slots are contiguous.
  static constexpr std::int32_t kConstantTag = 1 << 30;
};

}  // namespace kanedyn::compile
