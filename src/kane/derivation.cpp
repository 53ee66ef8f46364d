// Stage: the symbolic Kane quantities of a Description (derivation.hpp), derived in one pass by
// Deriver (deriver.hpp): kinematics in rate form, the kinematical equations, the kinematics in
// the speeds, then the constraint rows.
#include "deriver.hpp"

namespace kanedyn::kane {

void detail::Deriver::run() {
  out_.nq = d_.coordinates.size();
  out_.nu = d_.speeds.size();
  rates_ = std::vector<ex>(d_.rates.begin(), d_.rates.end());
  // First pass: kinematics with rates q' as the motion variables; speeds come after, since
  // motion-variable speeds are defined through these angular velocities and velocities.
  frames();
  points();
  kinematical_equations();
  to_speeds();
  constraints();
}

Derivation derive(const model::Description& d) {
  Derivation out;
  detail::Deriver(d, out).run();
  return out;
}

}  // namespace kanedyn::kane
