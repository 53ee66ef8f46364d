// The poses a viewer page draws (web/FORMAT.md), compiled once per model: the world position of
// every point and, for each `simulate:` contact, its gap and normal in N components. Numeric (no
// GiNaC): compile_view_poses runs the symbolic part; evaluate_view_poses only runs the tape.
#pragma once

#include "kanedyn/compile/tape.hpp"
#include "kanedyn/kane/system.hpp"

#include <vector>

namespace kanedyn {
class CompiledModel;
}

namespace kanedyn::io {

struct ViewPoses {
  compile::Tape tape;  // inputs [q | t | parameters], as every kinematic tape
  // Output layout: p_NoP_N of point k at 3k; then, per simulate contact c, its gap at
  // contact_gap[c] and its normal (N components, not normalized) at contact_normal[c].
  std::vector<std::size_t> contact_gap, contact_normal;
  std::vector<bool> fixed;  // per point: velocity structurally zero (fixed in N)
};

// Compiles the poses from the model's derivation (the same one its kinematic tape came from).
ViewPoses compile_view_poses(const CompiledModel& model);

// Evaluates the pose tape at ws.inputs (filled by kane::load_inputs) into `out`; `slots` from
// poses.tape.make_slots().
void evaluate_view_poses(const ViewPoses& poses, const kane::KinematicsWorkspace& ws, std::vector<double>& slots,
                         std::vector<double>& out);

}  // namespace kanedyn::io
