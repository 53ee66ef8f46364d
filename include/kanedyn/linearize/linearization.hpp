// Linearization tangents (numeric; no GiNaC): the exact first derivatives of the equations of
// motion's pieces with respect to every coordinate, speed and parameter, as one compiled tape.
// Made by linearize::compile_linearization (compile_linearization.hpp).
//
// The pieces, with a = u' and mu the multipliers of the model's own constraints as inputs:
//   f      (m_h)  holonomic constraints f(q, t)
//   R      (nu)   F - L - Q a + C^T mu      (Kane's equations with the constraint forces; 0 on a motion)
//   G      (m)    C a + g                   (differentiated constraints, g = C' u + c'; 0 on a motion)
//   V      (m)    C u + c                   (velocity constraints)
//   K      (nq)   W u + X                   (q')
#pragma once

#include "kanedyn/compile/tape.hpp"

#include <cstddef>

namespace kanedyn::linearize {

class Linearization {
 public:
  // Inputs [q (nq) | t | parameters (np) | u (nu) | a (nu) | mu (m)]. Outputs column-major
  // rows() x bases(): column b is d/d base b, the bases q, then u, then the parameters.
  const compile::Tape& tape() const { return tape_; }
  std::size_t rows() const { return rows_; }
  std::size_t bases() const { return bases_; }
  std::size_t f_row() const { return 0; }
  std::size_t R_row() const { return R_row_; }
  std::size_t G_row() const { return G_row_; }
  std::size_t V_row() const { return V_row_; }
  std::size_t K_row() const { return K_row_; }

 private:
  friend struct LinearizationCompiler;
  compile::Tape tape_;
  std::size_t rows_ = 0, bases_ = 0, R_row_ = 0, G_row_ = 0, V_row_ = 0, K_row_ = 0;
};

}  // namespace kanedyn::linearize
