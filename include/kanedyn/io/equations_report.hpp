// `kanedyn equations`: the derived quantities as a reader of a Kane's-method text expects them.
#pragma once

#include "kanedyn/api/compiled_model.hpp"
#include "kanedyn/kane/derivation.hpp"

#include <ostream>

namespace kanedyn::io {

enum class EquationStyle { plain, latex };

// progress (may be null): a line rewritten in place while the forces are simplified, which takes
// seconds on a spatial body with a full inertia (kanedyn equations passes the terminal's stderr).
void print_equations(std::ostream& os, const CompiledModel& model, EquationStyle style,
                     std::ostream* progress = nullptr);

// e with intermediates inlined, expanded, sin^2 folded into 1 - cos^2 and normalized: small
// expressions become the textbook form; used only for printing.
GiNaC::ex tidy(const kane::Derivation& derivation, const GiNaC::ex& e);

}  // namespace kanedyn::io
