#include "kanedyn/attitude/plant.hpp"
#include "kanedyn/compile/tape_builder.hpp"

#include "kanedyn/symbolic/parse.hpp"
#include "kanedyn/symbolic/symbols.hpp"

#include <cmath>
#include <sstream>

namespace kanedyn::attitude {

RigidBody make_rigid_body(const Eigen::Matrix3d& J_B) {
  const double scale = J_B.cwiseAbs().maxCoeff();
  if (!J_B.allFinite() || !(scale > 0)) throw Error("inertia must be a finite, non-zero 3x3 matrix");
  if ((J_B - J_B.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw Error("inertia must be symmetric (J[i][j] = J[j][i])");
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(J_B);
  const Eigen::Vector3d l = eig.eigenvalues();
  if (!(l[0] > 0)) {
    std::ostringstream os;
    os << "inertia must be positive definite; its principal moments are " << l[0] << ", " << l[1] << ", " << l[2];
    throw Error(os.str());
  }
  return {J_B, J_B.inverse(), l[2]};
}

std::shared_ptr<const compile::Tape> compile_disturbance(const std::array<std::string, 3>& texts,
                                                         const std::array<Location, 3>& where) {
  const GiNaC::symbol t("t");
  symbolic::SymbolTable symbols;
  symbols.add("t", t, symbolic::Kind::time);
  symbols.add("pi", GiNaC::Pi, symbolic::Kind::constant);
  compile::TapeBuilder builder({t}, nullptr);
  for (int i = 0; i < 3; ++i) {
    const symbolic::ParseContext ctx{&symbols, where[i], symbolic::kAnyKind,
                                     "disturbance expression " + std::to_string(i + 1)};
    builder.add_output(symbolic::parse(texts[i], ctx));
  }
  return std::make_shared<const compile::Tape>(std::move(builder).build());
}

PlantWorkspace::PlantWorkspace(const Plant& plant) {
  if (plant.disturbance.expression) slots = plant.disturbance.expression->make_slots();
}

Eigen::Vector3d disturbance_torque(const Disturbance& d, double t, PlantWorkspace& ws) {
  Eigen::Vector3d out = d.constant;
  if (d.frequency != 0 || !d.amplitude.isZero())
    for (int i = 0; i < 3; ++i) out[i] += d.amplitude[i] * std::sin(d.frequency * t + d.phase[i]);
  if (d.expression) {
    double e[3];
    d.expression->evaluate(std::span<const double>(&t, 1), ws.slots, std::span<double>(e, 3));
    out += Eigen::Vector3d(e[0], e[1], e[2]);
  }
  return out;
}

}  // namespace kanedyn::attitude
