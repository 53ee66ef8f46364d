#include "kanedyn/kane/system.hpp"

#include "kanedyn/model/description.hpp"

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
      q_trial(Eigen::VectorXd::Zero(s.nq())) {
  constraints.resize(static_cast<Eigen::Index>(s.num_constraints()), static_cast<Eigen::Index>(s.nu()));
}

void PartitionScratch::resize(Eigen::Index m, Eigen::Index nu) {
  C_D = Eigen::MatrixXd::Zero(m, m);
  C_I = Eigen::MatrixXd::Zero(m, nu - m);
  A = Eigen::MatrixXd::Zero(m, nu - m);
  B = Eigen::VectorXd::Zero(m);
  lu = Eigen::PartialPivLU<Eigen::MatrixXd>(m);
}

void load_inputs(const System& s, KinematicsWorkspace& ws, const State& st) {
  const auto nq = static_cast<Eigen::Index>(s.nq());
  ws.inputs.head(nq) = st.q;
  ws.inputs[nq] = st.t;
  ws.inputs.tail(st.parameters.size()) = st.parameters;
}

void evaluate_kinematics(const System& s, KinematicsWorkspace& ws, const State& st) {
  load_inputs(s, ws, st);
  s.kinematic_tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.kin_slots,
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

void assemble_mass_matrix(const System& s, KinematicsWorkspace& ws) {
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
  for (const auto& p : s.particles()) {
    const Eigen::Vector3d v = J(s, ws, p.point) * u + v_t(s, ws, p.point);
    T += 0.5 * ws.kin[static_cast<Index>(p.mass)] * v.squaredNorm();
  }
  const Index nu = static_cast<Index>(s.nu());
  for (const auto& b : s.bodies()) {
    const Eigen::Vector3d v = J(s, ws, b.point) * u + v_t(s, ws, b.point);
    Eigen::Map<const Eigen::Matrix3d> I(ws.kin.data() + b.inertia);
    Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.data() + b.Wb, 3, nu);
    const Eigen::Vector3d w = Wb * u + Eigen::Map<const Eigen::Vector3d>(ws.kin.data() + b.w_t);
    T += 0.5 * ws.kin[static_cast<Index>(b.mass)] * v.squaredNorm() + 0.5 * w.dot(I * w);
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
