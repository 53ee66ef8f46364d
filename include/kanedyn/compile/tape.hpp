// Straight-line evaluation of derived expressions: an instruction tape in SSA form with common
// subexpressions shared (structurally equal GiNaC subexpressions and every Graph intermediate
// become one slot). Evaluation does no symbolic work and allocates nothing: the caller owns the
// slot buffer (one per thread, inside a Workspace).
#pragma once

#include "kanedyn/symbolic/graph.hpp"

#include <ginac/ginac.h>

#include <cstdint>
#include <span>
#include <vector>

namespace kanedyn::compile {

enum class Op : std::uint8_t {
  add, sub, mul, div, neg, square, cube, recip, powi, pow,
  sqrt, rsqrt, sin, cos, tan, asin, acos, atan, atan2, sinh, cosh, tanh, exp, log, abs
};

struct Instruction {
  Op op;
  std::int32_t a;  // operand slot
  std::int32_t b;  // second operand slot, or the integer exponent of powi
};

class Tape {
 public:
  std::size_t num_inputs() const { return num_inputs_; }
  std::size_t num_outputs() const { return outputs_.size(); }
  std::size_t num_slots() const { return initial_slots_.size(); }
  std::size_t num_instructions() const { return code_.size(); }

  // A slot buffer with inputs zeroed and constants in place; reuse it for every evaluation.
  std::vector<double> make_slots() const { return initial_slots_; }

  // slots: from make_slots(); inputs: num_inputs() values in the order given to the builder;
  // outputs: num_outputs() values.
  void evaluate(std::span<const double> inputs, std::span<double> slots, std::span<double> outputs) const;

 private:
  friend class TapeBuilder;
  std::size_t num_inputs_ = 0;
  std::vector<Instruction> code_;  // instruction k writes slot first_code_slot_ + k
  std::int32_t first_code_slot_ = 0;
  std::vector<double> initial_slots_;
  std::vector<std::int32_t> outputs_;
};

class TapeBuilder {
 public:
  // inputs: the base symbols whose values evaluate() receives, in order. graph: the intermediates
  // the outputs may refer to (may be null).
  TapeBuilder(std::vector<GiNaC::symbol> inputs, const symbolic::Graph* graph);

  // Adds an output; returns its index.
  std::size_t add_output(const GiNaC::ex& e);
  Tape build() &&;

 private:
  std::int32_t compile(const GiNaC::ex& e);
  std::int32_t constant(double value);
  std::int32_t emit(Op op, std::int32_t a, std::int32_t b = 0);
  std::int32_t power(std::int32_t base, const GiNaC::ex& exponent);

  const symbolic::Graph* graph_;
  std::size_t num_inputs_;
  GiNaC::exhashmap<std::int32_t> memo_;
  std::vector<double> constants_;
  std::vector<Instruction> code_;
  std::vector<GiNaC::ex> outputs_;
  std::vector<std::int32_t> output_slots_;
  // Slots are numbered provisionally (inputs, then constants and code interleaved by a tag) and
  // renumbered in build(): constants first, so code slots are contiguous.
  static constexpr std::int32_t kConstantTag = 1 << 30;
};

}  // namespace kanedyn::compile
