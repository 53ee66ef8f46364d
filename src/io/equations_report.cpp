#include "kanedyn/io/equations_report.hpp"

#include "kanedyn/api/symbolic_model.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/io/escape.hpp"
#include "kanedyn/model/description.hpp"

#include <sstream>

namespace kanedyn::io {

using GiNaC::ex;

namespace {
// Beyond this many speeds the symbolic Q and A would be pages of output; they are evaluated
// numerically anyway (System), so the report says so instead.
constexpr std::size_t kMaxSymbolicSize = 8;

std::string render(const ex& e, EquationStyle style) {
  std::ostringstream os;
  if (style == EquationStyle::latex) os << GiNaC::latex;
  os << e;
  return os.str();
}
}  // namespace

ex tidy(const kane::Derivation& derivation, const ex& e) {
  ex r = derivation.graph.inline_all(e).expand();
  r = r.subs(GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2) == 1 - GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2),
             GiNaC::subs_options::algebraic)
          .expand();
  return r.normal();
}

namespace {
// One block of the report in either style: a title line, then `lhs = rhs` lines (an align*
// environment in LaTeX).
struct Blocks {
  std::ostream& os;
  EquationStyle style;
  bool tex = style == EquationStyle::latex;
  std::string eq = tex ? " &= " : " = ";
  std::string end = tex ? " \\\\\n" : "\n";

  void begin(const std::string& title) const {
    os << (tex ? "% " : "") << title << "\n";
    if (tex) os << "\\begin{align*}\n";
  }
  void finish() const { os << (tex ? "\\end{align*}\n\n" : "\n"); }
  std::string comment() const { return tex ? "% " : ""; }
};

void print_header(const Blocks& out, const kane::System& s) {
  // printable(): a line break in the free-text name would start a LaTeX line (\write18 runs a
  // command under -shell-escape) and control bytes would reach the terminal.
  out.os << out.comment() << printable(s.description().name) << "\n"
         << out.comment() << s.nq() << " coordinates, " << s.nu() << " speeds, " << s.num_constraints()
         << " constraints (" << s.num_holonomic() << " holonomic), " << s.nu() - s.num_constraints()
         << " degrees of freedom\n\n";
}

void print_kinematical_equations(const Blocks& out, const kane::System& s, const kane::Derivation& der) {
  const auto& d = s.description();
  out.begin("Kinematical equations q' = W u + X");
  for (std::size_t i = 0; i < s.nq(); ++i) {
    ex rhs = der.X[i];
    for (std::size_t r = 0; r < s.nu(); ++r) rhs += der.W[i][r] * d.speeds[r];
    out.os << "  " << render(d.rates[i], out.style) << out.eq << render(tidy(der, rhs), out.style) << out.end;
  }
  out.finish();
}

bool vanishes(const kane::Vec3& v) { return v[0].is_zero() && v[1].is_zero() && v[2].is_zero(); }

void print_partial_velocities(const Blocks& out, const kane::System& s, const kane::Derivation& der) {
  const auto& d = s.description();
  const bool tex = out.tex;
  out.begin("Holonomic partial velocities v_r (N components) of particles and mass centers");
  auto vec = [&](const kane::Vec3& v) {
    std::string text = tex ? "\\left(" : "[";
    for (int i = 0; i < 3; ++i) text += (i ? ", " : "") + render(tidy(der, v[i]), out.style);
    return text + (tex ? "\\right)" : "]");
  };
  std::vector<std::size_t> massive;
  for (const auto& p : d.particles) massive.push_back(static_cast<std::size_t>(d.point_index(p.point)));
  for (const auto& b : d.bodies) massive.push_back(static_cast<std::size_t>(d.point_index(b.mass_center)));
  for (std::size_t k : massive) {
    const auto& v = der.points[k].v_NP_N;
    for (std::size_t r = 0; r < s.nu(); ++r) {
      if (vanishes(v.partial[r])) continue;
      out.os << "  "
             << (tex ? "v_{" + std::to_string(r + 1) + "}^{" + d.points[k].name + "}"
                     : "v_" + d.speed_names[r] + "(" + d.points[k].name + ")")
             << out.eq << vec(v.partial[r]) << out.end;
    }
  }
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const auto& w = der.bodies[b].w_NB_B;
    for (std::size_t r = 0; r < s.nu(); ++r) {
      if (vanishes(w.partial[r])) continue;
      out.os << "  "
             << (tex ? "\\omega_{" + std::to_string(r + 1) + "}^{" + d.bodies[b].name + "}"
                     : "w_" + d.speed_names[r] + "(" + d.bodies[b].name + ", body components)")
             << out.eq << vec(w.partial[r]) << out.end;
    }
  }
  out.finish();
}

// Q_rc = sum over particles m v_r . v_c + sum over bodies (m v_r . v_c + w_r . I w_c), tidied.
ex mass_matrix_entry(const model::Description& d, const kane::Derivation& der, std::size_t r, std::size_t c) {
  auto dot = [](const kane::Vec3& a, const kane::Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; };
  ex q = 0;
  for (const auto& p : d.particles) {
    const auto& v = der.points[d.point_index(p.point)].v_NP_N.partial;
    q += p.mass.value * dot(v[r], v[c]);
  }
  for (std::size_t b = 0; b < d.bodies.size(); ++b) {
    const auto& body = d.bodies[b];
    const auto& v = der.points[d.point_index(body.mass_center)].v_NP_N.partial;
    const auto& w = der.bodies[b].w_NB_B.partial;
    const auto& I = body.inertia;
    const kane::Vec3 Iw{I[0].value * w[c][0] + I[3].value * w[c][1] + I[5].value * w[c][2],
                        I[3].value * w[c][0] + I[1].value * w[c][1] + I[4].value * w[c][2],
                        I[5].value * w[c][0] + I[4].value * w[c][1] + I[2].value * w[c][2]};
    q += body.mass.value * dot(v[r], v[c]) + dot(w[r], Iw);
  }
  return tidy(der, q);
}

void print_mass_matrix(const Blocks& out, const kane::System& s, const kane::Derivation& der) {
  const auto& d = s.description();
  if (s.nu() > kMaxSymbolicSize) {
    out.os << out.comment() << "Q: " << s.nu() << " x " << s.nu()
           << ", assembled numerically from the compiled partial velocities\n\n";
    return;
  }
  out.begin("Generalized mass matrix Q (F* = -Q u' - L; P(u2) - P(u1) = Q (u2 - u1), Eq. 27)");
  for (std::size_t r = 0; r < s.nu(); ++r)
    for (std::size_t c = r; c < s.nu(); ++c) {
      const ex q = mass_matrix_entry(d, der, r, c);
      if (q.is_zero()) continue;
      out.os << "  "
             << (out.tex ? "Q_{" + std::to_string(r + 1) + std::to_string(c + 1) + "}"
                         : "Q[" + d.speed_names[r] + "," + d.speed_names[c] + "]")
             << out.eq << render(q, out.style) << out.end;
    }
  out.finish();
}

void print_constraint_rows(const Blocks& out, const kane::System& s, const kane::Derivation& der) {
  const auto& d = s.description();
  out.begin("Constraints, velocity form C u + c = 0 (holonomic ones differentiated)");
  for (std::size_t i = 0; i < s.num_constraints(); ++i) {
    ex row = der.c[i];
    for (std::size_t r = 0; r < s.nu(); ++r) row += der.C[i][r] * d.speeds[r];
    out.os << "  " << (out.tex ? "\\text{" + latex_text(der.constraint_names[i]) + "}" : der.constraint_names[i])
           << ":  " << render(der.graph.inline_all(row), out.style) << (out.tex ? " &= 0" : " = 0") << out.end;
  }
  out.finish();
}

// u_D = A u_I + B from C_D u_D + C_I u_I + c = 0, solved symbolically while it stays small.
void print_constraint_matrices(const Blocks& out, const kane::System& s, const kane::Derivation& der) {
  const auto& d = s.description();
  const bool tex = out.tex;
  const std::size_t m = s.num_constraints();
  if (m > 4 || s.nu() > kMaxSymbolicSize) {
    out.os << out.comment() << "A, B: evaluated numerically (u_D = A u_I + B, " << m << " dependent speeds)\n";
    return;
  }
  GiNaC::matrix CD(m, m), CI(m, s.nu() - m), c(m, 1);
  for (std::size_t i = 0; i < m; ++i) {
    for (std::size_t k = 0; k < m; ++k) CD(i, k) = der.graph.inline_all(der.C[i][s.dependent()[k]]);
    for (std::size_t k = 0; k < s.independent().size(); ++k)
      CI(i, k) = der.graph.inline_all(der.C[i][s.independent()[k]]);
    c(i, 0) = -der.graph.inline_all(der.c[i]);
  }
  const ex det = CD.determinant();
  if (det.normal().is_zero()) {
    out.os << "  (the constraints cannot be solved for the dependent speeds anywhere: det C_D = 0)\n";
    return;
  }
  const GiNaC::matrix CDinv = CD.inverse();
  const GiNaC::matrix A = CDinv.mul(CI).mul_scalar(-1);
  const GiNaC::matrix B = CDinv.mul(c);
  out.begin("Constraint matrices of Eq. (17): u_D = A u_I + B");
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t k = 0; k < s.independent().size(); ++k)
      out.os << "  "
             << (tex ? "A_{" + std::to_string(i + 1) + std::to_string(k + 1) + "}"
                     : "A[" + d.speed_names[s.dependent()[i]] + "," + d.speed_names[s.independent()[k]] + "]")
             << out.eq << render(A(i, k).normal(), out.style) << out.end;
  for (std::size_t i = 0; i < m; ++i)
    out.os << "  " << (tex ? "B_{" + std::to_string(i + 1) + "}" : "B[" + d.speed_names[s.dependent()[i]] + "]")
           << out.eq << render(B(i, 0).normal(), out.style) << out.end;
  out.finish();
  out.os
      << out.comment()
      << "Impulse relations (Eq. 29-32): T = [A1; A2 Q], A1 = [-A I], A2 = [I A^T], E = [A1 u(t1); A2 (Q u(t1) + I)]\n";
}

// Kinematics, partial velocities, Q and the constraint matrices (the impulse relations' terms).
void print_engine_quantities(std::ostream& os, const CompiledModel& compiled, EquationStyle style) {
  const kane::System& s = compiled.system();
  const auto& der = compiled.symbolic().derivation;
  const Blocks out{os, style};
  print_header(out, s);
  print_kinematical_equations(out, s, der);
  print_partial_velocities(out, s, der);
  print_mass_matrix(out, s, der);
  if (s.num_constraints() == 0) return;
  print_constraint_rows(out, s, der);
  print_constraint_matrices(out, s, der);
}
}  // namespace

// Continuous motion: F from the loads, L of F* = -Q u' - L, and the nonminimal equations.
static void print_dynamics(std::ostream& os, const CompiledModel& compiled, EquationStyle style,
                           std::ostream* progress) {
  const kane::System& s = compiled.system();
  const auto& d = s.description();
  const bool tex = style == EquationStyle::latex;
  const std::string c = tex ? "% " : "";
  os << "\n"
     << c << "Equations of motion (nonminimal form): [A1; A2 Q] u' = [B' - A1' u; A2 (F - L)], q' = W u + X\n"
     << c << "  F* = -Q u' - L (generalized inertia forces); F: generalized active forces of the loads\n";
  if (s.num_constraints() > 0)
    os << c
       << "  B' - A1' u = -C_D^-1 g on the constraint manifold, g = C' u + c' (the constraints differentiated once more)\n";
  if (s.nu() > kMaxSymbolicSize) {
    os << c << "  F, L: " << s.nu() << " each, evaluated from compiled intermediates\n";
    return;
  }
  // The compiled equations' forces when there are some; otherwise derived here, for printing only.
  kane::Derivation der =
      compiled.symbolic().dynamics ? compiled.symbolic().dynamics->derivation : compiled.symbolic().derivation;
  const dynamics::GeneralizedForces f =
      compiled.symbolic().dynamics ? compiled.symbolic().dynamics->forces : dynamics::derive_generalized_forces(d, der);
  auto show = [&](const ex& e) { return render(der.graph.inline_all(e).expand().normal(), style); };
  const std::string eq = tex ? " &= " : " = ";
  const std::string end = tex ? " \\\\\n" : "\n";
  for (const auto* part : {&f.F, &f.L}) {
    const bool is_F = part == &f.F;
    os << "\n"
       << c << (is_F ? "Generalized active forces F_r" : "Inertia remainder L_r (F*_r = -(Q u')_r - L_r)") << "\n";
    if (tex) os << "\\begin{align*}\n";
    for (std::size_t r = 0; r < s.nu(); ++r) {
      if (progress)
        *progress << "\rkanedyn equations: simplifying " << (is_F ? "F" : "L") << " " << r + 1 << "/" << s.nu()
                  << std::flush;
      os << "  " << (is_F ? "F" : "L") << (tex ? "_{" + std::to_string(r + 1) + "}" : "[" + d.speed_names[r] + "]")
         << eq << show((*part)[r]) << end;
    }
    if (tex) os << "\\end{align*}\n";
  }
  if (!f.V.is_zero()) os << "\n" << c << "Potential energy (gravity, springs): V = " << show(f.V) << "\n";
}

void print_equations(std::ostream& os, const CompiledModel& compiled, EquationStyle style, std::ostream* progress) {
  print_engine_quantities(os, compiled, style);
  print_dynamics(os, compiled, style, progress);
  if (progress) *progress << "\r\033[K" << std::flush;  // the progress line erased
}

}  // namespace kanedyn::io
