#include "kanedyn/dynamics/articulated_body.hpp"

#include <algorithm>
#include <limits>

namespace kanedyn::dynamics {

using Eigen::Index;
using Vec3d = Eigen::Vector3d;
using Mat3d = Eigen::Matrix3d;
using Vector6d = ArticulatedScratch::Vector6d;
using Matrix6d = ArticulatedScratch::Matrix6d;

namespace {

Mat3d skew(const Vec3d& x) {
  Mat3d m;
  m << 0, -x.z(), x.y(), x.z(), 0, -x.x(), -x.y(), x.x(), 0;
  return m;
}

// V x m: the rate of a motion vector m carried by velocity V.
Vector6d cross_motion(const Vector6d& V, const Vector6d& m) {
  Vector6d out;
  out.head<3>() = V.head<3>().cross(m.head<3>());
  out.tail<3>() = V.head<3>().cross(m.tail<3>()) + V.tail<3>().cross(m.head<3>());
  return out;
}

// V x* f: the rate of a force (momentum) vector f carried by velocity V.
Vector6d cross_force(const Vector6d& V, const Vector6d& f) {
  Vector6d out;
  out.head<3>() = V.head<3>().cross(f.head<3>()) + V.tail<3>().cross(f.tail<3>());
  out.tail<3>() = V.head<3>().cross(f.tail<3>());
  return out;
}

}  // namespace

ArticulatedScratch::ArticulatedScratch(const kane::System& system)
    : s(system.nu(), Vector6d::Zero()),
      V(system.nu(), Vector6d::Zero()),
      c(system.nu(), Vector6d::Zero()),
      IA(system.nu(), Matrix6d::Zero()),
      pA(system.nu(), Vector6d::Zero()),
      U(system.nu(), Vector6d::Zero()),
      D(system.nu(), 0.0),
      e(system.nu(), 0.0),
      A(system.nu(), Vector6d::Zero()) {}

double articulated_body_accelerations(const kane::System& sys, const kane::KinematicsWorkspace& kin, const double* u,
                                      const Vec3d& g_N, const double* tau, ArticulatedScratch& ws,
                                      Eigen::Ref<Eigen::VectorXd> udot) {
  const kane::CompositeLayout& cl = sys.composite();
  const double* k = kin.kin.data();
  auto vec = [&](std::size_t at) { return Eigen::Map<const Vec3d>(k + at); };

  // Outwards: motion per unit speed, velocities, velocity-product accelerations.
  for (std::size_t r : cl.order) {
    const kane::CompositeSpeed& sr = cl.speeds[r];
    const Vec3d w = vec(sr.axis);
    ws.s[r] << w, vec(sr.pivot).cross(w);
    if (sr.parent == r) {
      ws.V[r] = ws.s[r] * u[r];
      ws.c[r].setZero();
    } else {
      ws.V[r] = ws.V[sr.parent] + ws.s[r] * u[r];
      ws.c[r] = cross_motion(ws.V[sr.parent], ws.s[r] * u[r]);
    }
    ws.IA[r].setZero();
  }
  // Each set's own rigid-body inertia about N's origin from its members.
  for (const kane::CompositeMember& mb : cl.members) {
    const double m = k[mb.body ? sys.bodies()[mb.index].mass : sys.particles()[mb.index].mass];
    const Vec3d p = vec(mb.p);
    Matrix6d& I = ws.IA[mb.speed];
    I.topLeftCorner<3, 3>() += m * (p.squaredNorm() * Mat3d::Identity() - p * p.transpose());
    if (mb.body) {
      const kane::BodyLayout& b = sys.bodies()[mb.index];
      Eigen::Map<const Mat3d> R(k + b.R_NB), I_B(k + b.inertia);
      I.topLeftCorner<3, 3>() += R * I_B * R.transpose();
    }
    const Mat3d S = skew(m * p);
    I.topRightCorner<3, 3>() += S;
    I.bottomLeftCorner<3, 3>() -= S;
    I.bottomRightCorner<3, 3>().diagonal().array() += m;
  }
  for (std::size_t r : cl.order) ws.pA[r] = cross_force(ws.V[r], ws.IA[r] * ws.V[r]);

  // Inwards: articulated inertias and bias forces into the parents.
  for (auto it = cl.order.rbegin(); it != cl.order.rend(); ++it) {
    const std::size_t r = *it, parent = cl.speeds[r].parent;
    ws.U[r].noalias() = ws.IA[r] * ws.s[r];
    ws.D[r] = ws.s[r].dot(ws.U[r]);
    ws.e[r] = tau[r] - ws.s[r].dot(ws.pA[r]);
    if (parent == r) continue;
    const double inv_D = 1.0 / ws.D[r];
    Matrix6d& Ia = ws.IA[r];  // its own use ends here: reduced in place
    Ia.noalias() -= inv_D * ws.U[r] * ws.U[r].transpose();
    ws.pA[parent] += ws.pA[r] + Ia * ws.c[r] + (ws.e[r] * inv_D) * ws.U[r];
    ws.IA[parent] += Ia;
  }

  // Outwards: the accelerations, gravity as the roots' acceleration -g.
  Vector6d A0;
  A0 << Vec3d::Zero(), -g_N;
  for (std::size_t r : cl.order) {
    const std::size_t parent = cl.speeds[r].parent;
    const Vector6d A = (parent == r ? A0 : ws.A[parent]) + ws.c[r];
    udot[Index(r)] = (ws.e[r] - ws.U[r].dot(A)) / ws.D[r];
    ws.A[r] = A + ws.s[r] * udot[Index(r)];
  }

  if (cl.order.size() < sys.nu()) return 0.0;
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (std::size_t r : cl.order) {
    if (!(ws.D[r] > 0.0)) return 0.0;  // also NaN
    lo = std::min(lo, ws.D[r]);
    hi = std::max(hi, ws.D[r]);
  }
  return lo / hi;
}

}  // namespace kanedyn::dynamics
