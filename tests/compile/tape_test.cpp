// The tape's fused sin and cos (Op::sin_and_cos): one sincos call where both of one operand occur,
// in either order, with repeats and constant operands, must give what separate calls give. And the
// tape's operations do not follow the form GiNaC chose, which varies from run to run.
#include "kanedyn/compile/tape_builder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace kanedyn {
namespace {

TEST(Tape, FusedSinAndCosEqualSeparateCalls) {
  const GiNaC::symbol x("x"), y("y");
  compile::Outputs out;
  out.place(GiNaC::cos(x + y));  // cos before sin of the same operand
  out.place(GiNaC::sin(x) * 2);
  out.place(GiNaC::sin(x + y));
  out.place(GiNaC::cos(x) + GiNaC::cos(y));  // sin(x) came first; cos(y) has no sin: not fused
  out.place(GiNaC::sin(GiNaC::numeric(3, 10)) * x + GiNaC::cos(GiNaC::numeric(3, 10)));  // constants
  const compile::Tape tape = compile::TapeBuilder::from({x, y}, nullptr, out);
  std::vector<double> slots = tape.make_slots(), full(tape.num_outputs()), varying(tape.num_outputs());
  tape.evaluate(std::vector<double>{0.0, 0.0}, slots, varying);  // fills the constants, as a workspace does
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{0.7, -1.9}, {1e5, 3.0}, {-2.5, 2.5}}) {
    const std::vector<double> in{a, b};
    tape.evaluate(in, slots, full);
    tape.evaluate_varying(in, slots, varying);
    // Bit for bit: glibc's sincos computes each result as sin and cos do.
    EXPECT_EQ(full[0], std::cos(a + b));
    EXPECT_EQ(full[1], std::sin(a) * 2);
    EXPECT_EQ(full[2], std::sin(a + b));
    EXPECT_EQ(full[3], std::cos(a) + std::cos(b));
    EXPECT_DOUBLE_EQ(full[4], std::sin(0.3) * a + std::cos(0.3));
    EXPECT_EQ(varying, full);
  }
}

// The program as code generators see it, for comparing two tapes.
std::vector<double> listing(const compile::Tape& tape) {
  const auto p = compile::TapeBuilder::program(tape);
  std::vector<double> out(p.initial_slots.begin(), p.initial_slots.end());
  for (const auto& in : p.code) out.insert(out.end(), {double(int(in.op)), double(in.a), double(in.b)});
  out.insert(out.end(), p.outputs.begin(), p.outputs.end());
  return out;
}

TEST(Tape, SignOfASumUnderAPowerDoesNotChangeTheProgram) {
  // GiNaC writes a sum to an integer power with the sign of its first term (in an order of
  // hashes that address randomization moves) pulled out: (a - b)^3 c in one run, -(b - a)^3 c in
  // another. hold() keeps each form as written, as if from two runs.
  const GiNaC::symbol a("a"), b("b"), c("c");
  const auto held = [](const GiNaC::ex& base, int n) -> GiNaC::ex { return GiNaC::power(base, n).hold(); };
  compile::Outputs one, other;
  for (const int n : {3, 2, -1}) {
    one.place(held(a - b, n) * c);
    other.place((n % 2 ? -1 : 1) * held(b - a, n) * c);
  }
  one.place(GiNaC::sqrt(a - b) + c);
  other.place(c + GiNaC::sqrt(-(b - a)));
  const compile::Tape t1 = compile::TapeBuilder::from({a, b, c}, nullptr, one);
  const compile::Tape t2 = compile::TapeBuilder::from({a, b, c}, nullptr, other);
  EXPECT_EQ(listing(t1), listing(t2));
  std::vector<double> slots = t1.make_slots(), out(t1.num_outputs());
  t1.evaluate(std::vector<double>{0.9, 0.2, 1.5}, slots, out);
  EXPECT_DOUBLE_EQ(out[0], std::pow(0.7, 3) * 1.5);
  EXPECT_DOUBLE_EQ(out[1], std::pow(0.7, 2) * 1.5);
  EXPECT_DOUBLE_EQ(out[2], 1.5 / 0.7);
  EXPECT_DOUBLE_EQ(out[3], std::sqrt(0.7) + 1.5);
}

TEST(Tape, ASumAndItsNegationShareOneSlot) {
  const GiNaC::symbol a("a"), b("b");
  compile::Outputs out;
  out.place(a - b);
  out.place(b - a);
  const compile::Tape tape = compile::TapeBuilder::from({a, b}, nullptr, out);
  EXPECT_EQ(compile::TapeBuilder::program(tape).code.size(), 2u);  // one subtraction, one negation
  std::vector<double> slots = tape.make_slots(), values(2);
  tape.evaluate(std::vector<double>{0.3, 0.1}, slots, values);
  EXPECT_EQ(values[0], 0.3 - 0.1);
  EXPECT_EQ(values[1], 0.1 - 0.3);
}

}  // namespace
}  // namespace kanedyn
