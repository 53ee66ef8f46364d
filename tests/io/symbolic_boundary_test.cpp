// The boundary between kanedyn and GiNaC/CLN (kanedyn/symbolic/guard.hpp): what GiNaC cannot
// compute reaches the user as a located kanedyn::Error, and abs(), whose derivative GiNaC writes
// with conjugate() for its complex symbols, differentiates as a real function and compiles.
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/symbolic/guard.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <new>
#include <stdexcept>
#include <string>

namespace kanedyn {
namespace {

TEST(SymbolicBoundary, ForeignExceptionsBecomeLocatedErrors) {
  const Location at{"model.yaml", 12, 7};
  try {
    symbolic::guarded(at, "point 'P'", [] { throw std::domain_error("power::eval(): division by zero"); });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 12);
    EXPECT_EQ(e.where().column, 7);
    EXPECT_NE(std::string(e.what()).find("model.yaml:12:7: error: point 'P': GiNaC cannot compute it "
                                         "(power::eval(): division by zero)"),
              std::string::npos)
        << e.what();
  }
}

TEST(SymbolicBoundary, KanedynErrorsAndOutOfMemoryPassUnchanged) {
  const Location at{"model.yaml", 3, 1};
  try {
    symbolic::guarded(at, "frame 'A'", [] { throw Error(Location{"other.yaml", 5, 2}, "own message"); });
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.where().file, "other.yaml");
    EXPECT_EQ(e.where().line, 5);
    EXPECT_EQ(e.message(), "own message");
  }
  EXPECT_THROW(symbolic::guarded(at, "frame 'A'", [] { throw std::bad_alloc(); }), std::bad_alloc);
  EXPECT_EQ(symbolic::guarded(at, "frame 'A'", [] { return 42; }), 42);
}

// A particle on a line at x = l |q1|, pushed by a constant force F along x.
std::string abs_model(const std::string& position) {
  return R"(kanedyn: 1
parameters: {l: 0.8, m: 2.0, F: 3.0}
coordinates: [q1]
speeds: {u1: q1'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: [)" +
         position + R"(, 0, 0], frame: N}
particles:
  P: {mass: m}
loads:
  forces: [{point: P, force: [F, 0, 0], frame: N}]
state:
  coordinates: {q1: 0.5}
  speeds: {u1: 0}
simulate: {duration: 1}
)";
}

// v_P = l sign(q1) u1 along x, so Q = m l^2 and F_1 = F l sign(q1), and the remainder vanishes away
// from q1 = 0 (d sign/dt = 0): u1' = F sign(q1) / (m l). The derivatives are taken for real
// quantities (symbolic::real_derivative): GiNaC's own carries conjugate(q1), which did not compile.
TEST(SymbolicBoundary, AbsoluteValuesDifferentiateAsRealFunctions) {
  const CompiledModel m = loads(abs_model("l*abs(q1)"), "abs.yaml");
  const dynamics::Equations& eq = m.equations();
  dynamics::DynamicsWorkspace ws(eq);
  const double l = 0.8, mass = 2.0, F = 3.0;
  for (const double q1 : {-0.5, 0.7}) {
    double y[2] = {q1, 1.5}, yd[2] = {0, 0};
    dynamics::evaluate_rhs(eq, ws, 0.0, y, yd);
    // A few floating-point operations on O(1) numbers.
    EXPECT_NEAR(yd[0], 1.5, 1e-15);
    EXPECT_NEAR(yd[1], std::copysign(F / (mass * l), q1), 1e-13) << q1;
  }
}

// abs of a power or of exp is written for real quantities (|b^e| = |b|^e, |exp(a)| = exp(a)), as
// GiNaC's takes real parts of the exponent, which expand every integer power inside
// (abs(222^2^m^21222) ran past the fuzzer's 20 s) and have no compiled form (abs(2^q1) was
// 2^real_part(q1)); and abs(x)^2 or abs(x)*abs(x), which GiNaC writes x conjugate(x), is x^2 (it
// was "no compiled form for function conjugate"). Each pair is one function, so one right-hand
// side, to a few ulps of the O(1) accelerations.
TEST(SymbolicBoundary, AbsoluteValuesOfPowersAreRealFunctions) {
  const std::pair<const char*, const char*> same[] = {{"l*abs(q1)^2", "l*q1^2"},
                                                      {"l*abs(q1)*abs(q1)", "l*q1^2"},
                                                      {"l*abs(2^q1)", "l*2^q1"},
                                                      {"l*abs((-q1)^3)", "l*abs(q1)^3"},
                                                      {"l*abs(exp(q1))", "l*exp(q1)"}};
  for (const auto& [with_abs, without] : same) {
    const CompiledModel a = loads(abs_model(with_abs), "a.yaml"), b = loads(abs_model(without), "b.yaml");
    dynamics::DynamicsWorkspace wa(a.equations()), wb(b.equations());
    for (const double q1 : {-0.5, 0.7}) {
      double y[2] = {q1, 1.5}, ya[2] = {0, 0}, yb[2] = {0, 0};
      dynamics::evaluate_rhs(a.equations(), wa, 0.0, y, ya);
      dynamics::evaluate_rhs(b.equations(), wb, 0.0, y, yb);
      EXPECT_NEAR(ya[1], yb[1], 1e-13) << with_abs << " at q1 = " << q1;
    }
  }
}

Error load_error(const std::string& text) {
  try {
    (void)loads(text, "model.yaml");
  } catch (const Error& e) {
    return e;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return Error("none");
}

// (-c)^x for x not a number: not real unless x is an integer, and its derivative has log(-c), a
// complex constant ("internal check failed" in the compiler). Refused at the operator, line 8.
TEST(SymbolicBoundary, ANegativeNumberToASymbolicPowerIsRefusedAtTheOperator) {
  for (const std::string position : {"(-2)^q1", "abs((-2)^(2*q1))", "(-pi)^q1"}) {
    const Error e = load_error(abs_model(position));
    EXPECT_EQ(e.where().line, 8) << e.what();
    EXPECT_NE(e.message().find("a negative number to a power that is not a number"), std::string::npos) << e.what();
  }
}

// A negative number to a non-integer number is complex in GiNaC ((-1)^6.0 = 1 + 1e-16 i), and a
// complex exponent escaped the range test of constant powers: 3^3^20000023^3^2^-cos(pi)^6. asked
// CLN for more memory than there is (fuzz_expression). Any complex number, and the real functions
// of numbers outside their domain, are refused where they appear, at line 8.
TEST(SymbolicBoundary, ComplexValuesAreRefusedWhereTheyAppear) {
  const std::pair<const char*, const char*> cases[] = {
      {"q1*3^3^20000023^3^2^-cos(pi)^6.", "a negative number to a power that is not an integer is not real"},
      {"q1*(-8)^(1/3)", "a negative number to a power that is not an integer is not real"},
      {"q1*(-2)^2.0", "write the exponent as an integer (2, not 2.0)"},
      {"q1*sqrt(-4)", "'sqrt' of -4.000000 is not real (sqrt needs x >= 0)"},
      {"q1*log(-1)", "'log' of -1.000000 is not real (log needs x > 0)"},
      {"q1*acos(2)", "'acos' of 2.000000 is not real (acos needs |x| <= 1)"}};
  for (const auto& [position, message] : cases) {
    const Error e = load_error(abs_model(position));
    EXPECT_EQ(e.where().line, 8) << e.what();
    EXPECT_NE(e.message().find(message), std::string::npos) << e.what();
  }
  // Still allowed: a negative number to an integer, and a product with a negative factor.
  for (const std::string position : {"l*(-q1)^2", "l*(-2)^2*q1", "l*(-q1)^3"})
    EXPECT_NO_THROW(loads(abs_model(position), "ok.yaml"));
}

// 0^x for x not a number: its derivative builds 0^(x-1) and log(0), which GiNaC throws for (it was
// "internal error: power::eval(): division by zero"). Refused at the operator, line 8.
TEST(SymbolicBoundary, ZeroToASymbolicPowerIsRefusedAtTheOperator) {
  for (const std::string position : {"0^q1", "(q1 - q1)^q1", "acos(1)^(2*q1)"}) {
    const Error e = load_error(abs_model(position));
    EXPECT_EQ(e.where().line, 8) << e.what();
    EXPECT_NE(e.message().find("0 to a power that is not a number"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace kanedyn
