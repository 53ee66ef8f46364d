// Model files of an N-link planar pendulum chain (point masses at the joints) whose tip strikes a
// wall: used by the chain tests and the benchmarks.
#pragma once

#include <string>

namespace kanedyn::testing_support {

enum class ChainAngles { relative, absolute };

// Links of length L and bobs of mass m; the chain hangs from O, angles from the x axis.
// Relative: q_i is the angle of link i relative to link i-1 (frames nested). Absolute: q_i is the
// angle of link i from the x axis (all frames children of N). State: every joint bent by 0.1 rad
// (relative) and the first joint turning at 1 rad/s; the tip strikes a wall along -x.
inline std::string chain_model(int n, ChainAngles angles, double restitution = 0.5) {
  std::string y =
      "kanedyn: 1\nname: " + std::to_string(n) + "-link chain striking a wall\nparameters: {L: 1.0, m: 1.0}\n";
  y += "coordinates: [";
  for (int i = 1; i <= n; ++i) y += (i > 1 ? ", q" : "q") + std::to_string(i);
  y += "]\nframes:\n  N: inertial\n";
  for (int i = 1; i <= n; ++i) {
    const std::string parent = angles == ChainAngles::relative && i > 1 ? "F" + std::to_string(i - 1) : "N";
    y += "  F" + std::to_string(i) + ": {parent: " + parent + ", rotation: {axis: [0, 0, 1], angle: q" +
         std::to_string(i) + "}}\n";
  }
  y += "points:\n  O: {fixed_in: N}\n  W: {from: O, position: [10, 0, 0], frame: N}\n";
  for (int i = 1; i <= n; ++i)
    y += "  P" + std::to_string(i) + ": {from: " + (i > 1 ? "P" + std::to_string(i - 1) : std::string("O")) +
         ", position: [L, 0, 0], frame: F" + std::to_string(i) + "}\n";
  y += "particles:\n";
  for (int i = 1; i <= n; ++i) y += "  P" + std::to_string(i) + ": {mass: m}\n";
  y += "state:\n  coordinates: {";
  for (int i = 1; i <= n; ++i) {
    const double q = angles == ChainAngles::relative ? (i == 1 ? -1.0 : 0.1) : -1.0 + 0.1 * (i - 1);
    y += (i > 1 ? ", q" : "q") + std::to_string(i) + ": " + std::to_string(q);
  }
  y += "}\n  speeds: {u1: 1}\n";  // relative: joint 1 turns; absolute: link 1 turns, the others still
  y += "impulse:\n  impacts:\n    - {name: wall, points: [P" + std::to_string(n) +
       ", W], normal: [-1, 0, 0], restitution: " + std::to_string(restitution) + "}\n";
  return y;
}

}  // namespace kanedyn::testing_support
