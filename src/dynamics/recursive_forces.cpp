#include "kanedyn/dynamics/recursive_forces.hpp"

namespace kanedyn::dynamics {

using Eigen::Index;
using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;

RecursionScratch::RecursionScratch(const kane::System& s)
    : w(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      v(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      alpha(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      a(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      F(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      M(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      S(Eigen::Matrix3Xd::Zero(3, Index(s.nu()))),
      m(Eigen::VectorXd::Zero(Index(s.nu()))) {}

void recursive_inertia_forces(const kane::System& s, const kane::KinematicsWorkspace& kin, const double* u,
                              const Vec3d& g_N, RecursionScratch& ws, Eigen::Ref<Eigen::VectorXd> L,
                              Eigen::Ref<Eigen::VectorXd> F_gravity) {
  const kane::CompositeLayout& cl = s.composite();
  const double* k = kin.kin.data();
  auto vec = [&](std::size_t at) { return Eigen::Map<const Vec3d>(k + at); };
  // Outwards: the sets' velocities and accelerations at u' = 0.
  for (std::size_t r : cl.order) {
    const kane::CompositeSpeed& sr = cl.speeds[r];
    const Index i = Index(r), p = Index(sr.parent);
    const Vec3d wu = u[r] * vec(sr.axis);
    const Vec3d vu = vec(sr.pivot).cross(wu);
    if (sr.parent == r) {
      ws.w.col(i) = wu;
      ws.v.col(i) = vu;
      ws.alpha.col(i).setZero();
      ws.a.col(i).setZero();
    } else {
      const Vec3d w_p = ws.w.col(p), v_p = ws.v.col(p);
      ws.w.col(i) = w_p + wu;
      ws.v.col(i) = v_p + vu;
      ws.alpha.col(i) = ws.alpha.col(p) + w_p.cross(wu);
      ws.a.col(i) = ws.a.col(p) + w_p.cross(vu) + v_p.cross(wu);
    }
    ws.F.col(i).setZero();
    ws.M.col(i).setZero();
    ws.S.col(i).setZero();
    ws.m[i] = 0;
  }
  // The members' inertia forces and moments into their sets.
  for (const kane::CompositeMember& mb : cl.members) {
    const Index i = Index(mb.speed);
    const double m = k[mb.body ? s.bodies()[mb.index].mass : s.particles()[mb.index].mass];
    const Vec3d p = vec(mb.p), w = ws.w.col(i);
    const Vec3d v_P = ws.v.col(i) + w.cross(p);
    const Vec3d f = m * (ws.a.col(i) + ws.alpha.col(i).cross(p) + w.cross(v_P));
    Vec3d M = p.cross(f);
    if (mb.body) {
      const kane::BodyLayout& b = s.bodies()[mb.index];
      Eigen::Map<const Mat3d> R(k + b.R_NB), I_B(k + b.inertia);
      // I_N x = R I_B R^T x without forming I_N.
      const Vec3d Iw = R * (I_B * (R.transpose() * w));
      const Vec3d Ia = R * (I_B * (R.transpose() * ws.alpha.col(i)));
      M += Ia + w.cross(Iw);
    }
    ws.F.col(i) += f;
    ws.M.col(i) += M;
    ws.S.col(i) += m * p;
    ws.m[i] += m;
  }
  // Inwards: each set's sums into its parent's, then the projections on the axes.
  for (auto it = cl.order.rbegin(); it != cl.order.rend(); ++it) {
    const std::size_t parent = cl.speeds[*it].parent;
    if (parent == *it) continue;
    const Index i = Index(*it), p = Index(parent);
    ws.F.col(p) += ws.F.col(i);
    ws.M.col(p) += ws.M.col(i);
    ws.S.col(p) += ws.S.col(i);
    ws.m[p] += ws.m[i];
  }
  L.setZero();
  F_gravity.setZero();
  for (std::size_t r : cl.order) {
    const Index i = Index(r);
    const Vec3d w = vec(cl.speeds[r].axis), c = vec(cl.speeds[r].pivot);
    L[i] = w.dot(ws.M.col(i) - c.cross(ws.F.col(i)));
    F_gravity[i] = w.dot((ws.S.col(i) - ws.m[i] * c).cross(g_N));
  }
}

}  // namespace kanedyn::dynamics
