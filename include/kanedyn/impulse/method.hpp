// How an impulse problem is solved: the nonminimal relations T u(t2) = E (Eq. 29-32) or the
// minimal form by nonholonomic partial velocities (Eq. 8-14, 72).
#pragma once

namespace kanedyn::impulse {

enum class Method { nonminimal, minimal };

}  // namespace kanedyn::impulse
