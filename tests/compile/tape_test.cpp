// The tape's fused sin and cos (Op::sin_and_cos): one sincos call where both of one operand occur,
// in either order, with repeats and constant operands, must give what separate calls give.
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

}  // namespace
}  // namespace kanedyn
