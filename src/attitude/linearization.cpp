#include "kanedyn/attitude/linearization.hpp"

#include "kanedyn/attitude/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace kanedyn::attitude {

using Eigen::Matrix3d;
using Eigen::MatrixXd;

namespace {
int dimension(const Controller& law) { return 6 + (has_filter(law) ? 3 : 0) + (has_integral(law) ? 3 : 0); }
int filter_offset(const Controller&) { return 6; }
int integral_offset(const Controller& law) { return has_filter(law) ? 9 : 6; }

struct Gains {
  double kp = 0, kd = 0, ki = 0, a = 0, b = 0;
};
Gains gains_of(const Controller& law) {
  return std::visit(
      [](const auto& g) {
        Gains out;
        out.kp = g.kp;
        out.kd = g.kd;
        if constexpr (requires { g.ki; }) out.ki = g.ki;
        if constexpr (requires { g.a; }) out.a = g.a, out.b = g.b;
        return out;
      },
      law);
}
}  // namespace

std::vector<std::string> linear_state_names(const Controller& law) {
  std::vector<std::string> names;
  auto add = [&](const char* base) {
    for (int i = 1; i <= 3; ++i) names.push_back(base + std::to_string(i));
  };
  add("eps");
  add("w");
  if (has_filter(law)) add("x");
  if (has_integral(law)) add("xi");
  return names;
}

MatrixXd jacobian_analytic(const RigidBody& body, const Controller& law) {
  // At rest G(q) = I and every product of two small quantities drops (ω × Jω, ε × ω, ε × y):
  //   dε/dt = ½ ω,  J dω/dt = u,  dx/dt = -a (x + b ε),  dξ/dt = ε, with u linear in z:
  //   PD/PID: u = -kp ε - kd ω (- ki ξ);  velocity-free: u = -(kp + ½ kd b) ε - ½ kd x (- ki ξ).
  const int n = dimension(law);
  const Gains g = gains_of(law);
  const Matrix3d I = Matrix3d::Identity();
  MatrixXd A = MatrixXd::Zero(n, n);
  A.block<3, 3>(0, 3) = 0.5 * I;
  if (has_filter(law)) {
    const int x = filter_offset(law);
    A.block<3, 3>(3, 0) = -(g.kp + 0.5 * g.kd * g.b) * body.J_B_inv;
    A.block<3, 3>(3, x) = -0.5 * g.kd * body.J_B_inv;
    A.block<3, 3>(x, 0) = -g.a * g.b * I;
    A.block<3, 3>(x, x) = -g.a * I;
  } else {
    A.block<3, 3>(3, 0) = -g.kp * body.J_B_inv;
    A.block<3, 3>(3, 3) = -g.kd * body.J_B_inv;
  }
  if (has_integral(law)) {
    const int xi = integral_offset(law);
    A.block<3, 3>(3, xi) = -g.ki * body.J_B_inv;
    A.block<3, 3>(xi, 0) = I;
  }
  return A;
}

MatrixXd jacobian_numeric(const RigidBody& body, const Controller& law, double h) {
  const int n = dimension(law);
  const Plant plant{body, {}, std::nullopt};
  PlantWorkspace ws(plant);
  const int xo = filter_offset(law), xio = integral_offset(law);
  auto f = [&](const Eigen::VectorXd& z) {
    StateVector s = StateVector::Zero();
    s[slot::eta] = std::sqrt(1 - z.head<3>().squaredNorm());
    s.segment<3>(slot::eps) = z.head<3>();
    s.segment<3>(slot::w) = z.segment<3>(3);
    if (has_filter(law)) s.segment<3>(slot::x) = z.segment<3>(xo);
    if (has_integral(law)) s.segment<3>(slot::xi) = z.segment<3>(xio);
    const StateVector r = std::visit([&](const auto& l) { return closed_loop(plant, l, 0.0, s, ws).rate; }, law);
    Eigen::VectorXd out(n);
    out.head<3>() = r.segment<3>(slot::eps);
    out.segment<3>(3) = r.segment<3>(slot::w);
    if (has_filter(law)) out.segment<3>(xo) = r.segment<3>(slot::x);
    if (has_integral(law)) out.segment<3>(xio) = r.segment<3>(slot::xi);
    return out;
  };
  MatrixXd A(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd zp = Eigen::VectorXd::Zero(n), zm = zp;
    zp[j] = h;
    zm[j] = -h;
    A.col(j) = (f(zp) - f(zm)) / (2 * h);
  }
  return A;
}

Linearization linearize(const MatrixXd& A) {
  const Eigen::EigenSolver<MatrixXd> es(A, false);
  Linearization lin{A, {}, -std::numeric_limits<double>::infinity()};
  for (int i = 0; i < A.rows(); ++i) {
    const std::complex<double> l = es.eigenvalues()[i];
    const double mag = std::abs(l);
    lin.modes.push_back(
        {l, mag > 0 ? -l.real() / mag : 1.0, l.real() != 0 ? -1 / l.real() : std::numeric_limits<double>::infinity()});
    lin.spectral_abscissa = std::max(lin.spectral_abscissa, l.real());
  }
  std::stable_sort(lin.modes.begin(), lin.modes.end(), [](const Mode& a, const Mode& b) {
    return a.eigenvalue.real() != b.eigenvalue.real() ? a.eigenvalue.real() > b.eigenvalue.real()
                                                      : a.eigenvalue.imag() > b.eigenvalue.imag();
  });
  return lin;
}

std::optional<double> inertia_bound_bisection(const Matrix3d& J_shape, const Controller& law) {
  const Matrix3d unit = J_shape / make_rigid_body(J_shape).lambda_max;
  auto stable = [&](double s) {
    // Finite-difference step scaled so that it stays far from roundoff as J grows.
    return linearize(jacobian_numeric(make_rigid_body(s * unit), law, 1e-5)).stable();
  };
  double lo = 1e-3, hi = 1e6;
  if (!stable(lo)) return lo;
  if (stable(hi)) return std::nullopt;
  // Geometric bisection first (the bracket spans nine decades), then arithmetic.
  while (hi / lo > 2) {
    const double mid = std::sqrt(lo * hi);
    (stable(mid) ? lo : hi) = mid;
  }
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace kanedyn::attitude
