// An impulse problem compiled against a System: impacts (unknown impulse magnitudes with Newton
// restitution), known applied impulses, and constraints that activate at the instant.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/kane/system.hpp"
#include "kanedyn/model/description.hpp"

#include <string>
#include <vector>

namespace kanedyn::impulse {

struct Impact {
  std::string name;
  std::size_t point_a = 0, point_b = 0;  // A strikes B: B receives +lambda n, A receives -lambda n
  double restitution = 0;
  std::size_t normal = 0;                // offset of the unit normal (N components) in the tape output
};

struct Applied {
  std::string label;         // "impulse on P" / "angular impulse on B"
  bool angular = false;
  std::size_t index = 0;     // point index, or body index when angular
  std::size_t value = 0;     // offset of the N components in the tape output
};

class Problem {
 public:
  Problem(const kane::System& system, const model::ImpulseSpec& spec);

  model::ImpulseMethod method() const { return method_; }
  const std::vector<Impact>& impacts() const { return impacts_; }
  const std::vector<Applied>& applied() const { return applied_; }

  // Constraints in force after the instant: the system's own rows, then the activated rows.
  const kane::ConstraintPartition& after() const { return after_; }
  std::size_t num_activated() const { return num_activated_; }
  std::size_t num_activated_holonomic() const { return num_activated_holonomic_; }

  // Inputs [q | t | parameters]; outputs: normals, applied values, activated C (col-major),
  // activated c, activated holonomic residuals.
  const compile::Tape& tape() const { return tape_; }
  std::size_t C_offset() const { return C_offset_; }
  std::size_t c_offset() const { return c_offset_; }
  std::size_t f_offset() const { return f_offset_; }

 private:
  model::ImpulseMethod method_;
  std::vector<Impact> impacts_;
  std::vector<Applied> applied_;
  kane::ConstraintPartition after_;
  std::size_t num_activated_ = 0, num_activated_holonomic_ = 0;
  compile::Tape tape_;
  std::size_t C_offset_ = 0, c_offset_ = 0, f_offset_ = 0;
};

}  // namespace kanedyn::impulse
