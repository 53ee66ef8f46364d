// compile::TapeBuilder — the symbolic half of the tape: GiNaC expressions (and the named
// intermediates of a symbolic::Graph) into a compile::Tape, structurally equal subexpressions and
// every Graph intermediate becoming one slot. Used only while a model is compiled.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/symbolic/graph.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <span>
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

 private:
  std::int32_t compile(const GiNaC::ex& e);
  std::int32_t constant(double value);
  std::int32_t emit(Op op, std::int32_t a, std::int32_t b = 0);
  std::int32_t power(std::int32_t base, const GiNaC::ex& exponent);
  // The tape's operation order must not follow GiNaC's: GiNaC orders the operands of a sum or a
  // product by hash values seeded with the address of a type_info name (hash_seed.h), which moves
  // from run to run with address randomization, and floating-point sums depend on their order.
  // key(e) is a 64-bit hash of e's structure built from what does not move: the input's position,
  // a number's value, a function's serial, and the keys of the operands (of an intermediate's
  // definition for a Graph symbol), a sum's and a product's taken in sorted order.
  std::uint64_t key(const GiNaC::ex& e);
  // A sum's or a product's operands sorted by key (the numeric one, if any, last as in GiNaC).
  std::vector<GiNaC::ex> ordered_operands(const GiNaC::ex& e);

  const symbolic::Graph* graph_;
  std::size_t num_inputs_;
  GiNaC::exhashmap<std::int32_t> memo_;
  GiNaC::exhashmap<std::uint64_t> keys_;  // key(e), by subexpression
  std::vector<double> constants_;
  std::vector<Instruction> code_;
  std::vector<GiNaC::ex> outputs_;
  std::vector<std::int32_t> output_slots_;
  // Slots are numbered provisionally (inputs, then constants and code interleaved by a tag) and
  // renumbered in build(): constants first, so code slots are contiguous.
  static constexpr std::int32_t kConstantTag = 1 << 30;
};

}  // namespace kanedyn::compile
