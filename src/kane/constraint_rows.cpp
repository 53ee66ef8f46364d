// Constraint rows of the derivation: the holonomic functions f(q, t) (expressions, or position_zero
// statements e . p), their Jacobians, and the velocity-form rows C u + c = 0 of any constraint set
// (holonomic ones differentiated, nonholonomic ones and velocity_zero statements as they are).
#include "deriver.hpp"

namespace kanedyn::kane {
namespace {

using GiNaC::ex;
using vec3::add;
using vec3::cross;
using vec3::dot;
using vec3::mul;
using vec3::scale;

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

namespace detail {

void Deriver::constraints() {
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

}  // namespace detail

GiNaC::ex holonomic_function(const model::Description& d, Derivation& der, const model::Constraint& h) {
  if (!h.statement) return h.expr.value;
  const Vec3& p = der.points[static_cast<std::size_t>(d.point_index(h.statement->point))].p_NoP_N;
  return der.graph.name(dot(unit_along(d, der, *h.statement), p), "f");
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
