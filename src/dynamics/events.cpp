#include "kanedyn/dynamics/events.hpp"

#include "kanedyn/model/description.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace kanedyn::dynamics {

using Eigen::Index;
namespace {
Index idx(std::size_t i) { return static_cast<Index>(i); }

// Position of switchable row r in the mode, or -1.
int position(const Mode& m, std::size_t r) {
  auto it = std::find(m.rows.begin(), m.rows.end(), r);
  return it == m.rows.end() ? -1 : static_cast<int>(it - m.rows.begin());
}

void insert(Mode& m, std::size_t row, std::size_t dependent) {
  const auto at = std::lower_bound(m.rows.begin(), m.rows.end(), row) - m.rows.begin();
  m.rows.insert(m.rows.begin() + at, row);
  m.dependent.insert(m.dependent.begin() + at, dependent);
}

void erase(Mode& m, std::size_t at) {
  m.rows.erase(m.rows.begin() + static_cast<std::ptrdiff_t>(at));
  m.dependent.erase(m.dependent.begin() + static_cast<std::ptrdiff_t>(at));
}

std::size_t contact_row(const Equations& eq, std::size_t c) {
  for (std::size_t r = 0; r < eq.rows().size(); ++r)
    if (eq.rows()[r].contact == static_cast<int>(c)) return r;
  throw Error("internal: no row for contact " + std::to_string(c));
}

// The gap of contact c with the contact open, after evaluate_rhs at the instant.
struct GapMotion {
  Eigen::VectorXd C;  // d gap' / d u (nu)
  double gap = 0, rate = 0, acceleration = 0;
  double resolution = 0;  // the integrator's tolerance carried to the gap: sum |d gap/d q_j| (atol + rtol |q_j|)
};

GapMotion gap_motion(const Equations& eq, const DynamicsWorkspace& ws, const Eigen::VectorXd& y, std::size_t c) {
  const Index nq = idx(eq.nq()), nu = idx(eq.nu());
  const Index at = idx(eq.rows()[contact_row(eq, c)].C);
  GapMotion m;
  m.C = ws.out.segment(at, nu);
  m.rate = m.C.dot(y.tail(nu)) + ws.out[at + nu];
  m.acceleration = m.C.dot(ws.udot) + ws.out[at + nu + 1];
  m.gap = ws.out[at + nu + 2];
  const model::SimulateSpec& spec = eq.spec();
  for (Index j = 0; j < nq; ++j)
    m.resolution += std::abs(ws.out[at + nu + 3 + j]) * (spec.atol + spec.rtol * std::abs(y[j]));
  return m;
}

// A flight of the gap lower than this many resolutions is not resolved by the integrator: its
// root finder sees the gap only at its steps (and gap extrema), each known to about one
// resolution, so a lower rebound could end unseen below the floor. The factor is the margin.
constexpr double kUnresolvedHeight = 10;
// An open gap below -kPenetration resolutions was stepped through: far beyond the integration
// error of an open gap, which stays within a few resolutions of its true value.
constexpr double kPenetration = 100;

// The height a gap rising at `rate` with constant `acceleration` < 0 reaches; infinite when it
// does not come back.
double flight_height(double rate, double acceleration) {
  if (!(acceleration < 0)) return HUGE_VAL;
  return rate > 0 ? rate * rate / (2 * -acceleration) : 0;
}

bool event_armed(const Equations& eq, const Mode& m, std::size_t e) {
  bool has_rows = false, all_active = true;
  for (std::size_t r = 0; r < eq.rows().size(); ++r)
    if (eq.rows()[r].event == static_cast<int>(e)) has_rows = true, all_active = all_active && position(m, r) >= 0;
  return !(has_rows && all_active);
}
}  // namespace

std::size_t num_roots(const Equations& eq) { return eq.spec().events.size() + 3 * eq.spec().contacts.size(); }

std::vector<int> root_directions(const Equations& eq) {
  std::vector<int> dir;
  for (const auto& e : eq.spec().events)
    dir.push_back(e.direction == model::EventDirection::rising    ? 1
                  : e.direction == model::EventDirection::falling ? -1
                                                                  : 0);
  dir.insert(dir.end(), 2 * eq.spec().contacts.size(), -1);  // gaps close, forces turn to pulling
  dir.insert(dir.end(), eq.spec().contacts.size(), 0);       // gap rates: apexes and lowest points
  return dir;
}

void evaluate_roots(const Equations& eq, DynamicsWorkspace& ws, double t, const double* y, double* g) {
  evaluate_rhs(eq, ws, t, y, ws.ydot.data());
  eq.event_tape().evaluate({ws.inputs.data(), static_cast<std::size_t>(ws.inputs.size())}, ws.event_slots,
                           {ws.event_out.data(), static_cast<std::size_t>(ws.event_out.size())});
  const std::size_t ne = eq.spec().events.size(), nc = eq.spec().contacts.size();
  for (std::size_t e = 0; e < ne; ++e) g[e] = event_armed(eq, ws.mode, e) ? ws.event_out[idx(e)] : 1.0;
  bool resting = false;
  for (std::size_t c = 0; c < nc; ++c) {
    const bool rest = position(ws.mode, contact_row(eq, c)) >= 0;
    resting = resting || rest;
    g[ne + c] = rest ? 1.0 : ws.event_out[idx(ne + c)];
    g[ne + nc + c] = 1.0;
    const Index at = idx(eq.rows()[contact_row(eq, c)].C);
    const Eigen::Map<const Eigen::VectorXd> u(y + eq.nq(), idx(eq.nu()));
    g[ne + 2 * nc + c] = rest ? 1.0 : ws.out.segment(at, idx(eq.nu())).dot(u) + ws.out[at + idx(eq.nu())];
  }
  if (!resting) return;
  constraint_multipliers(eq, ws);
  const std::size_t m0 = eq.system().num_constraints();
  for (std::size_t c = 0; c < nc; ++c) {
    const int at = position(ws.mode, contact_row(eq, c));
    if (at >= 0) g[ne + nc + c] = ws.mu[idx(m0 + static_cast<std::size_t>(at))];
  }
}

impulse::Problem jump_problem(const Equations& eq, const Mode& after, int impact_contact) {
  const kane::System& s = eq.system();
  impulse::Problem::Parts parts;
  parts.tape = eq.jump_tape();
  parts.after = s.partition();
  // Holonomic rows first, as the model's own rows are ordered; each with the speed it eliminates.
  for (bool holonomic : {true, false})
    for (std::size_t i = 0; i < after.rows.size(); ++i) {
      const SwitchRow& row = eq.rows()[after.rows[i]];
      if (row.holonomic != holonomic) continue;
      impulse::ActivatedRow a;
      a.name = row.name;
      a.C = row.jump_C;
      a.stride = 1;
      a.c = row.jump_C + s.nu();
      if (row.holonomic) a.f = row.jump_C + s.nu() + 1;
      parts.activated.push_back(a);
      parts.after.dependent.push_back(after.dependent[i]);
      parts.after.row_names.push_back(row.name);
    }
  parts.after.independent = kane::independent_speeds(parts.after.dependent, s.nu());
  if (impact_contact >= 0) {
    const auto c = static_cast<std::size_t>(impact_contact);
    const model::Contact& contact = eq.spec().contacts[c];
    const model::Description& d = s.description();
    // The same convention as `impulse:` impacts: n points the way A leaves B, A receives +lambda n.
    impulse::ImpactPair pair;
    pair.name = contact.name;
    pair.point_a = static_cast<std::size_t>(d.point_index(contact.point_a));
    pair.point_b = static_cast<std::size_t>(d.point_index(contact.point_b));
    pair.normal = eq.contact_normal(c);
    pair.law.restitution = eq.contact_restitution(c);
    parts.impacts.push_back(pair);
  }
  return impulse::Problem(std::move(parts));
}

JumpProblems::Entry& JumpProblems::get(const Equations& eq, const Mode& after, int impact_contact) {
  std::string key = std::to_string(impact_contact);
  for (std::size_t i = 0; i < after.rows.size(); ++i)
    key += ":" + std::to_string(after.rows[i]) + "/" + std::to_string(after.dependent[i]);
  auto it = entries_.find(key);
  if (it != entries_.end()) return it->second;
  Entry e;
  e.problem = std::make_unique<impulse::Problem>(jump_problem(eq, after, impact_contact));
  e.workspace = std::make_unique<impulse::ImpulseWorkspace>(eq.system(), *e.problem);
  return entries_.emplace(key, std::move(e)).first->second;
}

namespace {

[[noreturn]] void throw_penetration(const Equations& eq, std::size_t c, double t, double gap, double resolution) {
  const model::Contact& contact = eq.spec().contacts[c];
  std::ostringstream os;
  os << "contact '" << contact.name << "' is open with gap = " << gap << " < 0 at t = " << t
     << ": the integrator stepped past its closing (the gap is resolved to about " << resolution
     << "); tighten the integrator's atol and rtol"
     << (eq.spec().method == integrate::Method::rk4 ? ", or shorten its step" : "");
  throw Error(contact.where, os.str());
}

// One instant's crossings: the state being changed, the log it writes, and what changed.
struct Instant {
  const Equations& eq;
  DynamicsWorkspace& ws;
  JumpProblems& jumps;
  double t;
  Eigen::VectorXd& y;
  std::vector<EventRecord>& log;
  Crossings result;

  Index nq() const { return idx(eq.nq()); }
  Index nu() const { return idx(eq.nu()); }

  double current_energy() {
    evaluate_rhs(eq, ws, t, y.data(), ws.ydot.data());
    return energy(eq, ws, Eigen::VectorXd(y.tail(nu())));
  }
  EventRecord& record(const std::string& name, const std::string& kind) {
    EventRecord r;
    r.name = name;
    r.kind = kind;
    r.time = t;
    r.q = y.head(nq());
    r.u_before = r.u_after = y.tail(nu());
    r.energy_before = r.energy_after = current_energy();
    log.push_back(std::move(r));
    return log.back();
  }
  void switch_mode(Mode after, EventRecord& rec) {
    set_mode(eq, ws, std::move(after));
    rec.energy_after = current_energy();
    result.changed = true;
  }
  // The gap rate contact c's law gives after an impact at the closing rate `before` (< 0), its
  // coefficients read from the jump tape at this instant, as the impact's solve will read them.
  double closing_speed(std::size_t c, double before) {
    JumpProblems::Entry& entry = jumps.get(eq, ws.mode, static_cast<int>(c));
    impulse::ImpulseWorkspace& iw = *entry.workspace;
    iw.kin.inputs.head(nq()) = y.head(nq());
    iw.kin.inputs[nq()] = t;
    iw.kin.inputs.tail(ws.state.parameters.size()) = ws.state.parameters;
    entry.problem->tape().evaluate_varying({iw.kin.inputs.data(), static_cast<std::size_t>(iw.kin.inputs.size())},
                                           iw.slots, {iw.out.data(), static_cast<std::size_t>(iw.out.size())});
    const impulse::ImpactLaw& law = entry.problem->impacts().front().law;
    return impulse::closing_speed(law, iw.out[idx(law.restitution)], before);
  }
  // The impulse of an impact and/or of constraints that start to hold; `after` is the mode beyond it.
  void jump(Mode after, int contact, EventRecord& rec) {
    JumpProblems::Entry& entry = jumps.get(eq, after, contact);
    kane::State st = ws.state;
    st.q = y.head(nq());
    st.t = t;
    st.u = y.tail(nu());
    const impulse::Result res = impulse::solve(eq.system(), *entry.workspace, st, *entry.problem);
    y.tail(nu()) = res.u_after;
    rec.u_after = res.u_after;
    if (res.impulses.size()) rec.impulse = res.impulses[0];
    rec.constraint_impulses = res.constraint_impulses;
    rec.constraint_names.clear();
    for (const impulse::ActivatedRow& row : entry.problem->activated()) rec.constraint_names.push_back(row.name);
    switch_mode(std::move(after), rec);
  }
};

// Stage 1: events — record the crossing, deactivate and activate their constraints.
void handle_events(Instant& in, const std::vector<int>& roots) {
  const Equations& eq = in.eq;
  for (std::size_t e = 0; e < eq.spec().events.size(); ++e) {
    if (!roots[e]) continue;
    const model::Event& ev = eq.spec().events[e];
    Mode m = in.ws.mode;
    bool removed = false, added = false;
    for (const auto& name : ev.deactivate)
      for (std::size_t i = m.rows.size(); i-- > 0;)
        if (eq.rows()[m.rows[i]].name == name) erase(m, i), removed = true;
    for (std::size_t r = 0; r < eq.rows().size(); ++r)
      if (eq.rows()[r].event == static_cast<int>(e) && position(m, r) < 0)
        insert(m, r, static_cast<std::size_t>(eq.rows()[r].dependent)), added = true;
    EventRecord& rec = in.record(ev.name, added ? "activate" : removed ? "deactivate" : "crossing");
    if (added) in.jump(std::move(m), -1, rec);
    else if (removed) in.switch_mode(std::move(m), rec);
    if (ev.terminal) in.result.stop = true;
  }
}

// The independent speed a closing contact's gap moves most (through the dependent speeds too):
// the one its resting constraint eliminates. ind.size() when the gap moves with none.
std::size_t resting_speed(const DynamicsWorkspace& ws, const Eigen::VectorXd& C_gap) {
  const auto& dep = ws.partition.dependent;
  const auto& ind = ws.partition.independent;
  std::size_t best = ind.size();
  double best_value = 0;
  for (std::size_t k = 0; k < ind.size(); ++k) {
    double v = C_gap[idx(ind[k])];
    for (std::size_t i = 0; i < dep.size(); ++i) v += C_gap[idx(dep[i])] * ws.constraints.A(idx(i), idx(k));
    if (std::abs(v) > best_value) best = k, best_value = std::abs(v);
  }
  return best;
}

// Contact c comes to rest: gap = 0 becomes a constraint, activated plastically; it releases at
// once if it would pull (it is only ever compressive).
void come_to_rest(Instant& in, std::size_t c, const Eigen::VectorXd& C_gap) {
  const Equations& eq = in.eq;
  DynamicsWorkspace& ws = in.ws;
  const model::Contact& contact = eq.spec().contacts[c];
  const std::size_t r = contact_row(eq, c);
  const std::size_t best = resting_speed(ws, C_gap);
  if (best == ws.partition.independent.size())
    throw Error(contact.where,
                "contact '" + contact.name + "' cannot come to rest at t = " + std::to_string(in.t) +
                    ": its gap does not move with any independent speed (the constraints in force already fix it)");
  Mode m = ws.mode;
  insert(m, r, ws.partition.independent[best]);
  EventRecord& rec = in.record(contact.name, "rest");
  in.jump(std::move(m), -1, rec);
  evaluate_rhs(eq, ws, in.t, in.y.data(), ws.ydot.data());
  constraint_multipliers(eq, ws);
  const int p = position(ws.mode, r);
  if (ws.mu[idx(eq.system().num_constraints() + static_cast<std::size_t>(p))] < 0) {
    Mode open = ws.mode;
    erase(open, static_cast<std::size_t>(p));
    in.switch_mode(std::move(open), in.record(contact.name, "release"));
  }
}

// Stage 2: contacts whose gap closes — an impact, or the contact comes to rest when the rebound
// would be no faster than the rest speed or too low for the integrator to resolve. The second
// ends an accumulation of impacts (a Zeno sequence: flights shrinking geometrically by e) at the
// impact whose rebound the integrator could not follow; the flights it cuts last
// 2 v+ / (|a| (1 - e)) together, with v+ = sqrt(2 |a| kUnresolvedHeight resolution), and the
// plastic rest dissipates what they would have (for one contact, all of the closing motion).
void handle_closing_contacts(Instant& in, const std::vector<int>& roots) {
  const Equations& eq = in.eq;
  DynamicsWorkspace& ws = in.ws;
  const std::size_t ne = eq.spec().events.size(), nc = eq.spec().contacts.size();
  for (std::size_t c = 0; c < nc; ++c) {
    if (!roots[ne + c] || position(ws.mode, contact_row(eq, c)) >= 0) continue;
    const model::Contact& contact = eq.spec().contacts[c];
    evaluate_rhs(eq, ws, in.t, in.y.data(), ws.ydot.data());
    const GapMotion g = gap_motion(eq, ws, in.y, c);
    // The gap rate just after this instant: the rebound of an impact (by the contact's law), or the
    // rate as it is.
    const double rebound = g.rate < 0 ? in.closing_speed(c, g.rate) : g.rate;
    const bool unresolved = flight_height(rebound, g.acceleration) <= kUnresolvedHeight * g.resolution;
    if (g.rate >= 0 && !unresolved) continue;  // grazing, or leaving: the gap touches zero without closing
    if (g.rate < 0 && rebound > contact.rest_speed && !unresolved) {
      in.jump(ws.mode, static_cast<int>(c), in.record(contact.name, "impact"));
      continue;
    }
    come_to_rest(in, c, g.C);
  }
}

// Stage 3: extrema of open gaps. An apex too low to resolve means the flight is ending in an
// accumulation of impacts the integrator cannot follow: the contact comes to rest there. A
// lowest point below the floor means a step passed through the contact between two checks of
// its gap: an error, never a silent penetration.
void handle_gap_extrema(Instant& in, const std::vector<int>& roots) {
  const Equations& eq = in.eq;
  DynamicsWorkspace& ws = in.ws;
  const std::size_t ne = eq.spec().events.size(), nc = eq.spec().contacts.size();
  for (std::size_t c = 0; c < nc; ++c) {
    if (!roots[ne + 2 * nc + c] || position(ws.mode, contact_row(eq, c)) >= 0) continue;
    evaluate_rhs(eq, ws, in.t, in.y.data(), ws.ydot.data());
    const GapMotion g = gap_motion(eq, ws, in.y, c);
    if (g.gap < -kPenetration * g.resolution) throw_penetration(eq, c, in.t, g.gap, g.resolution);
    if (roots[ne + 2 * nc + c] < 0 && g.acceleration < 0 && g.gap <= kUnresolvedHeight * g.resolution)
      come_to_rest(in, c, g.C);
  }
}

// Stage 4: resting contacts whose force turns to pulling — they open.
void handle_releases(Instant& in, const std::vector<int>& roots) {
  const Equations& eq = in.eq;
  const std::size_t ne = eq.spec().events.size(), nc = eq.spec().contacts.size();
  for (std::size_t c = 0; c < nc; ++c) {
    if (!roots[ne + nc + c]) continue;
    const int p = position(in.ws.mode, contact_row(eq, c));
    if (p < 0) continue;
    Mode open = in.ws.mode;
    erase(open, static_cast<std::size_t>(p));
    in.switch_mode(std::move(open), in.record(eq.spec().contacts[c].name, "release"));
  }
}

}  // namespace

Crossings handle_roots(const Equations& eq, DynamicsWorkspace& ws, JumpProblems& jumps, double t, Eigen::VectorXd& y,
                       const std::vector<int>& roots, std::vector<EventRecord>& log) {
  Instant in{eq, ws, jumps, t, y, log, {}};
  handle_events(in, roots);
  handle_closing_contacts(in, roots);
  handle_gap_extrema(in, roots);
  handle_releases(in, roots);
  return in.result;
}

void check_open_gaps(const Equations& eq, DynamicsWorkspace& ws, double t, const Eigen::VectorXd& y) {
  if (eq.spec().contacts.empty()) return;
  evaluate_rhs(eq, ws, t, y.data(), ws.ydot.data());
  for (std::size_t c = 0; c < eq.spec().contacts.size(); ++c) {
    if (position(ws.mode, contact_row(eq, c)) >= 0) continue;
    const GapMotion g = gap_motion(eq, ws, y, c);
    if (g.gap < -kPenetration * g.resolution) throw_penetration(eq, c, t, g.gap, g.resolution);
  }
}

}  // namespace kanedyn::dynamics
