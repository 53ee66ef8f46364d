// Stage: objective. A user expression in the exit speeds (by speed name), the impact impulses (by
// impact name) and the kinetic energies (KE_before, KE_after, energy_lost = KE_before - KE_after),
// compiled with its symbolic gradient; the gradient with respect to the variables follows from the
// Jacobians by the chain rule.
#pragma once

#include "kanedyn/sensitivity/jacobians.hpp"

#include <string>
#include <vector>

namespace kanedyn::sensitivity {

class Objective {
 public:
  // where: names the source in messages (an option such as "--maximize"). Throws kanedyn::Error
  // for an unknown symbol (with the nearest one and the list of allowed names).
  Objective(const kane::System& system, const impulse::Problem& problem, const std::string& text,
            const std::string& where);

  const std::string& text() const { return text_; }
  std::size_t num_inputs() const { return tape_.num_inputs(); }  // nu speeds, k impulses, 3 energies
  const compile::Tape& tape() const { return tape_; }            // outputs: value, then d/d input

 private:
  std::string text_;
  compile::Tape tape_;
};

struct ObjectiveScratch {
  explicit ObjectiveScratch(const Objective& objective);
  std::vector<double> slots;
  Eigen::VectorXd inputs, outputs;
};

// The objective at given exit speeds, impulses and kinetic energies (before, after).
double objective_value(const Objective& objective, ObjectiveScratch& scratch,
                       const Eigen::Ref<const Eigen::VectorXd>& u_after,
                       const Eigen::Ref<const Eigen::VectorXd>& impulses, double energy_before, double energy_after);

// The objective at J.result and its gradient (one entry per variable J was taken for).
double objective_gradient(const Objective& objective, ObjectiveScratch& scratch, const Jacobians& J,
                          Eigen::Ref<Eigen::VectorXd> gradient);

}  // namespace kanedyn::sensitivity
