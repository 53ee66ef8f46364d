// Tangents (numeric; no GiNaC): first derivatives of every configuration-dependent quantity an
// impulse problem uses (constraint rows, partial velocities, masses, inertias, rotations, impact
// normals, applied impulses, holonomic residuals) with respect to each coordinate and each
// parameter, as one compiled tape. Made by sensitivity::compile_tangents (compile_tangents.hpp).
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/kane/system.hpp"

#include <vector>

namespace kanedyn::sensitivity {

class Tangents {
 public:
  // Inputs [q | t | parameters]; outputs column-major rows() x num_bases(): column b is the
  // partial derivative with respect to base b, the coordinates first, then the parameters.
  const compile::Tape& tape() const { return tape_; }
  std::size_t num_bases() const { return num_bases_; }
  std::size_t rows() const { return rows_; }
  // The coordinates the holonomic constraints determine (one per constraint); the others are
  // independent and the solved ones follow them along the constraint manifold.
  const std::vector<std::size_t>& solved() const { return solved_; }

  // Row of a quantity within a column: a System kinematic offset (at or after C_offset()), a
  // Problem tape offset (before f_offset()), or holonomic constraint i.
  std::size_t kinematic(std::size_t system_offset) const { return system_offset - kinematic_shift_; }
  std::size_t problem(std::size_t problem_offset) const { return problem_at_ + problem_offset; }
  std::size_t holonomic(std::size_t i) const { return holonomic_at_ + i; }

 private:
  friend struct TangentsCompiler;
  compile::Tape tape_;
  std::size_t num_bases_ = 0, rows_ = 0;
  std::size_t kinematic_shift_ = 0, problem_at_ = 0, holonomic_at_ = 0;
  std::vector<std::size_t> solved_;
};

}  // namespace kanedyn::sensitivity
