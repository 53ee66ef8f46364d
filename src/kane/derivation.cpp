#include "kanedyn/kane/derivation.hpp"

#include "kanedyn/symbolic/guard.hpp"
#include "kanedyn/symbolic/vec3.hpp"

#include <Eigen/Dense>

#include <array>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace kanedyn::kane {
namespace {

using GiNaC::ex;
namespace vec3 = symbolic::vec3;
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

class Deriver {
 public:
  Deriver(const model::Description& d, Derivation& out) : d_(d), out_(out), g_(out.graph) {}

  void run() {
    out_.nq = d_.coordinates.size();
    out_.nu = d_.speeds.size();
    rates_ = std::vector<ex>(d_.rates.begin(), d_.rates.end());
    // First pass: kinematics with rates q' as the motion variables; speeds come after, since
    // motion-variable speeds are defined through these angular velocities and velocities.
    frames();
    points();
    kinematical_equations();
    to_speeds();
    constraints();
  }

 private:
  const model::Description& d_;
  Derivation& out_;
  symbolic::Graph& g_;
  std::vector<ex> rates_;
  // Rate form of each frame's angular velocity and each point's velocity: partial per rate.
  std::vector<LinearInSpeeds> w_rate_, v_rate_;

  ex name(const ex& e, const std::string& hint) { return g_.name(e, hint); }
  Vec3 name(const Vec3& v, const std::string& hint) { return {name(v[0], hint), name(v[1], hint), name(v[2], hint)}; }

  // d/dt of an expression in q and t, written with rate symbols: sum_j de/dq_j q'_j + de/dt.
  ex rate_of(const ex& e) {
    ex r = g_.diff(e, d_.time);
    for (std::size_t j = 0; j < d_.coordinates.size(); ++j) r += g_.diff(e, d_.coordinates[j]) * rates_[j];
    return r;
  }

  // Splits an expression linear in rates into per-rate coefficients and the remainder.
  void split_rates(const Vec3& v, LinearInSpeeds& out, const std::string& hint) {
    out.partial.assign(rates_.size(), zero3());
    GiNaC::exmap zero_rates;
    for (const auto& r : rates_) zero_rates[r] = 0;
    for (std::size_t j = 0; j < rates_.size(); ++j)
      for (int i = 0; i < 3; ++i)
        out.partial[j][i] = name(symbolic::real_derivative(v[i], GiNaC::ex_to<GiNaC::symbol>(rates_[j])), hint);
    for (int i = 0; i < 3; ++i) out.remainder[i] = name(v[i].subs(zero_rates), hint);
  }

  // Rotation of a frame relative to its parent, and its angular velocity in parent components.
  void local_rotation(const model::Rotation& r, Mat3& R, Vec3& w) {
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

  void frames() {
    out_.frames.resize(d_.frames.size());
    w_rate_.resize(d_.frames.size());
    out_.frames[0].R_NF = identity();
    w_rate_[0].partial.assign(rates_.size(), zero3());
    w_rate_[0].remainder = zero3();
    for (std::size_t f = 1; f < d_.frames.size(); ++f)
      symbolic::guarded(d_.frames[f].where, "frame '" + d_.frames[f].name + "' (its rotation and angular velocity)",
                        [&] { frame(f); });
  }

  void frame(std::size_t f) {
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

  void points() {
    out_.points.resize(d_.points.size());
    v_rate_.resize(d_.points.size());
    for (std::size_t k = 0; k < d_.points.size(); ++k)
      symbolic::guarded(d_.points[k].where, "point '" + d_.points[k].name + "' (its position and velocity)",
                        [&] { point(k); });
  }

  void point(std::size_t k) {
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
  void disc_contact_point(std::size_t k) {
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

  // The field a motion variable measures (an angular velocity or a velocity, in rate form) and the
  // frame of its axis components (no frame given: N, frame 0, so that `frame: N` is the same key).
  struct MeasuredField {
    const LinearInSpeeds* field;
    int frame;
    bool operator==(const MeasuredField& o) const { return field == o.field && frame == o.frame; }
  };
  MeasuredField measured_field(const model::SpeedDefinition& s) const {
    const LinearInSpeeds* field;
    if (s.type == model::SpeedDefinition::Type::angular_velocity) {
      int f = d_.frame_index(s.target);
      if (f < 0) f = d_.frame_index(d_.bodies[d_.body_index(s.target)].frame);
      field = &w_rate_[f];
    } else {
      field = &v_rate_[d_.point_index(s.target)];
    }
    return {field, s.frame.empty() ? 0 : d_.frame_index(s.frame)};
  }

  // The rate form of the field's component along axis (components in the field's frame):
  // coefficients of q' and the remainder.
  void rate_form_along(const MeasuredField& m, const std::array<ex, 3>& axis, std::vector<ex>& Y_row, ex& Z) {
    const Mat3& R_NF = out_.frames[m.frame].R_NF;
    auto along = [&](const Vec3& v) {
      const Vec3 vF = mul_transpose(R_NF, v);
      return axis[0] * vF[0] + axis[1] * vF[1] + axis[2] * vF[2];
    };
    Y_row.resize(rates_.size());
    for (std::size_t j = 0; j < rates_.size(); ++j) Y_row[j] = along(m.field->partial[j]);
    Z = along(m.field->remainder);
  }

  // Motion variables that give one field along three independent axes (u = A c, c the field's three
  // components) are inverted through the components: Y = M Y', where Y' holds the components' rows
  // (exact: no floating-point axis is spread through every entry of a symbolic inverse) and M is the
  // constant mix A. Y^-1 = Y'^-1 M^-1 with M^-1 numeric. Three skewed axes of a rigid body took
  // 1 s (over 20 s under the sanitizers) through the mixed rows; through the components, 0.04 s, as
  // the coordinate axes do. Returns M^-1 and replaces those rows of Y by Y'.
  std::vector<std::vector<ex>> unmix_motion_variables(GiNaC::matrix& Y) {
    const std::size_t nu = d_.speeds.size(), nq = rates_.size();
    std::vector<std::vector<ex>> M_inv(nu, std::vector<ex>(nu, 0));
    for (std::size_t i = 0; i < nu; ++i) M_inv[i][i] = 1;
    std::vector<bool> done(nu, false);
    for (std::size_t i = 0; i < nu; ++i) {
      const model::SpeedDefinition& s = d_.speed_definitions[i];
      if (done[i] || s.type == model::SpeedDefinition::Type::expression) continue;
      const MeasuredField field = measured_field(s);
      std::vector<std::size_t> rows;
      for (std::size_t k = i; k < nu; ++k)
        if (d_.speed_definitions[k].type != model::SpeedDefinition::Type::expression &&
            measured_field(d_.speed_definitions[k]) == field)
          rows.push_back(k);
      for (std::size_t k : rows) done[k] = true;
      if (rows.size() != 3) continue;
      Eigen::Matrix3d A;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) A(r, c) = d_.speed_definitions[rows[r]].axis[c];
      // The axes are unit vectors, so |det A| is the volume they span: 1 for orthogonal axes, 0 for
      // axes in one plane, which leave one component of the field undetermined.
      if (std::abs(A.determinant()) < 1e-9) {
        std::ostringstream det;
        det << std::setprecision(3) << A.determinant();
        throw Error(d_.speed_definitions[rows[2]].where,
                    "the axes of speeds '" + d_.speed_names[rows[0]] + "', '" + d_.speed_names[rows[1]] + "' and '" +
                        d_.speed_names[rows[2]] + "' lie in one plane (the determinant of the unit axes is " +
                        det.str() + "), so they do not determine the coordinate rates; give three independent axes");
      }
      // Coordinate axes (a signed permutation) already give the components' rows.
      if ((A.cwiseAbs().array() == 1).count() == 3) continue;
      const Eigen::Matrix3d A_inv = A.inverse();
      for (int r = 0; r < 3; ++r) {
        std::array<ex, 3> component{0, 0, 0};
        component[r] = 1;
        std::vector<ex> row;
        ex unused;
        rate_form_along(field, component, row, unused);
        for (std::size_t j = 0; j < nq; ++j) Y(rows[r], j) = row[j];
        for (int c = 0; c < 3; ++c) M_inv[rows[r]][rows[c]] = A_inv(r, c);
      }
    }
    return M_inv;
  }

  void kinematical_equations() {
    const std::size_t nq = out_.nq, nu = out_.nu;
    out_.W.assign(nq, std::vector<ex>(nu, 0));
    out_.X.assign(nq, 0);
    if (!d_.kinematics.empty()) {
      GiNaC::exmap zero_speeds;
      for (const auto& u : d_.speeds) zero_speeds[u] = 0;
      for (std::size_t i = 0; i < nq; ++i) {
        const model::Expr& k = d_.kinematics[i];
        for (std::size_t r = 0; r < nu; ++r) {
          ex w = k.value.diff(d_.speeds[r]);
          for (const auto& u : d_.speeds)
            if (w.has(u))
              throw Error(k.where, "kinematics of " + d_.coordinate_names[i] +
                                       "' must be linear in the speeds (q' = W u + X); it is not linear in '" +
                                       d_.speed_names[r] + "' in \"" + k.text + "\"");
          out_.W[i][r] = name(w, "W");
        }
        out_.X[i] = name(k.value.subs(zero_speeds), "X");
      }
      return;
    }
    if (d_.speeds.size() != nq)
      throw Error(
          Location{d_.file, 1, 1},
          "there are " + std::to_string(nu) + " speeds for " + std::to_string(nq) +
              " coordinates; with 'speeds:' definitions each coordinate needs one speed (use 'kinematics:' for more coordinates than speeds)");
    // u = Y q' + Z, then q' = Y^-1 (u - Z).
    GiNaC::matrix Y(nu, nq), Z(nu, 1);
    GiNaC::exmap zero_rates;
    for (const auto& r : rates_) zero_rates[r] = 0;
    for (std::size_t i = 0; i < nu; ++i) {
      const model::SpeedDefinition& s = d_.speed_definitions[i];
      std::vector<ex> row;
      ex z;
      if (s.type == model::SpeedDefinition::Type::expression) {
        row.resize(nq);
        for (std::size_t j = 0; j < nq; ++j) {
          row[j] = s.expr.value.diff(GiNaC::ex_to<GiNaC::symbol>(rates_[j]));
          for (const auto& r : rates_)
            if (row[j].has(r))
              throw Error(s.where, "speed '" + s.name + "' must be linear in the coordinate rates (u = Y q' + Z); \"" +
                                       s.expr.text + "\" is not linear in " + d_.coordinate_names[j] + "'");
        }
        z = s.expr.value.subs(zero_rates);
      } else {
        rate_form_along(measured_field(s), {s.axis[0], s.axis[1], s.axis[2]}, row, z);
      }
      for (std::size_t j = 0; j < nq; ++j) Y(i, j) = row[j];
      Z(i, 0) = z;
    }
    for (std::size_t i = 0; i < nu; ++i) {
      bool any = false;
      for (std::size_t j = 0; j < nq; ++j) any = any || !Y(i, j).is_zero();
      if (!any)
        throw Error(d_.speed_definitions[i].where,
                    "speed '" + d_.speed_names[i] +
                        "' does not involve any coordinate rate, so the speeds do not determine q'; define it "
                        "with the rate of a coordinate (as u = q') or as a motion variable of a moving frame or point");
    }
    const std::vector<std::vector<ex>> M_inv = unmix_motion_variables(Y);
    const GiNaC::matrix Y_inv = inverse(Y);
    for (std::size_t i = 0; i < nq; ++i) {
      ex x = 0;
      for (std::size_t r = 0; r < nu; ++r) {
        ex w = 0;
        for (std::size_t k = 0; k < nu; ++k)
          if (!M_inv[k][r].is_zero()) w += Y_inv(i, k) * M_inv[k][r];
        out_.W[i][r] = name(w, "W");
        x -= w * Z(r, 0);
      }
      out_.X[i] = name(x, "X");
    }
  }

  // The inverse of Y (u = Y q' + Z): by entries when Y is diagonal, else symbolically. (Inverting
  // Y's independent blocks one at a time made no difference to the derivation, but the later
  // normal() of `kanedyn equations` on the rigid-body example took 70 s instead of 12 s.)
  GiNaC::matrix inverse(const GiNaC::matrix& Y) {
    const std::size_t n = Y.rows();
    const Location speeds{d_.file, d_.speed_definitions[0].where.line, 0};
    const std::string singular =
        "the speed definitions do not determine the coordinate rates (the matrix Y in u = Y q' + Z is singular): "
        "check that no speed is a combination of the others";
    bool diagonal = true;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        if (i != j && !Y(i, j).is_zero()) diagonal = false;
    GiNaC::matrix Y_inv(n, n);
    if (diagonal) {
      for (std::size_t i = 0; i < n; ++i) {
        if (Y(i, i).is_zero()) throw Error(speeds, singular);
        Y_inv(i, i) = 1 / Y(i, i);
      }
      return Y_inv;
    }
    // Symbolic inverse on the inlined expressions (motion variables over composed rotations).
    GiNaC::matrix Yi(n, n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) Yi(i, j) = g_.inline_all(Y(i, j));
    if (Yi.determinant().normal().is_zero()) throw Error(speeds, singular);
    return Yi.inverse();
  }

  // Converts a rate-form field to speeds through q' = W u + X.
  LinearInSpeeds to_speeds(const LinearInSpeeds& f, const std::string& hint) {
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

  void to_speeds() {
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

  void constraints() {
    for (const auto& h : d_.constraints.holonomic) {
      const ex f = holonomic_function(d_, out_, h);
      out_.holonomic.push_back(f);
      std::vector<ex> row(out_.nq);
      for (std::size_t j = 0; j < out_.nq; ++j) row[j] = name(g_.diff(f, d_.coordinates[j]), "df");
      out_.holonomic_jacobian.push_back(row);
    }
    ConstraintRows rows = constraint_rows(d_, out_, d_.constraints);
    out_.C = std::move(rows.C);
    out_.c = std::move(rows.c);
    out_.constraint_names = std::move(rows.names);
  }
};

// The statement's direction as a unit vector in N components.
Vec3 unit_along(const model::Description& d, Derivation& der, const model::KinematicStatement& st) {
  const Vec3 e = to_inertial(d, der, st.along);
  return scale(e, 1 / GiNaC::sqrt(dot(e, e)));
}

// Row of velocity_zero: e . v, v the point's velocity or that of the body's material point there.
void velocity_zero_row(const model::Description& d, Derivation& der, const model::KinematicStatement& st,
                       ConstraintRows& rows) {
  symbolic::Graph& g = der.graph;
  const Vec3 e = unit_along(d, der, st);
  const PointKinematics& P = der.points[static_cast<std::size_t>(d.point_index(st.point))];
  LinearInSpeeds v = P.v_NP_N;
  if (!st.body.empty()) {
    const model::Body& b = d.bodies[static_cast<std::size_t>(d.body_index(st.body))];
    const PointKinematics& G = der.points[static_cast<std::size_t>(d.point_index(b.mass_center))];
    const LinearInSpeeds& w = der.frames[static_cast<std::size_t>(d.frame_index(b.frame))].w_NF_N;
    Vec3 rel;
    for (int i = 0; i < 3; ++i) rel[i] = g.name(P.p_NoP_N[i] - G.p_NoP_N[i], "rGP");
    for (std::size_t r = 0; r < der.nu; ++r) v.partial[r] = add(G.v_NP_N.partial[r], cross(w.partial[r], rel));
    v.remainder = add(G.v_NP_N.remainder, cross(w.remainder, rel));
  }
  std::vector<ex> row(der.nu);
  for (std::size_t r = 0; r < der.nu; ++r) row[r] = g.name(dot(v.partial[r], e), "C");
  rows.C.push_back(row);
  rows.c.push_back(g.name(dot(v.remainder, e), "c"));
}

}  // namespace

GiNaC::ex holonomic_function(const model::Description& d, Derivation& der, const model::Constraint& h) {
  if (!h.statement) return h.expr.value;
  const Vec3& p = der.points[static_cast<std::size_t>(d.point_index(h.statement->point))].p_NoP_N;
  return der.graph.name(dot(unit_along(d, der, *h.statement), p), "f");
}

Derivation derive(const model::Description& d) {
  Derivation out;
  Deriver(d, out).run();
  return out;
}

ConstraintRows constraint_rows(const model::Description& d, Derivation& der, const model::ConstraintSet& set) {
  ConstraintRows rows;
  symbolic::Graph& g = der.graph;
  for (const auto& h : set.holonomic) {
    // f' = df/dq (W u + X) + df/dt
    std::vector<ex> row(der.nu, 0);
    const ex f = holonomic_function(d, der, h);
    ex c = g.diff(f, d.time);
    for (std::size_t j = 0; j < der.nq; ++j) {
      const ex dfdq = g.diff(f, d.coordinates[j]);
      if (dfdq.is_zero()) continue;
      for (std::size_t r = 0; r < der.nu; ++r) row[r] += dfdq * der.W[j][r];
      c += dfdq * der.X[j];
    }
    for (auto& e : row) e = g.name(e, "C");
    rows.C.push_back(row);
    rows.c.push_back(g.name(c, "c"));
    rows.names.push_back(h.name);
  }
  GiNaC::exmap zero_speeds;
  for (const auto& u : d.speeds) zero_speeds[u] = 0;
  for (const auto& n : set.nonholonomic) {
    if (n.statement) {
      velocity_zero_row(d, der, *n.statement, rows);
      rows.names.push_back(n.name);
      continue;
    }
    std::vector<ex> row(der.nu);
    for (std::size_t r = 0; r < der.nu; ++r) {
      row[r] = n.expr.value.diff(d.speeds[r]);
      for (const auto& u : d.speeds)
        if (row[r].has(u))
          throw Error(n.expr.where, "nonholonomic constraint '" + n.name + "' must be linear in the speeds; \"" +
                                        n.expr.text + "\" is not linear in '" + d.speed_names[r] + "'");
      row[r] = g.name(row[r], "C");
    }
    rows.C.push_back(row);
    rows.c.push_back(g.name(n.expr.value.subs(zero_speeds), "c"));
    rows.names.push_back(n.name);
  }
  return rows;
}

Vec3 to_inertial(const model::Description& d, const Derivation& der, const model::Vector& v) {
  const Vec3 comps{v.components[0].value, v.components[1].value, v.components[2].value};
  if (v.frame.empty()) return comps;
  return mul(der.frames[d.frame_index(v.frame)].R_NF, comps);
}

}  // namespace kanedyn::kane
