// Attitude representations and conversions. One convention throughout (docs/attitude.md):
// q_NB = (η, ε) is a unit quaternion, scalar first, Hamilton product, giving the orientation of
// frame B relative to frame N (monogram order): v_N = R_NB v_B with R_NB = rotation_matrix(q_NB).
// q and -q are the same attitude. Other tools' conventions enter only through explicit options.
#pragma once

#include <Eigen/Dense>

#include <array>
#include <string>
#include <vector>

namespace kanedyn::attitude {

struct Quaternion {
  double eta = 1.0;                               // scalar part, cos(θ/2)
  Eigen::Vector3d eps = Eigen::Vector3d::Zero();  // vector part, sin(θ/2) n
};

Quaternion operator*(const Quaternion& p, const Quaternion& q);  // Hamilton product p ⊗ q
Quaternion conjugate(const Quaternion& q);
double norm(const Quaternion& q);
Quaternion normalized(const Quaternion& q);

// a^× with a^× v = a × v.
Eigen::Matrix3d cross_matrix(const Eigen::Vector3d& a);

// R_NB = (η² - εᵀε) I + 2 ε εᵀ + 2 η ε^×.
Eigen::Matrix3d rotation_matrix(const Quaternion& q_NB);
// Shepperd's method (largest diagonal pivot); the result has η ≥ 0. R_NB must be a rotation.
Quaternion from_rotation_matrix(const Eigen::Matrix3d& R_NB);

// Right-handed rotation by `angle` (rad) about `axis` (normalized here; must not be zero).
Quaternion from_axis_angle(const Eigen::Vector3d& axis, double angle);
struct AxisAngle {
  Eigen::Vector3d axis;  // unit; (1, 0, 0) when angle = 0
  double angle;          // [0, π]
};
AxisAngle to_axis_angle(const Quaternion& q);
// The rotation angle of the shorter way round: 2 acos|η| ∈ [0, π].
double principal_angle(const Quaternion& q);

// Modified Rodrigues parameters σ = ε / (1 + η). The shadow set σˢ = -σ / |σ|² describes the same
// attitude (it is the MRP of -q); to_mrp switches to it so that |σ| ≤ 1 (no singularity at 2π).
Eigen::Vector3d to_mrp(const Quaternion& q);
Eigen::Vector3d mrp_shadow(const Eigen::Vector3d& sigma);
Quaternion from_mrp(const Eigen::Vector3d& sigma);

// Component order of a quaternion given as four numbers. kanedyn's own is scalar first;
// scalar-last (Eigen's storage, ROS, SciPy) must be asked for explicitly.
enum class ScalarPosition { first, last };
// Throws kanedyn::Error unless | |c| - 1 | ≤ 1e-6; returns the normalized quaternion.
Quaternion from_components(const std::array<double, 4>& c, ScalarPosition scalar);
std::array<double, 4> to_components(const Quaternion& q, ScalarPosition scalar);

// Intrinsic (body-fixed) rotation sequences, named by their axes in order of application, e.g.
// "zyx" (yaw, pitch, roll): q_NB = q_z(a0) ⊗ q_y(a1) ⊗ q_x(a2), i.e. R_NB = Rz(a0) Ry(a1) Rx(a2).
// The extrinsic sequence "abc" with angles (α, β, γ) is the intrinsic "cba" with (γ, β, α).
struct EulerSequence {
  std::array<int, 3> axes;                            // 0 = x, 1 = y, 2 = z
  bool proper() const { return axes[0] == axes[2]; }  // Euler (zxz, ...) rather than Tait–Bryan
};
// Accepts the 12 valid names (case-insensitive); throws kanedyn::Error otherwise.
EulerSequence euler_sequence(const std::string& name);
const std::vector<std::string>& euler_sequence_names();
std::string name_of(const EulerSequence& s);
Quaternion from_euler(const EulerSequence& s, const Eigen::Vector3d& angles);
// a0, a2 ∈ (-π, π]; a1 ∈ [-π/2, π/2] (Tait–Bryan) or [0, π] (proper Euler). At gimbal lock
// (a1 = ±π/2, resp. 0 or π) only a0 ± a2 is determined: a2 is set to 0.
Eigen::Vector3d to_euler(const Quaternion& q, const EulerSequence& s);

}  // namespace kanedyn::attitude
