kanedyn: 1
name: Simple pendulum at large amplitude
description: >
  q1^1e300 overflows at the state: the mass matrix is inf, which was called singular
parameters: {l: 1.0, m: 1.0, g: 9.81}
coordinates: [q1]
speeds: {u1: q1'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  P: {from: O, position: ["l*sin(q1) + q1^1e300", -l*cos(q1), 0], frame: N}
particles:
  P: {mass: m}
loads:
  gravity: [0, -g, 0]
state:
  coordinates: {q1: 2.5}
  speeds: {u1: 0}
simulate:
  duration: 10
  output: 0.01
  integrator: {method: bdf, rtol: 1e-12, atol: 1e-12}
  events:
    - {name: upward, when: q1, direction: rising}   # the bob passes the bottom moving right
