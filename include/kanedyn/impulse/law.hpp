// Impact laws: how each impact's unknown normal impulse is closed. The law is data next to its
// impact (as Pinocchio keeps a constraint's friction cone next to its row): which law, and where
// its coefficients sit among the problem tape's outputs, so that a coefficient written as an
// expression of parameters (`restitution: e`) is evaluated at solve time from [q | t | parameters]
// and differentiated by the same tangents as every other output.
//
// Every consumer goes through the functions below: impulse::solve (the closing row of the Schur
// system), sensitivity::jacobians (its derivative), the hybrid run's rebound estimate
// (dynamics/events.cpp), the reports and the generated code. A new law (Poisson's, Stronge's
// energetic restitution, Coulomb friction) adds a Kind and its coefficients here, then a branch
// in each of those consumers; docs/architecture.md, "Impact laws", lists them.
#pragma once

#include <cstddef>
#include <string>

namespace kanedyn::impulse {

struct ImpactLaw {
  // newton: Newton's kinematic restitution, v_n(t2) = -e v_n(t1) (the relative normal speed of
  // separation after the instant against the one before), 0 <= e <= 1, frictionless.
  enum class Kind { newton };
  Kind kind = Kind::newton;
  std::size_t restitution = 0;  // offset of e among the problem tape's outputs
};

// The relative normal speed the law asks for after the instant, given the one before (negative
// while approaching) and the coefficient e read from the tape.
inline double closing_speed(const ImpactLaw& law, double e, double before) {
  switch (law.kind) {
    case ImpactLaw::Kind::newton:
      break;
  }
  return -e * before;
}

// d closing_speed / d before and d closing_speed / d e (for the tangents).
inline double closing_speed_d_before(const ImpactLaw& law, double e) {
  switch (law.kind) {
    case ImpactLaw::Kind::newton:
      break;
  }
  return -e;
}
inline double closing_speed_d_restitution(const ImpactLaw& law, double before) {
  switch (law.kind) {
    case ImpactLaw::Kind::newton:
      break;
  }
  return -before;
}

// Empty when e is admissible for the law, else what is wrong (": restitution must lie in [0, 1]").
inline std::string restitution_problem(const ImpactLaw& law, double e) {
  switch (law.kind) {
    case ImpactLaw::Kind::newton:
      break;
  }
  return e >= 0 && e <= 1 ? "" : ": restitution must lie in [0, 1]";
}

inline const char* law_name(const ImpactLaw& law) {
  switch (law.kind) {
    case ImpactLaw::Kind::newton:
      break;
  }
  return "newton";
}

}  // namespace kanedyn::impulse
