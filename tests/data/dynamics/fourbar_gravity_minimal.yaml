kanedyn: 1
name: Four-bar linkage under gravity, minimal (1 coordinate)
description: >
  examples/fourbar_gravity.yaml with P2 placed in closed form: the intersection of the circle of
  radius L3 about O with the circle of radius L2 about C = (L1 cos q1, L1 sin q1 - L4), on the
  branch of the assembly (-1.933, -1.585).
parameters: {L1: 1.0, L2: 3.0, L3: 2.5, L4: 2.5, m1: 1.0, m2: 1.0, g: 9.81}
coordinates: [q1]
speeds: {u1: L1*q1'}
definitions:
  cx: L1*cos(q1)
  cy: L1*sin(q1) - L4
  d: sqrt(cx^2 + cy^2)
  a: (L3^2 - L2^2 + d^2)/(2*d)
  h: sqrt(L3^2 - a^2)
  x2: a*cx/d + h*cy/d
  y2: a*cy/d - h*cx/d
frames:
  N: inertial
points:
  O:  {fixed_in: N}
  P1: {from: O, position: [L1*cos(q1), L1*sin(q1), 0], frame: N}
  P2: {from: O, position: [x2, y2, 0], frame: N}
particles:
  P1: {mass: m1}
  P2: {mass: m2}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {q1: 0.2}
  speeds: {u1: 0}
simulate:
  duration: 10
  output: 0.01
  integrator: {method: bdf, rtol: 1e-12, atol: 1e-12}
