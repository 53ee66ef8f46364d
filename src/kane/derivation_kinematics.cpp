// Kinematics of the derivation: every frame's rotation and angular velocity and every point's
// position and velocity, first in rate form (partials per coordinate rate q'), then through
// q' = W u + X in the speeds.
#include "deriver.hpp"

#include "kanedyn/symbolic/guard.hpp"

namespace kanedyn::kane::detail {
namespace {

using GiNaC::ex;
using vec3::add;
using vec3::cross;
using vec3::dot;
using vec3::Mat3;
using vec3::mul;
using vec3::mul_transpose;
using vec3::scale;
using vec3::zero3;

Mat3 identity() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
  return r;
}

Vec3 unit(int axis) {
  Vec3 e = zero3();
  e[axis] = 1;
  return e;
}

// Active rotation by angle a about coordinate axis k (0, 1, 2).
Mat3 axis_rotation(int k, const ex& a) {
  const ex c = GiNaC::cos(a), s = GiNaC::sin(a);
  switch (k) {
    case 0:
      return {1, 0, 0, 0, c, -s, 0, s, c};
    case 1:
      return {c, 0, s, 0, 1, 0, -s, 0, c};
    default:
      return {c, -s, 0, s, c, 0, 0, 0, 1};
  }
}

}  // namespace

ex Deriver::rate_of(const ex& e) {
  ex r = g_.diff(e, d_.time);
  for (std::size_t j = 0; j < d_.coordinates.size(); ++j) r += g_.diff(e, d_.coordinates[j]) * rates_[j];
  return r;
}

void Deriver::split_rates(const Vec3& v, LinearInSpeeds& out, const std::string& hint) {
  out.partial.assign(rates_.size(), zero3());
  GiNaC::exmap zero_rates;
  for (const auto& r : rates_) zero_rates[r] = 0;
  for (std::size_t j = 0; j < rates_.size(); ++j)
    for (int i = 0; i < 3; ++i)
      out.partial[j][i] = name(symbolic::real_derivative(v[i], GiNaC::ex_to<GiNaC::symbol>(rates_[j])), hint);
  for (int i = 0; i < 3; ++i) out.remainder[i] = name(v[i].subs(zero_rates), hint);
}

void Deriver::local_rotation(const model::Rotation& r, Mat3& R, Vec3& w) {
  using T = model::Rotation::Type;
  if (r.type == T::axis_angle) {
    const Vec3 k{r.axis[0], r.axis[1], r.axis[2]};
    const ex a = r.angle.value, c = GiNaC::cos(a), s = GiNaC::sin(a);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        ex skew = 0;
        if (i != j) {
          int m = 3 - i - j;  // the third index
          int sign = ((j - i + 3) % 3 == 1) ? -1 : 1;
          skew = sign * k[m];
        }
        R[3 * i + j] = (i == j ? c : ex(0)) + s * skew + (1 - c) * k[i] * k[j];
      }
    w = scale(k, rate_of(a));
  } else if (r.type == T::sequence) {
    Mat3 Ri[3];
    for (int i = 0; i < 3; ++i) Ri[i] = axis_rotation(r.axes[i], r.angles[i].value);
    if (!r.space_fixed) {
      // R = R1 R2 R3; w (parent) = e1 a1' + R1 e2 a2' + R1 R2 e3 a3'
      const Mat3 R12 = mul(Ri[0], Ri[1]);
      R = mul(R12, Ri[2]);
      w = add(add(scale(unit(r.axes[0]), rate_of(r.angles[0].value)),
                  scale(mul(Ri[0], unit(r.axes[1])), rate_of(r.angles[1].value))),
              scale(mul(R12, unit(r.axes[2])), rate_of(r.angles[2].value)));
    } else {
      // R = R3 R2 R1 (about the parent's fixed axes); w (parent) = e3 a3' + R3 e2 a2' + R3 R2 e1 a1'
      const Mat3 R32 = mul(Ri[2], Ri[1]);
      R = mul(R32, Ri[0]);
      w = add(add(scale(unit(r.axes[2]), rate_of(r.angles[2].value)),
                  scale(mul(Ri[2], unit(r.axes[1])), rate_of(r.angles[1].value))),
              scale(mul(R32, unit(r.axes[0])), rate_of(r.angles[0].value)));
    }
  } else {
    const ex e0 = r.quaternion[0].value, e1 = r.quaternion[1].value, e2 = r.quaternion[2].value,
             e3 = r.quaternion[3].value;
    R = {e0 * e0 + e1 * e1 - e2 * e2 - e3 * e3,
         2 * (e1 * e2 - e0 * e3),
         2 * (e1 * e3 + e0 * e2),
         2 * (e1 * e2 + e0 * e3),
         e0 * e0 - e1 * e1 + e2 * e2 - e3 * e3,
         2 * (e2 * e3 - e0 * e1),
         2 * (e1 * e3 - e0 * e2),
         2 * (e2 * e3 + e0 * e1),
         e0 * e0 - e1 * e1 - e2 * e2 + e3 * e3};
    // q' = 1/2 w (x) q with w in parent components  =>  w = 2 (e0 eps' - e0' eps + eps x eps')
    const Vec3 eps{e1, e2, e3};
    const Vec3 deps{rate_of(e1), rate_of(e2), rate_of(e3)};
    const ex de0 = rate_of(e0);
    w = scale(add(add(scale(deps, e0), scale(eps, -de0)), cross(eps, deps)), 2);
  }
}

void Deriver::frames() {
  out_.frames.resize(d_.frames.size());
  w_rate_.resize(d_.frames.size());
  out_.frames[0].R_NF = identity();
  w_rate_[0].partial.assign(rates_.size(), zero3());
  w_rate_[0].remainder = zero3();
  for (std::size_t f = 1; f < d_.frames.size(); ++f)
    symbolic::guarded(d_.frames[f].where, "frame '" + d_.frames[f].name + "' (its rotation and angular velocity)",
                      [&] { frame(f); });
}

void Deriver::frame(std::size_t f) {
  const model::Frame& fr = d_.frames[f];
  const int p = d_.frame_index(fr.parent);
  Mat3 R_PF;
  Vec3 w_PF_P;
  local_rotation(fr.rotation, R_PF, w_PF_P);
  const Mat3& R_NP = out_.frames[p].R_NF;
  Mat3 R_NF = mul(R_NP, R_PF);
  for (auto& e : R_NF) e = name(e, "R" + fr.name);
  out_.frames[f].R_NF = R_NF;
  LinearInSpeeds local;
  split_rates(w_PF_P, local, "w" + fr.name);
  LinearInSpeeds& w = w_rate_[f];
  w.partial.resize(rates_.size());
  for (std::size_t j = 0; j < rates_.size(); ++j)
    w.partial[j] = name(add(w_rate_[p].partial[j], mul(R_NP, local.partial[j])), "w" + fr.name);
  w.remainder = name(add(w_rate_[p].remainder, mul(R_NP, local.remainder)), "w" + fr.name);
  out_.frames[f].w_PF_P = std::move(local);
}

void Deriver::points() {
  out_.points.resize(d_.points.size());
  v_rate_.resize(d_.points.size());
  for (std::size_t k = 0; k < d_.points.size(); ++k)
    symbolic::guarded(d_.points[k].where, "point '" + d_.points[k].name + "' (its position and velocity)",
                      [&] { point(k); });
}

void Deriver::point(std::size_t k) {
  const model::Point& pt = d_.points[k];
  PointKinematics& pk = out_.points[k];
  LinearInSpeeds& v = v_rate_[k];
  if (pt.disc_contact) {
    disc_contact_point(k);
    return;
  }
  if (pt.from.empty() && pt.position.components[0].value.is_zero() && pt.position.components[1].value.is_zero() &&
      pt.position.components[2].value.is_zero()) {
    pk.p_NoP_N = zero3();
    v.partial.assign(rates_.size(), zero3());
    v.remainder = zero3();
    return;
  }
  const int fi = pt.position.frame.empty() ? 0 : d_.frame_index(pt.position.frame);
  const Mat3& R = out_.frames[fi].R_NF;
  const Vec3 r_F{pt.position.components[0].value, pt.position.components[1].value, pt.position.components[2].value};
  const Vec3 r_N = name(mul(R, r_F), "r" + pt.name);
  Vec3 base = zero3();
  LinearInSpeeds base_v;
  base_v.partial.assign(rates_.size(), zero3());
  base_v.remainder = zero3();
  if (!pt.from.empty()) {
    const int o = d_.point_index(pt.from);
    base = out_.points[o].p_NoP_N;
    base_v = v_rate_[o];
  }
  pk.p_NoP_N = name(add(base, r_N), "p" + pt.name);
  // v_P = v_O + w_F x r_N + R (dr_F/dt in F): per rate and for the remainder.
  const LinearInSpeeds& w = w_rate_[fi];
  v.partial.resize(rates_.size());
  for (std::size_t j = 0; j < rates_.size(); ++j) {
    Vec3 dr_F;
    for (int i = 0; i < 3; ++i) dr_F[i] = g_.diff(r_F[i], d_.coordinates[j]);
    v.partial[j] = name(add(add(base_v.partial[j], cross(w.partial[j], r_N)), mul(R, dr_F)), "v" + pt.name);
  }
  Vec3 dr_t;
  for (int i = 0; i < 3; ++i) dr_t[i] = g_.diff(r_F[i], d_.time);
  v.remainder = name(add(add(base_v.remainder, cross(w.remainder, r_N)), mul(R, dr_t)), "v" + pt.name);
}

// A disc's contact point on a plane: from the centre O, r = -radius unit(n - (a.n) a), the
// plane's normal projected on the disc's plane (a the disc's axis in N). Its velocity is the
// geometric point's, v_O + dr/dt (it slides over the rim), by differentiating r.
void Deriver::disc_contact_point(std::size_t k) {
  const model::Point& pt = d_.points[k];
  const model::DiscContact& dc = *pt.disc_contact;
  const std::size_t o = static_cast<std::size_t>(d_.point_index(pt.from));
  const Mat3& R = out_.frames[static_cast<std::size_t>(d_.frame_index(dc.frame))].R_NF;
  const Vec3 a = name(mul(R, Vec3{dc.axis[0], dc.axis[1], dc.axis[2]}), "a" + pt.name);
  const Vec3 n{dc.normal[0], dc.normal[1], dc.normal[2]};
  const Vec3 t = name(add(n, scale(a, -dot(a, n))), "t" + pt.name);
  const ex scale_t = name(-dc.radius.value / GiNaC::sqrt(dot(t, t)), "s" + pt.name);
  const Vec3 r_N = name(scale(t, scale_t), "r" + pt.name);
  PointKinematics& pk = out_.points[k];
  pk.p_NoP_N = name(add(out_.points[o].p_NoP_N, r_N), "p" + pt.name);
  const LinearInSpeeds& base_v = v_rate_[o];
  LinearInSpeeds& v = v_rate_[k];
  v.partial.resize(rates_.size());
  for (std::size_t j = 0; j < rates_.size(); ++j) {
    Vec3 dr;
    for (int i = 0; i < 3; ++i) dr[i] = g_.diff(r_N[i], d_.coordinates[j]);
    v.partial[j] = name(add(base_v.partial[j], dr), "v" + pt.name);
  }
  Vec3 dr_t;
  for (int i = 0; i < 3; ++i) dr_t[i] = g_.diff(r_N[i], d_.time);
  v.remainder = name(add(base_v.remainder, dr_t), "v" + pt.name);
}

LinearInSpeeds Deriver::to_speeds(const LinearInSpeeds& f, const std::string& hint) {
  LinearInSpeeds out;
  out.partial.assign(out_.nu, zero3());
  for (std::size_t r = 0; r < out_.nu; ++r) {
    Vec3 acc = zero3();
    for (std::size_t j = 0; j < out_.nq; ++j)
      if (!out_.W[j][r].is_zero()) acc = add(acc, scale(f.partial[j], out_.W[j][r]));
    out.partial[r] = name(acc, hint);
  }
  Vec3 rem = f.remainder;
  for (std::size_t j = 0; j < out_.nq; ++j)
    if (!out_.X[j].is_zero()) rem = add(rem, scale(f.partial[j], out_.X[j]));
  out.remainder = name(rem, hint);
  return out;
}

void Deriver::to_speeds() {
  for (std::size_t f = 0; f < d_.frames.size(); ++f)
    out_.frames[f].w_NF_N = to_speeds(w_rate_[f], "w" + d_.frames[f].name);
  for (std::size_t k = 0; k < d_.points.size(); ++k)
    out_.points[k].v_NP_N = to_speeds(v_rate_[k], "v" + d_.points[k].name);
  out_.bodies.resize(d_.bodies.size());
  for (std::size_t b = 0; b < d_.bodies.size(); ++b) {
    const int f = d_.frame_index(d_.bodies[b].frame);
    const Mat3& R = out_.frames[f].R_NF;
    const LinearInSpeeds& w = out_.frames[f].w_NF_N;
    LinearInSpeeds& wb = out_.bodies[b].w_NB_B;
    wb.partial.resize(out_.nu);
    for (std::size_t r = 0; r < out_.nu; ++r) wb.partial[r] = name(mul_transpose(R, w.partial[r]), "wB");
    wb.remainder = name(mul_transpose(R, w.remainder), "wB");
  }
}

}  // namespace kanedyn::kane::detail
