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
  # fuzz_expression, fifth campaign (reduced): (-1)^6.0 is complex in GiNaC, the complex exponent
  # escaped the range test, and CLN was asked for more memory than there is
  P: {from: O, position: [l*sin(q1), -l*cos(q1), "3^3^20000023^3^2^-cos(pi)^6."], frame: N}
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
