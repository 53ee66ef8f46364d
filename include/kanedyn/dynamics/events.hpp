// Stage: events. The root functions the integrator watches (each event's `when`, each open
// contact's gap and gap rate, each resting contact's normal force) and what happens at a
// crossing: a record, the activation of constraints (with the impulse of their sudden
// activation, Eq. 29-32), deactivation, an impact through the impulse solver, a contact coming to
// rest (activated plastically as the constraint gap = 0: when the rebound is slower than the rest
// speed, or too low for the integrator to resolve, which ends an accumulation of impacts) or
// releasing (its force would pull).
#pragma once

#include "kanedyn/dynamics/equations_of_motion.hpp"
#include "kanedyn/impulse/solve.hpp"

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace kanedyn::dynamics {

struct EventRecord {
  std::string name;
  std::string kind;  // crossing, activate, deactivate, impact, rest, release
  double time = 0;
  Eigen::VectorXd q, u_before, u_after;
  double impulse = 0;  // impact: the impulse magnitude lambda
  // activate, impact: the impulse of each switchable constraint in force after the instant (the
  // multiplier of its row C u + c = 0, as `kanedyn impulse` reports an activation's), by name.
  std::vector<std::string> constraint_names;
  Eigen::VectorXd constraint_impulses;
  double energy_before = 0, energy_after = 0;
};

// Root functions: events [0, ne), contact gaps [ne, ne + nc), resting-contact forces [ne + nc, ne + 2 nc),
// open-contact gap rates [ne + 2 nc, ne + 3 nc) (their zeros are the apexes and lowest points of
// the gaps: a flight shorter than a step is still seen, and so is a step through a contact).
std::size_t num_roots(const Equations& eq);
std::vector<int> root_directions(const Equations& eq);
// Disarmed roots (an event whose constraints are all in force, a gap of a resting contact, the
// force of an open contact) read 1 and never cross.
void evaluate_roots(const Equations& eq, DynamicsWorkspace& ws, double t, const double* y, double* g);

// The impulse problem of a jump into mode `after` (with the impact of contact `impact_contact`,
// or none when -1), assembled numerically from the Equations' jump tape: nothing is compiled.
impulse::Problem jump_problem(const Equations& eq, const Mode& after, int impact_contact);

// The jump problems met so far in one run, with their workspaces (allocated at first use only).
class JumpProblems {
 public:
  struct Entry {
    std::unique_ptr<impulse::Problem> problem;
    std::unique_ptr<impulse::ImpulseWorkspace> workspace;
  };
  Entry& get(const Equations& eq, const Mode& after, int impact_contact);

 private:
  std::map<std::string, Entry> entries_;
};

// What handling the crossings at one instant did.
struct Crossings {
  bool changed = false;  // y or the mode changed: the integrator must restart
  bool stop = false;     // a terminal event fired
};

// Applies the crossings flagged in roots (from Integrator::advance) at time t to y and ws.mode, in
// order: events, contacts that close (impact or rest), resting contacts that release.
Crossings handle_roots(const Equations& eq, DynamicsWorkspace& ws, JumpProblems& jumps, double t, Eigen::VectorXd& y,
                       const std::vector<int>& roots, std::vector<EventRecord>& log);

// Throws kanedyn::Error (located at the contact) when an open contact's gap at (t, y) is negative
// beyond its integration error: the integrator stepped past its closing.
void check_open_gaps(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y);

}  // namespace kanedyn::dynamics
