// Small symbolic 3-vector and 3x3 (row-major) helpers shared by the derivation stages (kinematics
// in kane/derivation.cpp, generalized forces in dynamics/generalized_forces.cpp, the linearization
// tangents in linearize/compile_linearization.cpp): GiNaC vectors, so they live in symbolic.
#pragma once

#include <ginac/ginac.h>

#include <array>

namespace kanedyn::symbolic::vec3 {

using Vec3 = std::array<GiNaC::ex, 3>;
using Mat3 = std::array<GiNaC::ex, 9>;  // row-major

inline GiNaC::ex dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 scale(const Vec3& a, const GiNaC::ex& s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline Vec3 zero3() { return {0, 0, 0}; }
inline Vec3 mul(const Mat3& a, const Vec3& v) {
  Vec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[3 * i] * v[0] + a[3 * i + 1] * v[1] + a[3 * i + 2] * v[2];
  return r;
}
inline Vec3 mul_transpose(const Mat3& a, const Vec3& v) {
  Vec3 r;
  for (int i = 0; i < 3; ++i) r[i] = a[i] * v[0] + a[3 + i] * v[1] + a[6 + i] * v[2];
  return r;
}

}  // namespace kanedyn::symbolic::vec3
