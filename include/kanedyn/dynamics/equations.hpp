// The compiled continuous equations of a model with its `simulate:` section (numeric; no GiNaC):
// generalized active and inertia forces (F, L), potential energy, the acceleration-level terms
// g = C' u + c' of every constraint row, the switchable rows that events and contacts turn on and
// off, and the catalog of every quantity an impulse during the run can need (contact normals,
// switchable rows at velocity level), so that no impulse problem is compiled during a run. Made
// once by dynamics::compile_equations; immutable and shareable between threads.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/kane/system.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::model {
struct SimulateSpec;
}

namespace kanedyn::dynamics {

// A constraint that can be switched on and off during a run: a row of an event's `activate:`
// (in force at the start when `simulate.active` names it), or a contact at rest (gap = 0).
struct SwitchRow {
  std::string name;
  bool holonomic = true;
  int dependent = -1;      // speed eliminated when active; -1 (contacts): chosen at activation
  int event = -1;          // event whose activate: lists it, or -1 for a contact
  int contact = -1;        // contact whose resting constraint it is, or -1
  std::size_t C = 0;       // dynamics tape: C row (nu), then c, g, and for holonomic rows f, df/dq (nq)
  std::size_t jump_C = 0;  // jump tape: C row (nu), then c, then (holonomic rows) f
};

// How the inertia remainder L (and with it gravity's part of F) is evaluated, chosen when the
// equations are compiled (compile_equations.hpp):
//  - tape: the symbolic L of the derivation's recursive accelerations, compiled into the dynamics
//    tape (any model; O(N^2) for an N-link chain: every point's acceleration against every partial).
//  - recursion: a numeric Newton-Euler pass over the hinge tree of System::composite() (recursive_forces.hpp),
//    O(N), from the kinematic tape's axes, pivots and mass points; the tape keeps the other loads.
enum class InertiaForces { tape, recursion };

// How u' is found with no constraint in force, chosen when the equations are compiled:
//  - factorization: Q (and L) assembled, T = Q factored (equations_of_motion.hpp); any model.
//  - articulated_body: Featherstone's articulated-body pass over the hinge tree (articulated_body.hpp),
//    O(N), without Q, L or a factorization; where the recursion gives L and the model has no
//    constraint of its own. Rows switched on by events or contacts fall back to the factorization.
enum class Accelerations { factorization, articulated_body };

class Equations {
 public:
  const kane::System& system() const { return *system_; }
  const model::SimulateSpec& spec() const { return *spec_; }
  std::size_t nq() const { return system_->nq(); }
  std::size_t nu() const { return system_->nu(); }
  std::size_t state_size() const { return nq() + nu(); }  // y = [q; u]

  // Inputs of the dynamics and event tapes: [q (nq) | t | parameters | u (nu)].
  std::size_t num_inputs() const { return system_->num_tape_inputs() + nu(); }

  InertiaForces inertia_forces() const { return inertia_forces_; }
  Accelerations accelerations() const { return accelerations_; }

  // Dynamics tape outputs: F (nu) | L (nu, tape only) | g_N (3, recursion only) | g of the
  // model's own rows (m) | switchable rows. Under the recursion F leaves out gravity's part (the
  // recursion adds it from g_N, the gravitational acceleration in N components).
  const compile::Tape& tape() const { return tape_; }
  std::size_t F_offset() const { return 0; }
  std::size_t L_offset() const { return nu(); }  // meaningful for InertiaForces::tape only
  std::size_t gravity_offset() const { return inertia_forces_ == InertiaForces::tape ? 2 * nu() : nu(); }
  std::size_t g_offset() const { return gravity_offset() + (inertia_forces_ == InertiaForces::recursion ? 3 : 0); }

  // Energy tape (the dynamics tape's inputs): V, the potential energy of gravity and springs. Apart
  // from the dynamics tape because no right-hand side needs it: only samples and energy checks
  // evaluate it, and on a chain it is a large share of the tape's instructions and sines.
  const compile::Tape& energy_tape() const { return energy_tape_; }
  const std::vector<SwitchRow>& rows() const { return rows_; }
  bool has_loads() const { return has_loads_; }

  // Event tape outputs: each event's `when`, then each contact's gap.
  const compile::Tape& event_tape() const { return event_tape_; }

  // Jump tape (inputs [q | t | parameters]): each contact's unit normal (3, N components, pointing
  // the way A leaves B), each contact's restitution, then each switchable row at velocity level
  // (SwitchRow::jump_C).
  const std::shared_ptr<const compile::Tape>& jump_tape() const { return jump_tape_; }
  std::size_t contact_normal(std::size_t contact) const { return 3 * contact; }
  std::size_t contact_restitution(std::size_t contact) const { return 3 * num_contacts_ + contact; }

 private:
  friend struct EquationsCompiler;
  const kane::System* system_ = nullptr;
  std::shared_ptr<const model::SimulateSpec> spec_;
  std::vector<SwitchRow> rows_;
  std::size_t num_contacts_ = 0;
  bool has_loads_ = false;
  InertiaForces inertia_forces_ = InertiaForces::tape;
  Accelerations accelerations_ = Accelerations::factorization;
  compile::Tape tape_, event_tape_, energy_tape_;
  std::shared_ptr<const compile::Tape> jump_tape_;
};

}  // namespace kanedyn::dynamics
