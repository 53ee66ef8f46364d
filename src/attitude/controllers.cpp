#include "kanedyn/attitude/controllers.hpp"

#include "kanedyn/error.hpp"

#include <array>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace kanedyn::attitude {

namespace {
template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;  // clang 14 (the fuzz build) has no aggregate deduction yet

std::vector<std::pair<const char*, double>> gains(const Controller& c) {
  return std::visit(
      Overloaded{
          [](const FullStatePd& g) {
            return std::vector<std::pair<const char*, double>>{{"kp", g.kp}, {"kd", g.kd}};
          },
          [](const FullStatePid& g) {
            return std::vector<std::pair<const char*, double>>{{"kp", g.kp}, {"kd", g.kd}, {"ki", g.ki}};
          },
          [](const VelocityFreePd& g) {
            return std::vector<std::pair<const char*, double>>{{"kp", g.kp}, {"kd", g.kd}, {"a", g.a}, {"b", g.b}};
          },
          [](const VelocityFreePi& g) {
            return std::vector<std::pair<const char*, double>>{
                {"kp", g.kp}, {"kd", g.kd}, {"ki", g.ki}, {"a", g.a}, {"b", g.b}};
          },
          [](const VelocityFreePiBounded& g) {
            return std::vector<std::pair<const char*, double>>{{"kp", g.kp}, {"kd", g.kd}, {"ki", g.ki},
                                                               {"a", g.a},   {"b", g.b},   {"xi_max", g.xi_max}};
          },
      },
      c);
}
}  // namespace

std::string type_name(const Controller& c) {
  static const char* names[] = {"full-state-pd", "full-state-pid", "velocity-free-pd", "velocity-free-pi",
                                "velocity-free-pi-bounded"};
  return names[c.index()];
}

bool has_filter(const Controller& c) {
  return std::holds_alternative<VelocityFreePd>(c) || std::holds_alternative<VelocityFreePi>(c) ||
         std::holds_alternative<VelocityFreePiBounded>(c);
}
bool has_integral(const Controller& c) {
  return std::holds_alternative<FullStatePid>(c) || std::holds_alternative<VelocityFreePi>(c) ||
         std::holds_alternative<VelocityFreePiBounded>(c);
}

std::optional<GainProblem> gain_problem(const Controller& c) {
  for (const auto& [name, value] : gains(c))
    if (!(value > 0) || !std::isfinite(value)) {
      std::ostringstream os;
      os << "gain " << name << " must be positive and finite, got " << value;
      return GainProblem{name, os.str()};
    }
  const auto pi = std::visit(
      [](const auto& g) -> std::optional<std::array<double, 5>> {
        if constexpr (requires {
                        g.a;
                        g.ki;
                      })
          return std::array<double, 5>{g.kp, g.kd, g.ki, g.a, g.b};
        else return std::nullopt;
      },
      c);
  if (pi) {
    const auto [kp, kd, ki, a, b] = *pi;
    if (!(a * b * kd / 2 > ki)) {
      std::ostringstream os;
      os << "gain ki = " << ki << " must be below a b kd / 2 = " << a * b * kd / 2
         << " (otherwise the closed loop is unstable for every inertia)";
      return GainProblem{"ki", os.str()};
    }
  }
  if (const auto* g = std::get_if<VelocityFreePiBounded>(&c); g && !(g->ki * g->xi_max < g->kp)) {
    std::ostringstream os;
    os << "gain xi_max = " << g->xi_max << " must keep the integral torque ki xi_max = " << g->ki * g->xi_max
       << " below kp = " << g->kp << " (the largest proportional torque, |eps| <= 1)";
    return GainProblem{"xi_max", os.str()};
  }
  return std::nullopt;
}

void validate_gains(const Controller& c) {
  if (const auto p = gain_problem(c)) throw Error(type_name(c) + ": " + p->message);
}

ControllerState initial_controller_state(const Controller& c, const Quaternion& q0_NB) {
  ControllerState s;
  if (const auto* g = std::get_if<VelocityFreePd>(&c)) s.x = -g->b * q0_NB.eps;
  if (const auto* g = std::get_if<VelocityFreePi>(&c)) s.x = -g->b * q0_NB.eps;
  if (const auto* g = std::get_if<VelocityFreePiBounded>(&c)) s.x = -g->b * q0_NB.eps;
  return s;
}

std::optional<double> inertia_bound_formula(const Controller& c) {
  if (const auto* g = std::get_if<FullStatePid>(&c)) return g->kd * g->kp / g->ki;
  return std::visit(
      [](const auto& g) -> std::optional<double> {
        if constexpr (requires {
                        g.a;
                        g.ki;
                      })
          return (g.a * g.kp + g.ki) * (g.a * g.b * g.kd / 2 - g.ki) / (2 * g.a * g.a * g.a * g.ki);
        else return std::nullopt;
      },
      c);
}

}  // namespace kanedyn::attitude
