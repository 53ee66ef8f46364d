// Shared helpers of the mechanism tests: load a model (file or string), prepare its state, solve
// its impulse problem, and read physical quantities (point velocities, angular velocities) from
// the result so that invariants can be checked in the test's own arithmetic.
#pragma once

#include "kanedyn/io/model_loader.hpp"
#include "kanedyn/kanedyn.hpp"
#include "kanedyn/model/description.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace kanedyn::mech {

inline std::string example(const std::string& name) { return std::string(KANEDYN_SOURCE_DIR) + "/examples/" + name; }

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The text of a model with some passages replaced. Every passage must occur exactly once, so a
// variant can never silently equal the original.
inline std::string variant(const std::string& text, const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string out = text;
  for (const auto& [from, to] : edits) {
    const auto at = out.find(from);
    EXPECT_NE(at, std::string::npos) << "passage not found: " << from;
    if (at == std::string::npos) continue;
    EXPECT_EQ(out.find(from, at + 1), std::string::npos) << "passage not unique: " << from;
    out.replace(at, from.size(), to);
  }
  return out;
}

inline double parameter(const model::Description& d, const std::string& name) {
  for (std::size_t i = 0; i < d.parameter_names.size(); ++i)
    if (d.parameter_names[i] == name) return d.parameter_values[i];
  ADD_FAILURE() << "no parameter " << name;
  return NAN;
}

// A model, compiled, with its state prepared and its impulse problem solved.
struct Solved {
  model::Description description;
  CompiledModel model;
  const kane::System* system;
  std::unique_ptr<kane::KinematicsWorkspace> kws;  // the System's own workspace, for kinematic checks
  kane::State state;
  const impulse::Problem* problem;
  std::unique_ptr<impulse::ImpulseWorkspace> ws;
  impulse::Result result;

  // `state_from`: use these (q, u, t, parameters) instead of the file's state (a variant of the
  // same model, whose own state section would describe the same instant differently).
  explicit Solved(model::Description d, const kane::State* state_from = nullptr)
      : description(d), model(compile_model(std::move(d))), system(&model.system()), problem(&model.impulse()) {
    kws = std::make_unique<kane::KinematicsWorkspace>(*system);
    state = state_from ? *state_from : file_state(model);
    ws = std::make_unique<impulse::ImpulseWorkspace>(*system, *problem);
    result = impulse::solve(*system, *ws, state, *problem);
  }

  int point(const std::string& name) const {
    const int i = description.point_index(name);
    EXPECT_GE(i, 0) << "no point " << name;
    return i;
  }
  // Velocity of a point in N (N components) at speeds u: v = J(q) u + v_t(q, t).
  Eigen::Vector3d velocity(const std::string& name, const Eigen::VectorXd& u) const {
    const auto p = static_cast<std::size_t>(point(name));
    return kane::J(*system, ws->kin, p) * u + kane::v_t(*system, ws->kin, p);
  }
  Eigen::Vector3d v_before(const std::string& name) const { return velocity(name, result.u_before); }
  Eigen::Vector3d v_after(const std::string& name) const { return velocity(name, result.u_after); }
  double u_after(const std::string& speed) const { return result.u_after[description.speed_index(speed)]; }
  double u_before(const std::string& speed) const { return result.u_before[description.speed_index(speed)]; }
  double q(const std::string& coordinate) const { return state.q[description.coordinate_index(coordinate)]; }
  double p(const std::string& name) const { return parameter(description, name); }
};

inline model::Description load_example(const std::string& name, const io::Overrides& o = {}) {
  return io::load_model(example(name), o);
}

inline model::Description with_method(model::Description d, impulse::Method m) {
  d.impulse->method = m;
  return d;
}

inline model::Description with_restitution(model::Description d, double e) {
  for (auto& im : d.impulse->impacts) im.restitution.value = e;
  return d;
}

// Max |a - b| over two vectors of equal size.
inline double max_diff(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  EXPECT_EQ(a.size(), b.size());
  return (a - b).cwiseAbs().maxCoeff();
}

inline Eigen::Matrix3d rot(int axis, double a) {
  return Eigen::AngleAxisd(a, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

}  // namespace kanedyn::mech
