// Straight-line evaluation of derived expressions: an instruction tape in SSA form with common
// subexpressions shared. This is the numeric half (no GiNaC): tapes are made by
// compile::TapeBuilder (tape_builder.hpp) and evaluated here. Evaluation does no symbolic work and
// allocates nothing: the caller owns the slot buffer (one per thread, inside a workspace).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace kanedyn::compile {

enum class Op : std::uint8_t {
  add,
  sub,
  mul,
  div,
  neg,
  square,
  cube,
  recip,
  powi,
  pow,
  sqrt,
  rsqrt,
  sin,
  cos,
  tan,
  asin,
  acos,
  atan,
  atan2,
  sinh,
  cosh,
  tanh,
  exp,
  log,
  abs,
  // Fused by TapeBuilder where sin and cos of one operand both occur: the first of the two becomes
  // sin_and_cos (or cos_and_sin), which also writes the other into slot b, and the other becomes
  // computed, which keeps what its slot holds. One sincos call costs little more than either.
  sin_and_cos,
  cos_and_sin,
  computed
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

  // The same, writing only the outputs that are not constants of the tape (num_varying_outputs());
  // the constant ones keep what the buffer holds. For a workspace whose output buffer no one else
  // writes: evaluate() once when it is made, then this (a small mechanism's kinematic outputs are
  // mostly structural zeros and ones, and copying them was most of the cost of an evaluation).
  void evaluate_varying(std::span<const double> inputs, std::span<double> slots, std::span<double> outputs) const;
  std::size_t num_varying_outputs() const { return varying_.size(); }

 private:
  friend class TapeBuilder;
  void run(std::span<const double> inputs, std::span<double> slots, std::size_t num_outputs) const;
  std::size_t num_inputs_ = 0;
  std::vector<Instruction> code_;  // instruction k writes slot first_code_slot_ + k
  std::int32_t first_code_slot_ = 0;
  std::vector<double> initial_slots_;
  std::vector<std::int32_t> outputs_;
  struct Varying {
    std::int32_t output, slot;
  };
  std::vector<Varying> varying_;  // the outputs whose slot is an input or an instruction's result
};

}  // namespace kanedyn::compile
