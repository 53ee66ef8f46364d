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
  # fuzz_expression, fifth campaign: GiNaC's abs took the real part of the exponents, expanding
  # (a + i b)^21222 (past the fuzzer's 20 s); the error is the '22' after the call
  P: {from: O, position: [l*sin(q1), -l*cos(q1), "atan(abs(0222^2^+2^++2^+22222^2^+2^+-m^21222))22^2^+2^+-m^21^d"], frame: N}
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
