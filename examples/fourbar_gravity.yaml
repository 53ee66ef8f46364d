kanedyn: 1
name: Four-bar linkage under gravity, nonminimal (3 coordinates, 2 constraints)
description: >
  The linkage of examples/fourbar.yaml without the striking particle, released from rest at
  q1 = 0.2 under gravity. tests/data/dynamics/fourbar_gravity_minimal.yaml is the same mechanism
  with the single coordinate q1.
parameters: {L1: 1.0, L2: 3.0, L3: 2.5, L4: 2.5, m1: 1.0, m2: 1.0, g: 9.81}
coordinates: [q1, q2, q3]
speeds:
  u1: L1*q1'
  u2: q2'
  u3: q3'
frames:
  N: inertial
points:
  O:  {fixed_in: N}
  P1: {from: O, position: [L1*cos(q1), L1*sin(q1), 0], frame: N}
  P2: {from: O, position: [q2, q3, 0], frame: N}
particles:
  P1: {mass: m1}
  P2: {mass: m2}
constraints:
  holonomic:
    - q2^2 + q3^2 - L3^2
    - (q2 - L1*cos(q1))^2 + (q3 + L4 - L1*sin(q1))^2 - L2^2
  dependent: [u2, u3]
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {q1: 0.2, q2: -1.9, q3: -1.6}
  solve: [q2, q3]
  speeds: {u1: 0}
simulate:
  duration: 10
  output: 0.01
  integrator: {method: bdf, rtol: 1e-12, atol: 1e-12}
