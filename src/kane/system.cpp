#include "kanedyn/kane/system.hpp"

#include "kanedyn/error.hpp"
#include "kanedyn/kane/mass_matrix.hpp"

#include "kanedyn/model/description.hpp"
#include "kanedyn/model/validate.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kanedyn::kane {

KinematicsWorkspace::KinematicsWorkspace(const System& s)
    : inputs(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.num_tape_inputs()))),
      kin_slots(s.kinematic_tape().make_slots()),
      hol_slots(s.holonomic_tape().make_slots()),
      kin(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.kinematic_size()))),
      hol(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.holonomic_tape().num_outputs()))),
      Q(Eigen::MatrixXd::Zero(s.nu(), s.nu())),
      F_s(Eigen::MatrixXd::Zero(s.num_holonomic(), s.num_holonomic())),
      F_s_lu(s.num_holonomic()),
      f(Eigen::VectorXd::Zero(s.num_holonomic())),
      dq(Eigen::VectorXd::Zero(s.num_holonomic())),
      q_trial(Eigen::VectorXd::Zero(s.nq())),
      state_slots(s.state_tape().make_slots()),
      state_out(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.state_tape().num_outputs()))),
      set_mass(Eigen::VectorXd::Zero(s.nu())),
      set_center(Eigen::Matrix3Xd::Zero(3, s.nu())),
      set_inertia(Eigen::MatrixXd::Zero(3, 3 * s.nu())) {
  constraints.resize(static_cast<Eigen::Index>(s.num_constraints()), static_cast<Eigen::Index>(s.nu()));
  for (const KinematicalBlock& b : s.kinematical_blocks()) {
    const auto n = static_cast<Eigen::Index>(b.coordinates.size());
    W_blocks.push_back(Eigen::MatrixXd::Zero(n, n));
    W_lus.emplace_back(n);
  }
  // The tapes' constant outputs, once: evaluations then write only the varying ones.
  const std::span<const double> in{inputs.data(), static_cast<std::size_t>(inputs.size())};
  s.kinematic_tape().evaluate(in, kin_slots, {kin.data(), static_cast<std::size_t>(kin.size())});
  s.holonomic_tape().evaluate(in, hol_slots, {hol.data(), static_cast<std::size_t>(hol.size())});
}

void PartitionScratch::resize(Eigen::Index m, Eigen::Index nu) {
  C_D = Eigen::MatrixXd::Zero(m, m);
  C_I = Eigen::MatrixXd::Zero(m, nu - m);
  A = Eigen::MatrixXd::Zero(m, nu - m);
  B = Eigen::VectorXd::Zero(m);
  lu = DenseLU(m);
}

void load_inputs(const System& s, KinematicsWorkspace& ws, const State& st) {
  const auto nq = static_cast<Eigen::Index>(s.nq());
  ws.inputs.head(nq) = st.q;
  ws.inputs[nq] = st.t;
  ws.inputs.tail(st.parameters.size()) = st.parameters;
}

void evaluate_kinematics(const System& s, KinematicsWorkspace& ws, const State& st) {
  load_inputs(s, ws, st);
  s.kinematic_tape().evaluate_varying({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.kin_slots,
                                      {ws.kin.data(), static_cast<std::size_t>(ws.kin.size())});
}

using Eigen::Index;
Eigen::Map<const Eigen::MatrixXd> W(const System& s, const KinematicsWorkspace& ws) {
  return {ws.kin.data() + s.W_offset(), static_cast<Index>(s.nq()), static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::VectorXd> X(const System& s, const KinematicsWorkspace& ws) {
  return {ws.kin.data() + s.X_offset(), static_cast<Index>(s.nq())};
}
Eigen::Map<const Eigen::MatrixXd> C(const System& s, const KinematicsWorkspace& ws) {
  return {ws.kin.data() + s.C_offset(), static_cast<Index>(s.num_constraints()), static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::VectorXd> c(const System& s, const KinematicsWorkspace& ws) {
  return {ws.kin.data() + s.c_offset(), static_cast<Index>(s.num_constraints())};
}
Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> J(const System& s, const KinematicsWorkspace& ws,
                                                             std::size_t point) {
  return {ws.kin.data() + s.points()[point].J, 3, static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::Vector3d> v_t(const System& s, const KinematicsWorkspace& ws, std::size_t point) {
  return Eigen::Map<const Eigen::Vector3d>(ws.kin.data() + s.points()[point].v_t);
}

namespace {

using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;

// m (|d|^2 1 - d d^T): the inertia of a point mass m at offset d.
Mat3d point_inertia(double m, const Vec3d& d) { return m * (d.squaredNorm() * Mat3d::Identity() - d * d.transpose()); }

// Featherstone's composite-rigid-body recursion on the speeds' nested sets (System's
// CompositeLayout): each set's mass, mass center and central inertia from the leaves in, then
// Q_jk = w_j . (I_k w_k + (g_k - c_j) x m_k w_k x (g_k - c_k)) for k and each speed j whose set
// contains k's (the angular momentum about j's pivot of k's set turning about its own axis).
}  // namespace

// Inertias are kept about the sets' mass centers, so no entry is a difference of large terms.
std::vector<std::size_t> independent_speeds(const std::vector<std::size_t>& dependent, std::size_t nu) {
  std::vector<std::size_t> out;
  for (std::size_t r = 0; r < nu; ++r)
    if (std::find(dependent.begin(), dependent.end(), r) == dependent.end()) out.push_back(r);
  return out;
}

std::string first_nonfinite_entry(const System& s, const Eigen::MatrixXd& Q) {
  const auto& names = s.description().speed_names;
  for (Eigen::Index j = 0; j < Q.cols(); ++j)
    for (Eigen::Index i = 0; i < Q.rows(); ++i)
      if (!std::isfinite(Q(i, j))) {
        std::ostringstream os;
        os << "Q[" << names[static_cast<std::size_t>(i)] << ", " << names[static_cast<std::size_t>(j)]
           << "] = " << Q(i, j);
        return os.str();
      }
  return "";
}

void require_physical_masses(const System& s, const KinematicsWorkspace& ws) {
  const model::Description& d = s.description();
  auto fail = [](const Location& where, const std::string& what, const std::string& problem, double value,
                 const std::string& text) {
    std::ostringstream os;
    os << what << problem;
    if (!std::isnan(value)) os << ", got " << value;
    os << " (\"" << text << "\" at the state's parameter values)";
    throw Error(where, os.str());
  };
  for (std::size_t i = 0; i < s.particles().size(); ++i) {
    const double m = ws.kin[static_cast<Eigen::Index>(s.particles()[i].mass)];
    if (const std::string p = model::mass_problem(m); !p.empty())
      fail(d.particles[i].where, "mass of particle '" + d.particles[i].point + "'", p, m, d.particles[i].mass.text);
  }
  for (std::size_t b = 0; b < s.bodies().size(); ++b) {
    const BodyLayout& layout = s.bodies()[b];
    const model::Body& body = d.bodies[b];
    const double m = ws.kin[static_cast<Eigen::Index>(layout.mass)];
    if (const std::string p = model::mass_problem(m); !p.empty())
      fail(body.where, "mass of body '" + body.name + "'", p, m, body.mass.text);
    const Eigen::Map<const Eigen::Matrix3d> I(ws.kin.data() + layout.inertia);
    if (const std::string p = model::inertia_problem(I); !p.empty()) {
      std::string text;
      for (const auto& e : body.inertia) text += (text.empty() ? "" : ", ") + e.text;
      fail(body.where, "inertia of body '" + body.name + "'", p, std::nan(""), text);
    }
  }
}

void assemble_mass_matrix_by_composites(const System& s, KinematicsWorkspace& ws) {
  KANEDYN_THROW_UNLESS(!s.composite().order.empty() || (s.particles().empty() && s.bodies().empty()),
                       "the composite-inertia recursion needs a hinge tree that moves some mass");
  const CompositeLayout& cl = s.composite();
  const double* kin = ws.kin.data();
  auto vec = [&](std::size_t at) { return Eigen::Map<const Vec3d>(kin + at); };
  auto inertia = [&](std::size_t r) { return Eigen::Map<Mat3d>(ws.set_inertia.data() + 9 * r); };
  for (std::size_t r : cl.order) {
    ws.set_mass[Index(r)] = 0;
    ws.set_center.col(Index(r)).setZero();
    inertia(r).setZero();
  }
  auto member_mass = [&](const CompositeMember& mb) {
    return kin[mb.body ? s.bodies()[mb.index].mass : s.particles()[mb.index].mass];
  };
  // Masses and first moments, then mass centers.
  for (const CompositeMember& mb : cl.members) {
    const double m = member_mass(mb);
    ws.set_mass[Index(mb.speed)] += m;
    ws.set_center.col(Index(mb.speed)) += m * vec(mb.p);
  }
  for (auto it = cl.order.rbegin(); it != cl.order.rend(); ++it) {
    const std::size_t parent = cl.speeds[*it].parent;
    const double M = ws.set_mass[Index(*it)];
    if (M > 0) ws.set_center.col(Index(*it)) /= M;
    if (parent == *it) continue;
    ws.set_mass[Index(parent)] += M;
    ws.set_center.col(Index(parent)) += M * ws.set_center.col(Index(*it));
  }
  // Central inertias: the members', then each set's shifted into its parent's (parallel axes).
  for (const CompositeMember& mb : cl.members) {
    const Vec3d d = vec(mb.p) - ws.set_center.col(Index(mb.speed));
    Mat3d I = point_inertia(member_mass(mb), d);
    if (mb.body) {
      const BodyLayout& b = s.bodies()[mb.index];
      Eigen::Map<const Mat3d> R(kin + b.R_NB), I_B(kin + b.inertia);
      I.noalias() += R * I_B * R.transpose();
    }
    inertia(mb.speed) += I;
  }
  for (auto it = cl.order.rbegin(); it != cl.order.rend(); ++it) {
    const std::size_t parent = cl.speeds[*it].parent;
    if (parent == *it) continue;
    const Vec3d d = ws.set_center.col(Index(*it)) - ws.set_center.col(Index(parent));
    inertia(parent) += inertia(*it) + point_inertia(ws.set_mass[Index(*it)], d);
  }
  ws.Q.setZero();
  for (std::size_t k : cl.order) {
    const CompositeSpeed& sk = cl.speeds[k];
    const Vec3d w = vec(sk.axis), g = ws.set_center.col(Index(k));
    const Vec3d h = ws.set_mass[Index(k)] * w.cross(g - vec(sk.pivot));  // linear momentum
    const Vec3d H_g = inertia(k) * w;                                    // angular, about g
    for (std::size_t j = k;; j = cl.speeds[j].parent) {
      const Vec3d c = vec(cl.speeds[j].pivot);
      const double q = vec(cl.speeds[j].axis).dot(H_g + (g - c).cross(h));
      ws.Q(Index(j), Index(k)) = q;
      ws.Q(Index(k), Index(j)) = q;
      if (cl.speeds[j].parent == j) break;
    }
  }
}

void assemble_mass_matrix(const System& s, KinematicsWorkspace& ws) {
  if (s.mass_matrix_method() == MassMatrixMethod::composite_inertia) assemble_mass_matrix_by_composites(s, ws);
  else assemble_mass_matrix_by_points(s, ws);
}

void assemble_mass_matrix_by_points(const System& s, KinematicsWorkspace& ws) {
  // The lower triangle only, as scalar loops over each field's speed support (Q is symmetric; the
  // rank-3 products are too thin for Eigen's blocked kernels to pay), then mirrored once.
  ws.Q.setZero();
  const Index nu = static_cast<Index>(s.nu());
  const double* kin = ws.kin.data();
  auto add_point = [&](const PointLayout& pl, double m) {
    const double* J = kin + pl.J;
    for (std::size_t c = pl.first_speed; c < pl.last_speed; ++c) {
      const double* Jc = J + 3 * c;
      const double x = m * Jc[0], y = m * Jc[1], z = m * Jc[2];
      double* Qc = &ws.Q(0, static_cast<Index>(c));
      for (std::size_t r = c; r < pl.last_speed; ++r) {
        const double* Jr = J + 3 * r;
        Qc[r] += Jr[0] * x + Jr[1] * y + Jr[2] * z;
      }
    }
  };
  for (const auto& p : s.particles()) add_point(s.points()[p.point], kin[p.mass]);
  for (const auto& b : s.bodies()) {
    add_point(s.points()[b.point], kin[b.mass]);
    Eigen::Map<const Eigen::Matrix3d> I(kin + b.inertia);
    for (std::size_t c = b.first_speed; c < b.last_speed; ++c) {
      const Eigen::Vector3d Iw = I * Eigen::Map<const Eigen::Vector3d>(kin + b.Wb + 3 * c);
      double* Qc = &ws.Q(0, static_cast<Index>(c));
      for (std::size_t r = c; r < b.last_speed; ++r)
        Qc[r] += Eigen::Map<const Eigen::Vector3d>(kin + b.Wb + 3 * r).dot(Iw);
    }
  }
  for (Index c = 1; c < nu; ++c)
    for (Index r = 0; r < c; ++r) ws.Q(r, c) = ws.Q(c, r);
}

double kinetic_energy(const System& s, const KinematicsWorkspace& ws, const Eigen::VectorXd& u) {
  double T = 0;
  // Over each field's speed support only: the other columns of the partials are zero.
  auto velocity = [&](std::size_t point) -> Eigen::Vector3d {
    const PointLayout& pl = s.points()[point];
    const Index first = Index(pl.first_speed), n = Index(pl.last_speed - pl.first_speed);
    return J(s, ws, point).middleCols(first, n) * u.segment(first, n) + v_t(s, ws, point);
  };
  for (const auto& p : s.particles()) T += 0.5 * ws.kin[static_cast<Index>(p.mass)] * velocity(p.point).squaredNorm();
  for (const auto& b : s.bodies()) {
    const Eigen::Vector3d v = velocity(b.point);
    Eigen::Map<const Eigen::Matrix3d> I(ws.kin.data() + b.inertia);
    const Index first = Index(b.first_speed), n = Index(b.last_speed - b.first_speed);
    Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.data() + b.Wb + 3 * b.first_speed, 3, n);
    const Eigen::Vector3d w = Wb * u.segment(first, n) + Eigen::Map<const Eigen::Vector3d>(ws.kin.data() + b.w_t);
    T += 0.5 * ws.kin[static_cast<Index>(b.mass)] * v.squaredNorm() + 0.5 * w.dot(I * w);
  }
  return T;
}

double kinetic_energy_with_mass_matrix(const System& s, const KinematicsWorkspace& ws, const Eigen::VectorXd& u) {
  if (!s.quadratic_kinetic_energy()) return kinetic_energy(s, ws, u);
  // Q is symmetric: the diagonal plus twice the strict lower triangle.
  double T = 0;
  const Index nu = static_cast<Index>(s.nu());
  for (Index c = 0; c < nu; ++c) {
    double col = 0.5 * ws.Q(c, c) * u[c];
    for (Index r = c + 1; r < nu; ++r) col += ws.Q(r, c) * u[r];
    T += col * u[c];
  }
  return T;
}

State make_state(const System& s) {
  State st;
  st.q = Eigen::VectorXd::Zero(static_cast<Index>(s.nq()));
  st.u = Eigen::VectorXd::Zero(static_cast<Index>(s.nu()));
  st.parameters = Eigen::Map<const Eigen::VectorXd>(s.default_parameters().data(),
                                                    static_cast<Index>(s.default_parameters().size()));
  return st;
}

}  // namespace kanedyn::kane
