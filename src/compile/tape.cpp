#include "kanedyn/compile/tape.hpp"

#include "kanedyn/error.hpp"

#include <cmath>

namespace kanedyn::compile {

void Tape::evaluate(std::span<const double> inputs, std::span<double> slots, std::span<double> outputs) const {
  run(inputs, slots, outputs.size());
  const double* s = slots.data();
  for (std::size_t i = 0; i < outputs_.size(); ++i) outputs[i] = s[outputs_[i]];
}

void Tape::evaluate_varying(std::span<const double> inputs, std::span<double> slots, std::span<double> outputs) const {
  run(inputs, slots, outputs.size());
  const double* s = slots.data();
  for (const Varying& v : varying_) outputs[static_cast<std::size_t>(v.output)] = s[v.slot];
}

void Tape::run(std::span<const double> inputs, std::span<double> slots, std::size_t num_outputs) const {
  KANEDYN_THROW_UNLESS(
      inputs.size() == num_inputs_ && slots.size() == initial_slots_.size() && num_outputs == outputs_.size(),
      "inputs ", inputs.size(), "/", num_inputs_, ", slots ", slots.size(), "/", initial_slots_.size(), ", outputs ",
      num_outputs, "/", outputs_.size());
  double* s = slots.data();
  for (std::size_t i = 0; i < num_inputs_; ++i) s[i] = inputs[i];
  double* out = s + first_code_slot_;
  for (const Instruction& in : code_) {
    const double x = s[in.a];
    double r = 0;
    switch (in.op) {
      case Op::add:
        r = x + s[in.b];
        break;
      case Op::sub:
        r = x - s[in.b];
        break;
      case Op::mul:
        r = x * s[in.b];
        break;
      case Op::div:
        r = x / s[in.b];
        break;
      case Op::neg:
        r = -x;
        break;
      case Op::square:
        r = x * x;
        break;
      case Op::cube:
        r = x * x * x;
        break;
      case Op::recip:
        r = 1.0 / x;
        break;
      case Op::powi: {
        int n = in.b;
        double base = n < 0 ? 1.0 / x : x;
        unsigned k = static_cast<unsigned>(n < 0 ? -n : n);
        r = 1.0;
        while (k) {
          if (k & 1u) r *= base;
          base *= base;
          k >>= 1u;
        }
        break;
      }
      case Op::pow:
        r = std::pow(x, s[in.b]);
        break;
      case Op::sqrt:
        r = std::sqrt(x);
        break;
      case Op::rsqrt:
        r = 1.0 / std::sqrt(x);
        break;
      case Op::sin:
        r = std::sin(x);
        break;
      case Op::cos:
        r = std::cos(x);
        break;
      case Op::tan:
        r = std::tan(x);
        break;
      case Op::asin:
        r = std::asin(x);
        break;
      case Op::acos:
        r = std::acos(x);
        break;
      case Op::atan:
        r = std::atan(x);
        break;
      case Op::atan2:
        r = std::atan2(x, s[in.b]);
        break;
      case Op::sinh:
        r = std::sinh(x);
        break;
      case Op::cosh:
        r = std::cosh(x);
        break;
      case Op::tanh:
        r = std::tanh(x);
        break;
      case Op::exp:
        r = std::exp(x);
        break;
      case Op::log:
        r = std::log(x);
        break;
      case Op::abs:
        r = std::fabs(x);
        break;
      case Op::sin_and_cos:
        ::sincos(x, &r, &s[in.b]);
        break;
      case Op::cos_and_sin:
        ::sincos(x, &s[in.b], &r);
        break;
      case Op::computed:
        r = *out;
        break;
    }
    *out++ = r;
  }
}

}  // namespace kanedyn::compile
