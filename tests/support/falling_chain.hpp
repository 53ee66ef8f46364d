// The N-link planar chain of the dynamics benchmarks (bench_dynamics, bench_mujoco) and the tests of
// the integrators on it: links of length 1 / N with point masses 1 / N at their far joints,
// relative joint angles, gravity along -y, released at rest from q1 = -0.5 with every other joint
// bent by 0.1 rad. Optional viscous damping c in every joint (torque -c u_i on link i, +c u_i on
// link i - 1), written as couples of point forces perpendicular to the links, so that the
// generalized force is exactly -c u_i: the same law as MuJoCo's hinge `damping`.
#pragma once

#include <sstream>
#include <string>

namespace kanedyn::testing_support {

inline double falling_chain_angle(int i) { return i == 0 ? -0.5 : 0.1; }  // q_{i+1} at the start

// integrator: the body of `integrator:`, e.g. "{method: bdf, rtol: 1e-8, atol: 1e-10}" (empty:
// none, the defaults); output: the sample interval of the 10 s run.
inline std::string falling_chain_model(int n, const std::string& integrator, double damping = 0, double output = 0.01) {
  std::ostringstream y;
  y.precision(17);
  y << "kanedyn: 1\nname: chain " << n << "\nparameters: {l: " << 1.0 / n << ", m: " << 1.0 / n
    << ", g: 9.81, c: " << damping << "}\ncoordinates: [";
  for (int i = 1; i <= n; ++i) y << (i > 1 ? ", " : "") << "q" << i;
  y << "]\nframes:\n  N: inertial\n";
  for (int i = 1; i <= n; ++i)
    y << "  F" << i << ": {parent: " << (i == 1 ? std::string("N") : "F" + std::to_string(i - 1))
      << ", rotation: {axis: [0, 0, 1], angle: q" << i << "}}\n";
  y << "points:\n  P0: {fixed_in: N}\n";
  for (int i = 1; i <= n; ++i)
    y << "  P" << i << ": {from: P" << i - 1 << ", position: [l, 0, 0], frame: F" << i << "}\n";
  y << "particles:\n";
  for (int i = 1; i <= n; ++i) y << "  P" << i << ": {mass: m}\n";
  y << "loads:\n  gravity: [0, -g, 0]\n";
  if (damping > 0) {
    // Joint i: the couple -c u_i on link i (forces at P_i and P_{i-1} along the link's normal,
    // l apart) and +c u_i on link i - 1 (at P_{i-1} and P_{i-2}); the ground takes joint 1's.
    y << "  forces:\n";
    auto couple = [&](int link, int i, const char* sign) {
      const std::string f = std::string(sign) + "c*u" + std::to_string(i) + "/l";
      y << "    - {point: P" << link << ", force: [0, " << f << ", 0], frame: F" << link << "}\n"
        << "    - {point: P" << link - 1 << ", force: [0, -(" << f << "), 0], frame: F" << link << "}\n";
    };
    for (int i = 1; i <= n; ++i) {
      couple(i, i, "-");
      if (i > 1) couple(i - 1, i, "");
    }
  }
  y << "state:\n  coordinates: {";
  for (int i = 1; i <= n; ++i) y << (i > 1 ? ", " : "") << "q" << i << ": " << falling_chain_angle(i - 1);
  y << "}\nsimulate: {duration: 10, output: " << output;
  if (!integrator.empty()) y << ", integrator: " << integrator;
  y << "}\n";
  return y.str();
}

}  // namespace kanedyn::testing_support
