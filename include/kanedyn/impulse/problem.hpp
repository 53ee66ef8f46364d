// An impulse problem, compiled (numeric; no GiNaC): impacts (unknown impulse magnitudes, each
// closed by its impact law, impulse/law.hpp), known applied impulses, and constraints that activate at the instant. Its
// configuration-dependent quantities are outputs of one tape with inputs [q | t | parameters];
// the problem records where each sits. Made by impulse::compile_problem (the model's `impulse:`
// section) or assembled numerically from a dynamics::Equations' catalog (the jumps of a run).
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/impulse/law.hpp"
#include "kanedyn/impulse/method.hpp"
#include "kanedyn/kane/system.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace kanedyn::impulse {

// Sign convention (the same for `impulse:` impacts and `simulate:` contacts, docs/model-format.md):
// the unit normal n points from B towards A, the direction in which A separates from B; A
// receives +lambda n and B receives -lambda n, lambda >= 0 compressive.
struct ImpactPair {
  std::string name;
  std::size_t point_a = 0, point_b = 0;
  std::size_t normal = 0;  // offset of the unit normal (N components) in the tape output
  ImpactLaw law;           // how lambda is closed; its coefficients are tape outputs too
};

struct Applied {
  std::string label;  // "impulse on P" / "angular impulse on B"
  bool angular = false;
  std::size_t index = 0;  // point index, or body index when angular
  std::size_t value = 0;  // offset of the N components in the tape output
};

// One constraint row that starts to hold at the instant: C_i u + c_i = 0, C_i[r] at C + r * stride.
struct ActivatedRow {
  std::string name;
  std::size_t C = 0, stride = 1;
  std::size_t c = 0;
  std::optional<std::size_t> f;  // holonomic rows: offset of the residual f(q, t), which must vanish
};

class Problem {
 public:
  struct Parts {
    Method method = Method::nonminimal;
    std::shared_ptr<const compile::Tape> tape;
    std::vector<ImpactPair> impacts;
    std::vector<Applied> applied;
    std::vector<ActivatedRow> activated;
    kane::ConstraintPartition after;  // the system's rows, then the activated rows
  };
  explicit Problem(Parts parts) : p_(std::move(parts)) {}

  Method method() const { return p_.method; }
  const std::vector<ImpactPair>& impacts() const { return p_.impacts; }
  const std::vector<Applied>& applied() const { return p_.applied; }
  const std::vector<ActivatedRow>& activated() const { return p_.activated; }
  std::size_t num_activated() const { return p_.activated.size(); }

  // Constraints in force after the instant: the system's own rows, then the activated rows.
  const kane::ConstraintPartition& after() const { return p_.after; }

  const compile::Tape& tape() const { return *p_.tape; }

  // The same problem solved by another method (shares the compiled tape).
  Problem with_method(Method method) const {
    Parts parts = p_;
    parts.method = method;
    return Problem(std::move(parts));
  }

 private:
  Parts p_;
};

}  // namespace kanedyn::impulse
