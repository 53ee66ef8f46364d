// The kinematical equations q' = W u + X: as written under kinematics:, or by inverting the speeds'
// definitions u = Y q' + Z (expressions in the rates, or motion variables along axes).
#include "deriver.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstdint>
#include <iomanip>
#include <sstream>
#include <unordered_map>
#include <vector>

namespace kanedyn::kane::detail {

using GiNaC::ex;
using vec3::mul_transpose;

Deriver::MeasuredField Deriver::measured_field(const model::SpeedDefinition& s) const {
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
void Deriver::rate_form_along(const MeasuredField& m, const std::array<ex, 3>& axis, std::vector<ex>& Y_row, ex& Z) {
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
// constant mix A. Y^-1 = Y'^-1 M^-1 with M^-1 numeric, so that skewed axes cost the symbolic inverse
// no more than coordinate axes do (docs/performance.md, "Figures behind choices in the code").
// Returns M^-1 and replaces those rows of Y by Y'.
std::vector<std::vector<ex>> Deriver::unmix_motion_variables(GiNaC::matrix& Y) {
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
                      d_.speed_names[rows[2]] + "' lie in one plane (the determinant of the unit axes is " + det.str() +
                      "), so they do not determine the coordinate rates; give three independent axes");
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

void Deriver::kinematical_equations() {
  out_.W.assign(out_.nq, std::vector<ex>(out_.nu, 0));
  out_.X.assign(out_.nq, 0);
  if (!d_.kinematics.empty()) written_kinematics();
  else inverted_speed_definitions();
}

// q' = W u + X as written under kinematics:, which must be linear in the speeds.
void Deriver::written_kinematics() {
  const std::size_t nq = out_.nq, nu = out_.nu;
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
}

// The rows of u = Y q' + Z from the speeds' definitions: each linear in the rates and involving one.
void Deriver::speed_rows(GiNaC::matrix& Y, GiNaC::matrix& Z) {
  const std::size_t nq = out_.nq, nu = out_.nu;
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
}

// u = Y q' + Z, then q' = Y^-1 (u - Z), with Y^-1 = Y'^-1 M^-1 (unmix_motion_variables).
void Deriver::inverted_speed_definitions() {
  const std::size_t nq = out_.nq, nu = out_.nu;
  if (d_.speeds.size() != nq)
    throw Error(
        Location{d_.file, 1, 1},
        "there are " + std::to_string(nu) + " speeds for " + std::to_string(nq) +
            " coordinates; with 'speeds:' definitions each coordinate needs one speed (use 'kinematics:' for more coordinates than speeds)");
  GiNaC::matrix Y(nu, nq), Z(nu, 1);
  speed_rows(Y, Z);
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

namespace {
// The determinant of the rows rows[k..] of Y and the columns in `columns` (a bit mask, as many
// as those rows), expanded along row rows[k]; the minors of one set of rows are memoized by their
// columns. Zero entries and minors are skipped, so that a block-sparse Y costs its blocks.
ex minor(const GiNaC::matrix& Y, const std::vector<std::size_t>& rows, std::size_t k, std::uint64_t columns,
         std::unordered_map<std::uint64_t, ex>& memo) {
  if (k == rows.size()) return 1;
  if (auto it = memo.find(columns); it != memo.end()) return it->second;
  ex sum = 0;
  int sign = 1;
  for (std::size_t j = 0; j < Y.cols(); ++j) {
    if (!(columns >> j & 1)) continue;
    if (!Y(rows[k], j).is_zero()) {
      const ex m = minor(Y, rows, k + 1, columns & ~(std::uint64_t{1} << j), memo);
      if (!m.is_zero()) sum += sign * Y(rows[k], j) * m;
    }
    sign = -sign;
  }
  return memo.emplace(columns, sum).first->second;
}
}  // namespace

// The inverse of Y (u = Y q' + Z): by entries when Y is diagonal, else as adj(Y) / det(Y) by
// cofactors. GiNaC's inverse (every algorithm of matrix::solve) simplifies with normal(), whose
// result takes different forms from run to run (the order of its variables follows hashes of
// addresses: docs/reliability.md), e.g. a denominator factored in one run and expanded in the
// next, and the kinematical equations' numbers followed. The cofactors are sums of products of
// Y's entries, the same expressions every run.
GiNaC::matrix Deriver::inverse(const GiNaC::matrix& Y) {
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
  if (n > 63) throw Error(speeds, "more than 63 speed definitions mixing coordinate rates");
  const std::uint64_t all = (std::uint64_t{1} << n) - 1;
  std::vector<std::size_t> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i] = i;
  std::unordered_map<std::uint64_t, ex> memo;
  const ex det = minor(Y, rows, 0, all, memo);
  // Zero as a function of the coordinates (normal() decides that alike in every run).
  if (g_.inline_all(det).normal().is_zero()) throw Error(speeds, singular);
  const ex named = name(det, "detY");
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> others;
    for (std::size_t r = 0; r < n; ++r)
      if (r != i) others.push_back(r);
    memo.clear();
    for (std::size_t j = 0; j < n; ++j) {
      const ex m = minor(Y, others, 0, all & ~(std::uint64_t{1} << j), memo);
      if (!m.is_zero()) Y_inv(j, i) = ((i + j) % 2 ? -m : m) / named;
    }
  }
  return Y_inv;
}

}  // namespace kanedyn::kane::detail
