// The compiled continuous equations of a model with its `simulate:` section: generalized active
// and inertia forces (F, L), potential energy, the acceleration-level terms g = C' u + c' of every
// constraint row, and the switchable rows that events and contacts turn on and off. Built once
// from a System (derive symbolically, compile to tapes); immutable and shareable between threads.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/dynamics/generalized_forces.hpp"
#include "kanedyn/kane/system.hpp"

#include <string>
#include <vector>

namespace kanedyn::dynamics {

// A constraint that can be switched on and off during a run: a row of an event's `activate:`
// (in force at the start when `simulate.active` names it), or a contact at rest (gap = 0).
struct SwitchRow {
  model::Constraint constraint;
  bool holonomic = true;
  int dependent = -1;       // speed eliminated when active; -1 (contacts): chosen at activation
  int event = -1;           // event whose activate: lists it, or -1 for a contact
  int contact = -1;         // contact whose resting constraint it is, or -1
  std::size_t C = 0;        // tape outputs: C row (nu), then c, g, and for holonomic rows f, df/dq (nq)
};

class Equations {
 public:
  // system must outlive the Equations. spec: the run's contacts, events and active constraints.
  Equations(const kane::System& system, const model::SimulateSpec& spec);

  const kane::System& system() const { return *system_; }
  const model::SimulateSpec& spec() const { return spec_; }
  std::size_t nq() const { return system_->nq(); }
  std::size_t nu() const { return system_->nu(); }
  std::size_t state_size() const { return nq() + nu(); }  // y = [q; u]

  // Inputs of both tapes: [q (nq) | t | parameters | u (nu)].
  std::size_t num_inputs() const { return system_->num_tape_inputs() + nu(); }

  // Dynamics tape outputs: F (nu) | L (nu) | V | g of the model's own rows (m) | switchable rows.
  const compile::Tape& tape() const { return tape_; }
  std::size_t F_offset() const { return 0; }
  std::size_t L_offset() const { return nu(); }
  std::size_t V_offset() const { return 2 * nu(); }
  std::size_t g_offset() const { return 2 * nu() + 1; }
  const std::vector<SwitchRow>& rows() const { return rows_; }
  bool has_loads() const { return has_loads_; }

  // Event tape outputs: each event's `when`, then each contact's gap.
  const compile::Tape& event_tape() const { return event_tape_; }

  // Symbolic forms, for `kanedyn equations`.
  const GeneralizedForces& forces() const { return forces_; }
  const kane::Derivation& derivation() const { return derivation_; }

 private:
  const kane::System* system_;
  model::SimulateSpec spec_;
  kane::Derivation derivation_;  // the system's, extended with forces and switchable rows
  GeneralizedForces forces_;
  std::vector<SwitchRow> rows_;
  bool has_loads_ = false;
  compile::Tape tape_, event_tape_;
};

}  // namespace kanedyn::dynamics
