// Real quantities in GiNaC, whose symbols are complex. Every quantity of a model is real, so
// conjugate(x) = x; GiNaC writes conjugates into what it derives for complex symbols (the
// derivative of abs(x), abs(x)^2 = x conjugate(x)), and conjugate has no compiled form.
#pragma once

#include <ginac/ginac.h>

namespace kanedyn::symbolic {

// e with every conjugate(x) replaced by x.
GiNaC::ex without_conjugates(const GiNaC::ex& e);

}  // namespace kanedyn::symbolic
