// Internal to kane/derivation (not installed): the one pass that derives a Description's Kane
// quantities. Its members are defined by step: derivation.cpp (the order of the steps),
// derivation_kinematics.cpp (frames and points in rate form, then in the speeds),
// kinematical_equations.cpp (q' = W u + X from the speeds' definitions or as written) and
// constraint_rows.cpp (the holonomic functions and every velocity-form row).
#pragma once

#include "kanedyn/kane/derivation.hpp"
#include "kanedyn/symbolic/vec3.hpp"

#include <array>
#include <string>
#include <vector>

namespace kanedyn::kane {
namespace vec3 = symbolic::vec3;
}  // namespace kanedyn::kane

namespace kanedyn::kane::detail {

class Deriver {
 public:
  Deriver(const model::Description& d, Derivation& out) : d_(d), out_(out), g_(out.graph) {}
  void run();

 private:
  using ex = GiNaC::ex;
  using Mat3 = vec3::Mat3;

  const model::Description& d_;
  Derivation& out_;
  symbolic::Graph& g_;
  std::vector<ex> rates_;
  // Rate form of each frame's angular velocity and each point's velocity: partial per rate.
  std::vector<LinearInSpeeds> w_rate_, v_rate_;

  ex name(const ex& e, const std::string& hint) { return g_.name(e, hint); }
  Vec3 name(const Vec3& v, const std::string& hint) { return {name(v[0], hint), name(v[1], hint), name(v[2], hint)}; }

  // ---- kinematics (derivation_kinematics.cpp) ----
  // d/dt of an expression in q and t, written with rate symbols: sum_j de/dq_j q'_j + de/dt.
  ex rate_of(const ex& e);
  // Splits an expression linear in rates into per-rate coefficients and the remainder.
  void split_rates(const Vec3& v, LinearInSpeeds& out, const std::string& hint);
  // Rotation of a frame relative to its parent, and its angular velocity in parent components.
  void local_rotation(const model::Rotation& r, Mat3& R, Vec3& w);
  void frames();
  void frame(std::size_t f);
  void points();
  void point(std::size_t k);
  void disc_contact_point(std::size_t k);
  // Converts a rate-form field to speeds through q' = W u + X.
  LinearInSpeeds to_speeds(const LinearInSpeeds& f, const std::string& hint);
  void to_speeds();

  // ---- kinematical equations (kinematical_equations.cpp) ----
  // The field a motion variable measures (an angular velocity or a velocity, in rate form) and the
  // frame of its axis components (no frame given: N, frame 0, so that `frame: N` is the same key).
  struct MeasuredField {
    const LinearInSpeeds* field;
    int frame;
    bool operator==(const MeasuredField& o) const { return field == o.field && frame == o.frame; }
  };
  MeasuredField measured_field(const model::SpeedDefinition& s) const;
  void rate_form_along(const MeasuredField& m, const std::array<ex, 3>& axis, std::vector<ex>& Y_row, ex& Z);
  std::vector<std::vector<ex>> unmix_motion_variables(GiNaC::matrix& Y);
  void kinematical_equations();
  void written_kinematics();
  void speed_rows(GiNaC::matrix& Y, GiNaC::matrix& Z);
  void inverted_speed_definitions();
  GiNaC::matrix inverse(const GiNaC::matrix& Y);

  // ---- constraints (constraint_rows.cpp) ----
  void constraints();
};

}  // namespace kanedyn::kane::detail
