#include "kanedyn/dynamics/generalized_forces.hpp"

#include "kanedyn/symbolic/vec3.hpp"

namespace kanedyn::dynamics {

using GiNaC::ex;
using kane::Vec3;

namespace {

using namespace symbolic::vec3;

class ForceDeriver {
 public:
  ForceDeriver(const model::Description& d, kane::Derivation& der) : d_(d), der_(der), g_(der.graph), D(d, der) {}

  Vec3 name(const Vec3& v, const std::string& hint) {
    return {g_.name(v[0], hint), g_.name(v[1], hint), g_.name(v[2], hint)};
  }

  // The full field sum_r partial_r u_r + remainder, named per component.
  Vec3 value(const kane::LinearInSpeeds& f, const std::string& hint) {
    Vec3 v = f.remainder;
    for (std::size_t r = 0; r < der_.nu; ++r)
      for (int i = 0; i < 3; ++i) v[i] += f.partial[r][i] * d_.speeds[r];
    return name(v, hint);
  }

  GeneralizedForces run() {
    GeneralizedForces out;
    out.F.assign(der_.nu, 0);
    out.L.assign(der_.nu, 0);
    out.V = 0;
    out.g_N = zero3();
    std::vector<ex> F_gravity(der_.nu, 0);
    inertia(out);
    loads(out, F_gravity);
    out.F_without_gravity = out.F;
    for (std::size_t r = 0; r < der_.nu; ++r) {
      out.F[r] = g_.name(out.F[r] + F_gravity[r], "F");
      out.F_without_gravity[r] = g_.name(out.F_without_gravity[r], "F");
    }
    for (auto& e : out.L) e = g_.name(e, "L");
    out.V = g_.name(out.V, "V");
    return out;
  }

 private:
  const model::Description& d_;
  kane::Derivation& der_;
  symbolic::Graph& g_;
  TimeDerivative D;

  const kane::LinearInSpeeds& velocity(const std::string& point) { return der_.points[d_.point_index(point)].v_NP_N; }

  // Velocity-dependent accelerations (u' = 0) of every frame and point, frame on parent and point
  // on point as the derivation built the velocities (the forward pass of Newton-Euler): a few
  // named terms each. L then costs O(N^2) for an N-link chain (its dot products with the
  // partials), where differentiating every point's full velocity cost O(N^3).
  std::vector<Vec3> w_N_, alpha_N_;  // per frame: angular velocity and its remainder, N components
  std::vector<Vec3> a_N_;            // per point: acceleration remainder, N components

  Vec3 derivative(const Vec3& v) { return {D(v[0]), D(v[1]), D(v[2])}; }

  void accelerations() {
    const std::size_t nf = d_.frames.size(), np = d_.points.size();
    w_N_.assign(nf, zero3());
    alpha_N_.assign(nf, zero3());
    a_N_.assign(np, zero3());
    for (std::size_t f = 1; f < nf; ++f) {
      const auto p = static_cast<std::size_t>(d_.frame_index(d_.frames[f].parent));
      const kane::LinearInSpeeds& local = der_.frames[f].w_PF_P;
      Vec3 w_PF_P = local.remainder;
      for (std::size_t j = 0; j < der_.nq; ++j)
        for (int i = 0; i < 3; ++i) w_PF_P[i] += local.partial[j][i] * D.qdot(j);
      w_PF_P = name(w_PF_P, "wrel");
      const Mat3& R_NP = der_.frames[p].R_NF;
      const Vec3 w_PF_N = name(mul(R_NP, w_PF_P), "wrel");
      w_N_[f] = name(add(w_N_[p], w_PF_N), "wF");
      // d/dt (R_NP w_PF_P) = w_NP x (R_NP w_PF_P) + R_NP w_PF_P'
      alpha_N_[f] = name(add(add(alpha_N_[p], cross(w_N_[p], w_PF_N)), mul(R_NP, derivative(w_PF_P))), "alF");
    }
    for (std::size_t k = 0; k < np; ++k) {
      const model::Point& pt = d_.points[k];
      const auto& c = pt.position.components;
      if (pt.from.empty() && c[0].value.is_zero() && c[1].value.is_zero() && c[2].value.is_zero()) continue;
      const auto fi =
          pt.position.frame.empty() ? std::size_t{0} : static_cast<std::size_t>(d_.frame_index(pt.position.frame));
      const Mat3& R = der_.frames[fi].R_NF;
      const Vec3 r_F{c[0].value, c[1].value, c[2].value};
      const Vec3 r_N = name(mul(R, r_F), "rP");
      const Vec3 dr_F = derivative(r_F);
      const Vec3 Rdr = name(mul(R, dr_F), "drP");
      const Vec3& w = w_N_[fi];
      const Vec3 a0 = pt.from.empty() ? zero3() : a_N_[static_cast<std::size_t>(d_.point_index(pt.from))];
      // v_P = v_O + w x r + R r_F'  =>  a_P = a_O + alpha x r + w x (w x r) + 2 w x R r_F' + R r_F''
      const Vec3 wxr = name(cross(w, r_N), "wxr");
      const Vec3 a = add(add(add(a0, cross(alpha_N_[fi], r_N)), cross(w, wxr)), scale(cross(w, Rdr), 2));
      a_N_[k] = name(add(a, mul(R, derivative(dr_F))), "aP");
    }
  }

  // L_r = m v_r . a_rem (+ w_r . (I alpha_rem + w x I w) for bodies), a_rem the acceleration at u' = 0.
  void inertia(GeneralizedForces& out) {
    accelerations();
    auto translation = [&](const std::string& point, const ex& m) {
      const auto k = static_cast<std::size_t>(d_.point_index(point));
      const kane::LinearInSpeeds& v = der_.points[k].v_NP_N;
      for (std::size_t r = 0; r < der_.nu; ++r) out.L[r] += m * dot(v.partial[r], a_N_[k]);
    };
    for (const auto& p : d_.particles) translation(p.point, p.mass.value);
    for (std::size_t b = 0; b < d_.bodies.size(); ++b) {
      const model::Body& body = d_.bodies[b];
      translation(body.mass_center, body.mass.value);
      const auto f = static_cast<std::size_t>(d_.frame_index(body.frame));
      const Mat3& R_NB = der_.frames[f].R_NF;
      // In B components: d/dt (R_NB^T w_N) = R_NB^T alpha_N (the w x w term vanishes).
      const Vec3 wv = name(mul_transpose(R_NB, w_N_[f]), "wB");
      const Vec3 alpha = name(mul_transpose(R_NB, alpha_N_[f]), "alB");
      const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
      auto times_I = [&](const Vec3& x) -> Vec3 {
        return {I[0].value * x[0] + I[3].value * x[1] + I[5].value * x[2],
                I[3].value * x[0] + I[1].value * x[1] + I[4].value * x[2],
                I[5].value * x[0] + I[4].value * x[1] + I[2].value * x[2]};
      };
      const Vec3 Iw = name(times_I(wv), "IwB");
      const Vec3 Ia = times_I(alpha), gyro = cross(wv, Iw);
      const Vec3 M = name({Ia[0] + gyro[0], Ia[1] + gyro[1], Ia[2] + gyro[2]}, "MB");
      const kane::LinearInSpeeds& w = der_.bodies[b].w_NB_B;
      for (std::size_t r = 0; r < der_.nu; ++r) out.L[r] += dot(w.partial[r], M);
    }
  }

  void add_force(std::vector<ex>& F, const std::string& point, const Vec3& f) {
    const kane::LinearInSpeeds& v = velocity(point);
    for (std::size_t r = 0; r < der_.nu; ++r) F[r] += dot(v.partial[r], f);
  }

  // Gravity's generalized forces into F_gravity, the other loads' into out.F.
  void loads(GeneralizedForces& out, std::vector<ex>& F_gravity) {
    const model::Loads& l = d_.loads;
    if (l.gravity) {
      const Vec3 g = kane::to_inertial(d_, der_, *l.gravity);
      out.g_N = g;
      auto weight = [&](const std::string& point, const ex& m) {
        add_force(F_gravity, point, {m * g[0], m * g[1], m * g[2]});
        out.V -= m * dot(g, der_.points[d_.point_index(point)].p_NoP_N);
      };
      for (const auto& p : d_.particles) weight(p.point, p.mass.value);
      for (const auto& b : d_.bodies) weight(b.mass_center, b.mass.value);
    }
    for (const auto& f : l.forces) add_force(out.F, f.point, name(kane::to_inertial(d_, der_, f.force), "f"));
    for (const auto& t : l.torques) {
      const Vec3 T = name(kane::to_inertial(d_, der_, t.torque), "T");
      const auto& w = der_.frames[d_.frame_index(d_.bodies[d_.body_index(t.body)].frame)].w_NF_N;
      for (std::size_t r = 0; r < der_.nu; ++r) out.F[r] += dot(w.partial[r], T);
    }
    for (const auto& s : l.springs) {
      const Vec3& pa = der_.points[d_.point_index(s.point_a)].p_NoP_N;
      const Vec3& pb = der_.points[d_.point_index(s.point_b)].p_NoP_N;
      const Vec3 r = name({pb[0] - pa[0], pb[1] - pa[1], pb[2] - pa[2]}, "rS");
      const ex len = g_.name(GiNaC::sqrt(dot(r, r)), "lS");
      const Vec3 e = name({r[0] / len, r[1] / len, r[2] / len}, "eS");
      const Vec3 va = value(velocity(s.point_a), "vS"), vb = value(velocity(s.point_b), "vS");
      const ex rate = dot(e, {vb[0] - va[0], vb[1] - va[1], vb[2] - va[2]});
      const ex stretch = len - s.length.value;
      // Tension pulls A towards B and B towards A.
      const ex tension = g_.name(s.stiffness.value * stretch + s.damping.value * rate, "tS");
      add_force(out.F, s.point_a, {tension * e[0], tension * e[1], tension * e[2]});
      add_force(out.F, s.point_b, {-tension * e[0], -tension * e[1], -tension * e[2]});
      out.V += s.stiffness.value * stretch * stretch / 2;
    }
  }
};

}  // namespace

TimeDerivative::TimeDerivative(const model::Description& d, kane::Derivation& der) : d_(d), der_(der) {
  for (std::size_t j = 0; j < der.nq; ++j) {
    ex qd = der.X[j];
    for (std::size_t r = 0; r < der.nu; ++r) qd += der.W[j][r] * d.speeds[r];
    qdot_.push_back(der.graph.name(qd, "qd"));
  }
}

ex TimeDerivative::operator()(const ex& e) {
  symbolic::Graph& g = der_.graph;
  ex r = g.diff(e, d_.time);
  for (std::size_t j = 0; j < der_.nq; ++j)
    if (g.depends_on(e, d_.coordinates[j])) r += g.diff(e, d_.coordinates[j]) * qdot_[j];
  return r;
}

GeneralizedForces derive_generalized_forces(const model::Description& d, kane::Derivation& der) {
  return ForceDeriver(d, der).run();
}

}  // namespace kanedyn::dynamics
