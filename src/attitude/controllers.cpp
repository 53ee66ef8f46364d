#include "kanedyn/attitude/controllers.hpp"

#include "kanedyn/error.hpp"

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
      },
      c);
}
}  // namespace

std::string type_name(const Controller& c) {
  static const char* names[] = {"full-state-pd", "full-state-pid", "velocity-free-pd", "velocity-free-pi"};
  return names[c.index()];
}

bool has_filter(const Controller& c) {
  return std::holds_alternative<VelocityFreePd>(c) || std::holds_alternative<VelocityFreePi>(c);
}
bool has_integral(const Controller& c) {
  return std::holds_alternative<FullStatePid>(c) || std::holds_alternative<VelocityFreePi>(c);
}

std::optional<GainProblem> gain_problem(const Controller& c) {
  for (const auto& [name, value] : gains(c))
    if (!(value > 0) || !std::isfinite(value)) {
      std::ostringstream os;
      os << "gain " << name << " must be positive and finite, got " << value;
      return GainProblem{name, os.str()};
    }
  if (const auto* g = std::get_if<VelocityFreePi>(&c); g && !(g->a * g->b * g->kd / 2 > g->ki)) {
    std::ostringstream os;
    os << "gain ki = " << g->ki << " must be below a b kd / 2 = " << g->a * g->b * g->kd / 2
       << " (otherwise the closed loop is unstable for every inertia)";
    return GainProblem{"ki", os.str()};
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
  return s;
}

std::optional<double> inertia_bound_formula(const Controller& c) {
  if (const auto* g = std::get_if<FullStatePid>(&c)) return g->kd * g->kp / g->ki;
  if (const auto* g = std::get_if<VelocityFreePi>(&c))
    return (g->a * g->kp + g->ki) * (g->a * g->b * g->kd / 2 - g->ki) / (2 * g->a * g->a * g->a * g->ki);
  return std::nullopt;
}

}  // namespace kanedyn::attitude
