#include "kanedyn/attitude/quaternion.hpp"

#include "kanedyn/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>

namespace kanedyn::attitude {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Quaternion operator*(const Quaternion& p, const Quaternion& q) {
  return {p.eta * q.eta - p.eps.dot(q.eps), p.eta * q.eps + q.eta * p.eps + p.eps.cross(q.eps)};
}

Quaternion conjugate(const Quaternion& q) { return {q.eta, -q.eps}; }

double norm(const Quaternion& q) { return std::sqrt(q.eta * q.eta + q.eps.squaredNorm()); }

Quaternion normalized(const Quaternion& q) {
  const double n = norm(q);
  return {q.eta / n, q.eps / n};
}

Matrix3d cross_matrix(const Vector3d& a) {
  Matrix3d m;
  m << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return m;
}

Matrix3d rotation_matrix(const Quaternion& q) {
  return (q.eta * q.eta - q.eps.squaredNorm()) * Matrix3d::Identity() + 2 * q.eps * q.eps.transpose() +
         2 * q.eta * cross_matrix(q.eps);
}

Quaternion from_rotation_matrix(const Matrix3d& R) {
  // Pivot on the largest of 4η², 4ε_i² (each read from the trace and diagonal) for accuracy.
  const double tr = R.trace();
  const std::array<double, 4> d{tr, R(0, 0), R(1, 1), R(2, 2)};
  const int k = static_cast<int>(std::max_element(d.begin(), d.end()) - d.begin());
  Quaternion q;
  if (k == 0) {
    const double s = 2 * std::sqrt(1 + tr);  // 4η
    q.eta = s / 4;
    q.eps = Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1)) / s;
  } else {
    const int i = k - 1, j = (i + 1) % 3, l = (i + 2) % 3;
    const double s = 2 * std::sqrt(1 + R(i, i) - R(j, j) - R(l, l));  // 4ε_i
    q.eps[i] = s / 4;
    q.eta = (R(l, j) - R(j, l)) / s;
    q.eps[j] = (R(j, i) + R(i, j)) / s;
    q.eps[l] = (R(l, i) + R(i, l)) / s;
  }
  if (q.eta < 0) q = {-q.eta, -q.eps};
  return normalized(q);
}

Quaternion from_axis_angle(const Vector3d& axis, double angle) {
  const double n = axis.norm();
  if (!(n > 1e-12)) throw Error("rotation axis must not be the zero vector");
  return {std::cos(angle / 2), std::sin(angle / 2) * axis / n};
}

AxisAngle to_axis_angle(const Quaternion& q_in) {
  const Quaternion q = q_in.eta < 0 ? Quaternion{-q_in.eta, -q_in.eps} : q_in;
  const double s = q.eps.norm();
  // atan2 keeps full accuracy near 0 and π, where acos(η) does not.
  const double angle = 2 * std::atan2(s, q.eta);
  if (s < 1e-300) return {Vector3d::UnitX(), 0.0};
  return {q.eps / s, angle};
}

double principal_angle(const Quaternion& q) { return 2 * std::atan2(q.eps.norm(), std::abs(q.eta)); }

Vector3d to_mrp(const Quaternion& q) {
  // σ of -q when η < 0 is the shadow set of σ(q); choosing η ≥ 0 gives |σ| ≤ 1 directly.
  return q.eta >= 0 ? Vector3d(q.eps / (1 + q.eta)) : Vector3d(-q.eps / (1 - q.eta));
}

Vector3d mrp_shadow(const Vector3d& sigma) { return -sigma / sigma.squaredNorm(); }

Quaternion from_mrp(const Vector3d& sigma) {
  const double s2 = sigma.squaredNorm();
  return {(1 - s2) / (1 + s2), 2 * sigma / (1 + s2)};
}

Quaternion from_components(const std::array<double, 4>& c, ScalarPosition scalar) {
  const Quaternion q = scalar == ScalarPosition::first ? Quaternion{c[0], Vector3d(c[1], c[2], c[3])}
                                                       : Quaternion{c[3], Vector3d(c[0], c[1], c[2])};
  const double n = norm(q);
  if (!(std::abs(n - 1) <= 1e-6))
    throw Error("quaternion must have unit norm (|q| = " + std::to_string(n) +
                "); give all four components to at least 7 digits");
  return normalized(q);
}

std::array<double, 4> to_components(const Quaternion& q, ScalarPosition scalar) {
  if (scalar == ScalarPosition::first) return {q.eta, q.eps[0], q.eps[1], q.eps[2]};
  return {q.eps[0], q.eps[1], q.eps[2], q.eta};
}

const std::vector<std::string>& euler_sequence_names() {
  static const std::vector<std::string> names{"xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
                                              "xyx", "xzx", "yxy", "yzy", "zxz", "zyz"};
  return names;
}

EulerSequence euler_sequence(const std::string& name) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  const auto& names = euler_sequence_names();
  if (std::find(names.begin(), names.end(), lower) == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
    throw Error("unknown rotation sequence '" + name + "' (expected one of: " + list + ")");
  }
  return {{lower[0] - 'x', lower[1] - 'x', lower[2] - 'x'}};
}

std::string name_of(const EulerSequence& s) {
  return {char('x' + s.axes[0]), char('x' + s.axes[1]), char('x' + s.axes[2])};
}

namespace {
Quaternion elementary(int axis, double angle) {
  Quaternion q{std::cos(angle / 2), Vector3d::Zero()};
  q.eps[axis] = std::sin(angle / 2);
  return q;
}
double wrap(double a) {  // into (-π, π]
  constexpr double pi = std::numbers::pi;
  a = std::remainder(a, 2 * pi);
  return a <= -pi ? a + 2 * pi : a;
}
}  // namespace

Quaternion from_euler(const EulerSequence& s, const Vector3d& a) {
  return elementary(s.axes[0], a[0]) * elementary(s.axes[1], a[1]) * elementary(s.axes[2], a[2]);
}

Vector3d to_euler(const Quaternion& q_in, const EulerSequence& s) {
  // Bernardes & Viollet (2022), "Quaternion to Euler angles conversion: a direct, general and
  // computationally efficient method", written for extrinsic sequences: the intrinsic sequence
  // (i, j, k) is the extrinsic (k, j, i) with the angles reversed.
  constexpr double pi = std::numbers::pi;
  const Quaternion q = normalized(q_in);
  const int i = s.axes[2], j = s.axes[1];
  const bool proper = s.proper();
  const int k = proper ? 3 - i - j : s.axes[0];
  const double sign = static_cast<double>((i - j) * (j - k) * (k - i) / 2);  // parity of (i, j, k)
  double a, b, c, d;
  if (proper) {
    a = q.eta, b = q.eps[i], c = q.eps[j], d = q.eps[k] * sign;
  } else {
    a = q.eta - q.eps[j], b = q.eps[i] + q.eps[k] * sign, c = q.eps[j] + q.eta, d = q.eps[k] * sign - q.eps[i];
  }
  double middle = 2 * std::atan2(std::hypot(c, d), std::hypot(a, b));
  const double half_sum = std::atan2(b, a), half_diff = std::atan2(d, c);
  double first = half_sum - half_diff, third = half_sum + half_diff;  // extrinsic order
  if (!proper) {
    third *= sign;
    middle -= pi / 2;
  }
  Vector3d out(wrap(third), middle, wrap(first));
  // Gimbal lock: only a0 ± a2 is defined; take a2 = 0 and read a0 from q ⊗ q_j(a1)⁻¹ = q_i(a0).
  const double lock = proper ? std::min(std::abs(middle), std::abs(middle - pi)) : std::abs(std::abs(middle) - pi / 2);
  if (lock < 1e-7) {
    const Quaternion r = q * conjugate(elementary(s.axes[1], middle));
    out[0] = wrap(2 * std::atan2(r.eps[s.axes[0]], r.eta));
    out[2] = 0;
  }
  return out;
}

}  // namespace kanedyn::attitude
