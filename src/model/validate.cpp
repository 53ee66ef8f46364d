#include "kanedyn/model/validate.hpp"

#include "kanedyn/model/description.hpp"
#include "kanedyn/symbolic/guard.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <iomanip>
#include <sstream>

namespace kanedyn::model {

std::string inertia_problem(const Eigen::Matrix3d& I) {
  // Entries typed or computed to ~9 significant digits agree within 1e-9 of the largest; an
  // asymmetric entry from a typo differs by far more.
  const double scale = I.cwiseAbs().maxCoeff();
  for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {2, 0}}) {
    const double a = I(i, j), c = I(j, i);
    if (std::abs(a - c) > 1e-9 * scale)
      return std::string(" is not symmetric: I") + "xyz"[i] + "xyz"[j] + " = " + std::to_string(a) + " but I" +
             "xyz"[j] + "xyz"[i] + " = " + std::to_string(c);
  }
  const Eigen::Vector3d l = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
  std::ostringstream os;
  if (!(l[0] > 0)) {
    os << " is not positive definite (principal moments " << l[0] << ", " << l[1] << ", " << l[2]
       << "); a central inertia matrix has positive principal moments";
    // The textbook planar body [0, 0, I]: planar motion uses only I_zz, but the 3-D body needs all three.
    const Eigen::Vector3d diag = I.diagonal();
    const bool off_diagonal_zero = I(0, 1) == 0 && I(1, 2) == 0 && I(0, 2) == 0;
    for (int k = 0; k < 3 && off_diagonal_zero; ++k)
      if (diag[k] > 0 && diag[(k + 1) % 3] == 0 && diag[(k + 2) % 3] == 0) {
        const char* axes[3] = {"xx", "yy", "zz"};
        os << ". For a planar body that turns about "
           << "xyz"[k] << " only I" << axes[k]
           << " matters, but all three moments must be positive: write those of a lamina, e.g. I" << axes[(k + 1) % 3]
           << " = I" << axes[(k + 2) % 3] << " = I" << axes[k] << "/2 ("
           << "[";
        for (int i = 0; i < 3; ++i) os << (i ? ", " : "") << (i == k ? diag[k] : diag[k] / 2);
        os << "]): planar motion about "
           << "xyz"[k] << " does not depend on them";
      }
    return os.str();
  }
  // Round-off of the eigen-solver (~1e-16 relative) must not reject a lamina (I3 = I1 + I2).
  if (l[2] > (l[0] + l[1]) * (1 + 1e-9)) {
    os << ": principal moments (" << l[0] << ", " << l[1] << ", " << l[2]
       << ") violate the triangle inequality (the largest may not exceed the sum of the other two); no mass distribution has them";
    return os.str();
  }
  return "";
}

std::string mass_problem(double m) { return m > 0 ? "" : " must be positive"; }

std::string mass_properties_problem(const Description& d, const std::vector<double>& parameter_values) {
  GiNaC::exmap values;
  for (std::size_t i = 0; i < d.parameters.size(); ++i) values[d.parameters[i]] = parameter_values[i];
  auto number = [&](const Expr& e) { return symbolic::number_at(e.value, values, e.where, "\"" + e.text + "\""); };
  auto mass = [&](const Expr& e, const std::string& what) {
    const double m = number(e);
    const std::string problem = mass_problem(m);
    return problem.empty() ? "" : what + problem + ", got " + std::to_string(m) + " (\"" + e.text + "\")";
  };
  for (const auto& p : d.particles)
    if (std::string s = mass(p.mass, "mass of particle '" + p.point + "'"); !s.empty()) return s;
  for (const auto& b : d.bodies) {
    if (std::string s = mass(b.mass, "mass of body '" + b.name + "'"); !s.empty()) return s;
    double I[6];
    for (std::size_t i = 0; i < 6; ++i) I[i] = number(b.inertia[i]);
    Eigen::Matrix3d M;
    M << I[0], I[3], I[5], I[3], I[1], I[4], I[5], I[4], I[2];
    if (std::string s = inertia_problem(M); !s.empty()) return "inertia of body '" + b.name + "'" + s;
  }
  return "";
}

namespace {
std::string format_count(double n) {
  std::ostringstream os;
  os << std::setprecision(3) << n;
  return os.str();
}
}  // namespace

std::string run_length_problem(const SimulateSpec& spec, double duration) {
  if (!(duration > 0) || !std::isfinite(duration))
    return "duration must be positive and finite, got " + format_count(duration);
  const double output = spec.output > 0 ? spec.output : duration / 1000;
  if (duration / output > kMaxOutputSamples)
    return "duration / output = " + format_count(duration / output) +
           " samples exceeds the limit of 10^7 kept in memory; raise 'output:' (the interval) or shorten the duration";
  if (spec.method == integrate::Method::rk4 && spec.step > 0 && duration / spec.step > kMaxSteps)
    return "integrator step: duration / step = " + format_count(duration / spec.step) +
           " steps exceeds the limit of 10^9; raise 'step:' or use method bdf (adaptive)";
  return "";
}

}  // namespace kanedyn::model
