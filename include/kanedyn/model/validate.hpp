// Physical checks on numeric mass properties and impact laws, shared by every reader (model files,
// attitude scenarios) so a body is judged the same wherever it is described. Each returns "" when
// the value is physical, otherwise the rule it breaks, worded to follow the quantity's name
// ("inertia of body 'B'" + " is not positive definite ..."); the reader adds the location.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace kanedyn::model {

struct Description;
struct SimulateSpec;

// Resource limits of a run (docs/reliability.md): every output sample is kept in memory, and a
// fixed step below duration / kMaxSteps would never finish.
constexpr double kMaxOutputSamples = 1e7;
constexpr double kMaxSteps = 1e9;

// A run of `duration` with the section's output interval and integrator: "" or the rule it breaks
// (a duration that is not positive and finite, more samples than kMaxOutputSamples, more fixed
// steps than kMaxSteps), e.g. "duration / output = 1e+12 samples exceeds the limit of 10^7 ...".
// Checked by the reader at the file's duration and by dynamics::simulate at the one it runs.
std::string run_length_problem(const SimulateSpec& spec, double duration);

// A central inertia matrix: symmetric (to 1e-9 of its largest entry), positive definite, and its
// principal moments obey the triangle inequality I3 <= I1 + I2 (equality for a lamina).
std::string inertia_problem(const Eigen::Matrix3d& I);

// " must be positive" unless m > 0 (and not NaN).
std::string mass_problem(double m);

// Every particle's and body's mass and inertia of d evaluated at other parameter values (one per
// d.parameters, as from sweep --vary or optimize --over, which bypass the reader's checks): ""
// or the first problem, e.g. "mass of body 'B1' must be positive, got -1".
std::string mass_properties_problem(const Description& d, const std::vector<double>& parameter_values);

}  // namespace kanedyn::model
