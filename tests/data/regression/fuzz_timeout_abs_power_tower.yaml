kanedyn: 1
name: Simple pendulum at large amplitude
description: >
  A particle on a massless rod, released from rest at 2.5 rad. Its period is
  4 sqrt(l/g) K(sin(theta0/2)), K the complete elliptic integral of the first kind.
parameters: {l: 1.0, m: 1.0, g: 9.81}
coordinates: [q1]
speeds: {u1: q1'}
frames: {N: inertial}
points:
  O: {fixed_in: N}
  # abs of a tower of 22 powers: GiNaC's sign test on it never ended (fuzz_expression, 60 s smoke)
  P: {from: O, position: [l*sin(q1), -l*cos(q1), abs(3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^3^q1)], frame: N}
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
