#include "kanedyn/kane/system.hpp"

namespace kanedyn::kane {

std::vector<GiNaC::symbol> System::tape_inputs() const {
  std::vector<GiNaC::symbol> in(description_->coordinates.begin(), description_->coordinates.end());
  in.push_back(description_->time);
  in.insert(in.end(), description_->parameters.begin(), description_->parameters.end());
  return in;
}

namespace {
// Columns [first, last) outside which every partial of the field is structurally zero.
std::pair<std::size_t, std::size_t> speed_support(const std::vector<Vec3>& partial) {
  std::size_t first = partial.size(), last = 0;
  for (std::size_t r = 0; r < partial.size(); ++r)
    if (!partial[r][0].is_zero() || !partial[r][1].is_zero() || !partial[r][2].is_zero()) {
      first = std::min(first, r);
      last = r + 1;
    }
  if (first > last) first = last = 0;
  return {first, last};
}
}  // namespace

System::System(const model::Description& description)
    : description_(std::make_shared<model::Description>(description)),
      derivation_(std::make_shared<Derivation>(derive(*description_))) {
  const model::Description& d = *description_;
  Derivation& der = *derivation_;
  nq_ = der.nq;
  nu_ = der.nu;
  num_holonomic_ = der.holonomic.size();
  num_constraints_ = der.C.size();

  for (const auto& name : d.constraints.dependent)
    partition_.dependent.push_back(static_cast<std::size_t>(d.speed_index(name)));
  for (std::size_t r = 0; r < nu_; ++r)
    if (std::find(partition_.dependent.begin(), partition_.dependent.end(), r) == partition_.dependent.end())
      partition_.independent.push_back(r);
  partition_.row_names = der.constraint_names;

  {
    compile::TapeBuilder b(tape_inputs(), &der.graph);
    for (const auto& f : der.holonomic) b.add_output(f);
    for (std::size_t j = 0; j < nq_; ++j)
      for (std::size_t i = 0; i < num_holonomic_; ++i) b.add_output(der.holonomic_jacobian[i][j]);
    holonomic_tape_ = std::move(b).build();
  }

  compile::TapeBuilder b(tape_inputs(), &der.graph);
  std::size_t next = 0;
  auto place = [&](const GiNaC::ex& e) {
    b.add_output(e);
    return next++;
  };
  for (std::size_t r = 0; r < nu_; ++r)
    for (std::size_t j = 0; j < nq_; ++j) place(der.W[j][r]);
  for (std::size_t j = 0; j < nq_; ++j) place(der.X[j]);
  for (std::size_t r = 0; r < nu_; ++r)
    for (std::size_t i = 0; i < num_constraints_; ++i) place(der.C[i][r]);
  for (std::size_t i = 0; i < num_constraints_; ++i) place(der.c[i]);
  auto place_field = [&](const LinearInSpeeds& f, std::size_t& partial_at, std::size_t& remainder_at) {
    partial_at = next;
    for (std::size_t r = 0; r < nu_; ++r)
      for (int i = 0; i < 3; ++i) place(f.partial[r][i]);
    remainder_at = next;
    for (int i = 0; i < 3; ++i) place(f.remainder[i]);
  };
  points_.resize(d.points.size());
  for (std::size_t k = 0; k < d.points.size(); ++k) {
    place_field(der.points[k].v_NP_N, points_[k].J, points_[k].v_t);
    std::tie(points_[k].first_speed, points_[k].last_speed) = speed_support(der.points[k].v_NP_N.partial);
  }
  for (const auto& p : d.particles) {
    ParticleLayout pl;
    pl.point = static_cast<std::size_t>(d.point_index(p.point));
    pl.mass = place(p.mass.value);
    particles_.push_back(pl);
  }
  for (std::size_t k = 0; k < d.bodies.size(); ++k) {
    const model::Body& body = d.bodies[k];
    BodyLayout bl;
    bl.point = static_cast<std::size_t>(d.point_index(body.mass_center));
    place_field(der.bodies[k].w_NB_B, bl.Wb, bl.w_t);
    const auto& R = der.frames[d.frame_index(body.frame)].R_NF;
    bl.R_NB = next;
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) place(R[3 * i + j]);
    bl.mass = place(body.mass.value);
    bl.inertia = next;
    const auto& I = body.inertia;  // Ixx, Iyy, Izz, Ixy, Iyz, Izx
    const GiNaC::ex M[9] = {I[0].value, I[3].value, I[5].value, I[3].value, I[1].value,
                            I[4].value, I[5].value, I[4].value, I[2].value};
    for (const auto& e : M) place(e);
    std::tie(bl.first_speed, bl.last_speed) = speed_support(der.bodies[k].w_NB_B.partial);
    bodies_.push_back(bl);
  }
  kinematic_size_ = next;
  kinematic_tape_ = std::move(b).build();
}

Workspace::Workspace(const System& s)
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

void load_inputs(const System& s, Workspace& ws, const State& st) {
  const auto nq = static_cast<Eigen::Index>(s.nq());
  ws.inputs.head(nq) = st.q;
  ws.inputs[nq] = st.t;
  ws.inputs.tail(st.parameters.size()) = st.parameters;
}

void evaluate_kinematics(const System& s, Workspace& ws, const State& st) {
  load_inputs(s, ws, st);
  s.kinematic_tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.kin_slots,
                              {ws.kin.data(), static_cast<std::size_t>(ws.kin.size())});
}

using Eigen::Index;
Eigen::Map<const Eigen::MatrixXd> W(const System& s, const Workspace& ws) {
  return {ws.kin.data() + s.W_offset(), static_cast<Index>(s.nq()), static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::VectorXd> X(const System& s, const Workspace& ws) {
  return {ws.kin.data() + s.X_offset(), static_cast<Index>(s.nq())};
}
Eigen::Map<const Eigen::MatrixXd> C(const System& s, const Workspace& ws) {
  return {ws.kin.data() + s.C_offset(), static_cast<Index>(s.num_constraints()), static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::VectorXd> c(const System& s, const Workspace& ws) {
  return {ws.kin.data() + s.c_offset(), static_cast<Index>(s.num_constraints())};
}
Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> J(const System& s, const Workspace& ws, std::size_t point) {
  return {ws.kin.data() + s.points()[point].J, 3, static_cast<Index>(s.nu())};
}
Eigen::Map<const Eigen::Vector3d> v_t(const System& s, const Workspace& ws, std::size_t point) {
  return Eigen::Map<const Eigen::Vector3d>(ws.kin.data() + s.points()[point].v_t);
}

void assemble_mass_matrix(const System& s, Workspace& ws) {
  ws.Q.setZero();
  const Index nu = static_cast<Index>(s.nu());
  auto add_block = [&](const double* J, double m, std::size_t first, std::size_t last) {
    const Index f = static_cast<Index>(first), n = static_cast<Index>(last - first);
    if (n <= 0) return;
    Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Jb(J + 3 * f, 3, n);
    ws.Q.block(f, f, n, n).noalias() += m * Jb.transpose() * Jb;
  };
  for (const auto& p : s.particles()) {
    const PointLayout& pl = s.points()[p.point];
    add_block(ws.kin.data() + pl.J, ws.kin[static_cast<Index>(p.mass)], pl.first_speed, pl.last_speed);
  }
  for (const auto& b : s.bodies()) {
    const PointLayout& pl = s.points()[b.point];
    add_block(ws.kin.data() + pl.J, ws.kin[static_cast<Index>(b.mass)], pl.first_speed, pl.last_speed);
    Eigen::Map<const Eigen::Matrix3d> I(ws.kin.data() + b.inertia);
    Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> Wb(ws.kin.data() + b.Wb, 3, nu);
    // Column by column with fixed-size I w_r: the product I * Wb of a 3 x n block would be a
    // heap temporary on every evaluation.
    for (std::size_t r = b.first_speed; r < b.last_speed; ++r) {
      const Eigen::Vector3d Iw = I * Wb.col(static_cast<Index>(r));
      for (std::size_t k = b.first_speed; k < b.last_speed; ++k)
        ws.Q(static_cast<Index>(k), static_cast<Index>(r)) += Wb.col(static_cast<Index>(k)).dot(Iw);
    }
  }
}

double kinetic_energy(const System& s, const Workspace& ws, const Eigen::VectorXd& u) {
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
