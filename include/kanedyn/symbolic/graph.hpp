// Named intermediate quantities. Derived kinematics is kept as a DAG of small definitions (the
// rotation of each frame, the velocity of each point, ...) instead of one expression per output:
// GiNaC flattens sums and would otherwise rebuild every shared partial sum, which is what makes
// naive derivations of long chains swell. Derivatives go through the definitions by the chain
// rule, so symbolic sensitivities and time derivatives stay as cheap as the quantities themselves.
#pragma once

#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

namespace kanedyn::symbolic {

// de/dx for real quantities. Every quantity of a model is real, but GiNaC's symbols are complex:
// its derivative of abs(x) is (x + conjugate(x)) / (2 abs(x)), whose own derivative carries
// D[0](conjugate), which has no compiled form. The conjugates are dropped: abs'(x) = x / abs(x).
GiNaC::ex real_derivative(const GiNaC::ex& e, const GiNaC::symbol& x);

class Graph {
 public:
  struct Definition {
    GiNaC::symbol symbol;
    GiNaC::ex value;       // in base symbols and earlier intermediates
    GiNaC::exset depends;  // base symbols value depends on, transitively
  };

  // e itself when it is a number or a single symbol; otherwise a new intermediate standing for e.
  GiNaC::ex name(const GiNaC::ex& e, const std::string& hint = "w");

  // Total derivative of e with respect to the base symbol x, through every intermediate.
  GiNaC::ex diff(const GiNaC::ex& e, const GiNaC::symbol& x);

  // e with every intermediate replaced by its definition (for printing readable equations).
  GiNaC::ex inline_all(const GiNaC::ex& e) const;

  // Whether e depends on base symbol x, directly or through intermediates.
  bool depends_on(const GiNaC::ex& e, const GiNaC::symbol& x) const;

  const Definition* find(const GiNaC::ex& symbol) const;
  const std::vector<Definition>& definitions() const { return defs_; }

 private:
  GiNaC::exset base_symbols(const GiNaC::ex& e) const;
  std::vector<Definition> defs_;
  GiNaC::exmap index_;                   // intermediate symbol -> position in defs_ (as numeric)
  std::vector<GiNaC::exmap> diff_memo_;  // per definition: base symbol -> derivative
  mutable GiNaC::exmap inline_memo_;
};

}  // namespace kanedyn::symbolic
