#include "kanedyn/dynamics/generalized_forces.hpp"

namespace kanedyn::dynamics {

using GiNaC::ex;
using kane::Vec3;

namespace {

ex dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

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
    inertia(out);
    loads(out);
    for (auto& e : out.F) e = g_.name(e, "F");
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

  // L_r = m v_r . a_rem (+ w_r . (I alpha_rem + w x I w) for bodies), a_rem the acceleration at u' = 0.
  void inertia(GeneralizedForces& out) {
    auto translation = [&](const std::string& point, const ex& m) {
      const kane::LinearInSpeeds& v = velocity(point);
      const Vec3 vv = value(v, "vP");
      const Vec3 a = name({D(vv[0]), D(vv[1]), D(vv[2])}, "aP");
      for (std::size_t r = 0; r < der_.nu; ++r) out.L[r] += m * dot(v.partial[r], a);
    };
    for (const auto& p : d_.particles) translation(p.point, p.mass.value);
    for (std::size_t b = 0; b < d_.bodies.size(); ++b) {
      const model::Body& body = d_.bodies[b];
      translation(body.mass_center, body.mass.value);
      const kane::LinearInSpeeds& w = der_.bodies[b].w_NB_B;
      const Vec3 wv = value(w, "wB");
      const Vec3 alpha = name({D(wv[0]), D(wv[1]), D(wv[2])}, "alB");
      const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
      auto times_I = [&](const Vec3& x) -> Vec3 {
        return {I[0].value * x[0] + I[3].value * x[1] + I[5].value * x[2],
                I[3].value * x[0] + I[1].value * x[1] + I[4].value * x[2],
                I[5].value * x[0] + I[4].value * x[1] + I[2].value * x[2]};
      };
      const Vec3 Iw = name(times_I(wv), "IwB");
      const Vec3 Ia = times_I(alpha), gyro = cross(wv, Iw);
      const Vec3 M = name({Ia[0] + gyro[0], Ia[1] + gyro[1], Ia[2] + gyro[2]}, "MB");
      for (std::size_t r = 0; r < der_.nu; ++r) out.L[r] += dot(w.partial[r], M);
    }
  }

  void add_force(GeneralizedForces& out, const std::string& point, const Vec3& f) {
    const kane::LinearInSpeeds& v = velocity(point);
    for (std::size_t r = 0; r < der_.nu; ++r) out.F[r] += dot(v.partial[r], f);
  }

  void loads(GeneralizedForces& out) {
    const model::Loads& l = d_.loads;
    if (l.gravity) {
      const Vec3 g = kane::to_inertial(d_, der_, *l.gravity);
      auto weight = [&](const std::string& point, const ex& m) {
        add_force(out, point, {m * g[0], m * g[1], m * g[2]});
        out.V -= m * dot(g, der_.points[d_.point_index(point)].p_NoP_N);
      };
      for (const auto& p : d_.particles) weight(p.point, p.mass.value);
      for (const auto& b : d_.bodies) weight(b.mass_center, b.mass.value);
    }
    for (const auto& f : l.forces) add_force(out, f.point, name(kane::to_inertial(d_, der_, f.force), "f"));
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
      add_force(out, s.point_a, {tension * e[0], tension * e[1], tension * e[2]});
      add_force(out, s.point_b, {-tension * e[0], -tension * e[1], -tension * e[2]});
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
